#pragma once
// LAMMPS data file ("units si", "atom_style sphere", section "Atoms # sphere": id type diameter density x y z)
// from a dustcake Aggregate, with LAMMPS 2021's trap 2 handled: a contact forms only when r < R_i + R_j
// (strict), so bonded pairs written exactly touching start with no bond. Touching pairs are moved to the JKR
// equilibrium distance R_i + R_j - delta0 (contact::Jkr::delta0 of the pair) before writing.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/lammps/mapping.hpp"

namespace dustcake::lammps {

/// What to do with bonded pairs that are not at the equilibrium overlap (trap 2).
enum class TouchPolicy {
  fix,    ///< move them to R_i + R_j - delta0 (default): subtree shifts for tree-like bond graphs (exact),
          ///< a uniform contraction about the centroid otherwise (exact for equal grains)
  warn,   ///< write as given, with a warning per kind of problem
  error,  ///< throw InputError
};
std::string_view to_string(TouchPolicy);
TouchPolicy parse_touch_policy(std::string_view);  ///< "fix" | "warn" | "error"

/// One LAMMPS atom type: a (material, radius) class of grains.
struct AtomType {
  int material = 0;     ///< index into the material list
  double radius = 0;    ///< radius used for the coefficients [m] (exact, or the class mean if binned)
};

/// Grains ready to be written, with their LAMMPS types.
struct GrainSet {
  std::vector<Eigen::Vector3d> position;  ///< [m], after the trap-2 fix
  std::vector<double> radius;             ///< [m]
  std::vector<double> density;            ///< [kg m^-3]
  std::vector<int> type;                  ///< 1-based LAMMPS type per grain
  std::vector<AtomType> types;            ///< types[t - 1]
  std::vector<Material> materials;
  std::vector<std::pair<int, int>> bonds; ///< listed contacts plus detected touching pairs (i < j)
  Eigen::Vector3d lo{0, 0, 0}, hi{0, 0, 0};  ///< bounding box of the grain surfaces [m]
  int n_moved_bonds = 0;                  ///< bonds that were not at equilibrium before the fix
  double min_bond_overlap = 0, max_bond_overlap = 0;  ///< overlap range of the bonds as written [m]
  std::vector<std::string> warnings;
  bool radii_exact = true;                ///< false when types had to bin radii (coefficients approximate)
};

/// Resolves types and applies the trap-2 policy. `materials` are the aggregate's materials, resolved.
/// Throws InputError for an empty or inconsistent aggregate (sizes differ, bad index, listed contact open
/// by more than delta0).
GrainSet prepare_grains(const aggregate::Aggregate& agg, const std::vector<Material>& materials, TouchPolicy policy,
                        const MappingOptions& mapping = {}, int max_types = 16);

/// The data file text; box bounds [m]. All numbers "%.17g".
std::string data_file_text(const GrainSet& g, const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi,
                           const std::string& comment);

/// Equilibrium centre distance of grains i and j of `g` (R_i + R_j - delta0 of their pair) [m].
double equilibrium_distance(const GrainSet& g, int i, int j, const MappingOptions& mapping = {});

}  // namespace dustcake::lammps
