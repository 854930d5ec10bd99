#pragma once
// An aggregate: the grains and their contacts, independent of any engine. Builders produce it, files store
// it, the N-body engine starts from it. SI units.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace dustcake::aggregate {

struct Aggregate {
  std::vector<Eigen::Vector3d> position;   ///< grain centres [m]
  std::vector<double> radius;              ///< grain radii [m]
  std::vector<int> material;               ///< index into `materials` per grain
  std::vector<std::string> materials;      ///< material names (built-in names or TOML paths)
  std::vector<std::pair<int, int>> contacts;  ///< bonded pairs (i < j), at equilibrium overlap when built
  /// Free-form provenance: builder kind, seed, parameters, dustcake version (key, value).
  std::vector<std::pair<std::string, std::string>> provenance;

  std::size_t size() const { return position.size(); }
};

}  // namespace dustcake::aggregate
