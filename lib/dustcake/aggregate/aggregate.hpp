#pragma once
// An aggregate: the grains and their contacts, independent of any engine. Builders produce it, files store
// it, the N-body engine starts from it. SI units.
#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace dustcake::aggregate {

/// The shape an aggregate was cut to (builders' --cut); used as the bounding volume of the filling factor.
struct CutShape {
  std::string kind;                            ///< "" (not cut), "cylinder" (axis along z) or "box"
  Eigen::Vector3d centre{0.0, 0.0, 0.0};       ///< centre of the shape [m]
  double diameter = 0;                         ///< cylinder diameter [m]
  double height = 0;                           ///< cylinder height [m]
  Eigen::Vector3d size{0.0, 0.0, 0.0};         ///< box edge lengths [m]
  double volume() const;                       ///< [m^3]; 0 when not cut
  bool contains(const Eigen::Vector3d& x) const;  ///< centre-inside test (boundary inclusive)
};

struct Aggregate {
  std::vector<Eigen::Vector3d> position;   ///< grain centres [m]
  std::vector<double> radius;              ///< grain radii [m]
  std::vector<int> material;               ///< index into `materials` per grain
  std::vector<std::string> materials;      ///< material names (built-in names or TOML paths)
  std::vector<std::pair<int, int>> contacts;  ///< bonded pairs (i < j), at equilibrium overlap when built
  /// Free-form provenance: builder kind, seed, parameters, dustcake version (key, value).
  std::vector<std::pair<std::string, std::string>> provenance;

  // ---- added by the aggregate module ----
  /// Optional engine contact state, either empty or one entry per contact (same order as `contacts`):
  /// the Wada07 contact pointers n1, n2 (unit vectors in the body frames of grains i and j) and the
  /// twisting angle. Builders leave them empty (= "fresh contact": n1 = +n_c, n2 = -n_c, phi = 0).
  std::vector<Eigen::Vector3d> contact_n1, contact_n2;  ///< [1]
  std::vector<double> contact_twist;                    ///< [rad]
  /// Simulation box. Meaningful where `periodic` is set in a direction (positions are then wrapped into
  /// [box_lo, box_hi) and contacts may cross the boundary, minimum image); all false = open boundaries.
  Eigen::Vector3d box_lo{0.0, 0.0, 0.0}, box_hi{0.0, 0.0, 0.0};  ///< [m]
  std::array<bool, 3> periodic{false, false, false};
  /// The shape the aggregate was cut to, if any.
  CutShape cut;
  /// Grains resting on a flat substrate (RBD): their indices, and the substrate plane z = substrate_z.
  /// Empty when there is no substrate (or after a cut that removed it).
  std::vector<int> substrate_contacts;
  double substrate_z = 0;  ///< [m]

  std::size_t size() const { return position.size(); }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  /// Separation vector x_j - x_i with the minimum-image convention in periodic directions [m].
  Eigen::Vector3d separation(int i, int j) const;
  /// Provenance value for a key, or "" when absent.
  std::string provenance_value(const std::string& key) const;
  /// Sets (replaces or appends) a provenance entry.
  void set_provenance(const std::string& key, const std::string& value);
};

}  // namespace dustcake::aggregate
