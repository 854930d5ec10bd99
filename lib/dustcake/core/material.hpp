#pragma once
// Materials: named, validated sets of grain properties in SI, each value with its source.
// Built-ins are listed by `dustcake materials`; user materials load from TOML with unit suffixes.
#include <optional>
#include <string>
#include <vector>

namespace dustcake {

struct Material {
  std::string name;
  std::string description;
  double surface_energy = 0;    ///< gamma, per surface (work of adhesion 2 gamma) [J m^-2]
  double youngs_modulus = 0;    ///< E [Pa]
  double poisson_ratio = 0;     ///< nu [1]
  double density = 0;           ///< bulk (matrix) density rho [kg m^-3]
  double xi_crit = 0;           ///< critical rolling displacement [m]
  double asperity_epsilon = 0;  ///< PD08 plastic-asperity parameter eps = Y h [J m^-2]; 0 disables
  /// Effective modulus E* for a pair of this material, when the source quotes it directly
  /// (PD08 Table 4.1 gives E* = 2.78e11 dyn/cm^2); otherwise E* = E / (2 (1 - nu^2)). [Pa]
  std::optional<double> effective_modulus;
  double default_radius = 0;           ///< monomer radius used when none is given [m]
  double rolling_multiplier = 1;       ///< stiffening factor on k_r (Seizinger et al. 2012 style) [1]
  double sliding_multiplier = 1;       ///< stiffening factor on k_s [1]
  double twisting_multiplier = 1;      ///< stiffening factor on k_t [1]
  double viscoelastic_time = 0;        ///< T_vis of the viscoelastic damping option (Krijt et al. 2013) [s]
  std::vector<std::string> references; ///< citations, one per value group
  std::string notes;                   ///< provenance notes (how values were chosen)

  /// E* for two grains of this material [Pa].
  double pair_effective_modulus() const;
  /// G = E / (2 (1 + nu)) [Pa].
  double shear_modulus() const;
  /// Throws InputError naming the parameter, value and allowed range for any invalid field.
  void validate() const;
};

/// The built-in materials (silica-pd08, silica-lab, silica-seizinger, ice-dt97, ice-wada).
const std::vector<Material>& builtin_materials();

/// A built-in by name, or a TOML file when `name_or_path` ends in ".toml".
/// Throws InputError listing the available names for an unknown material.
Material find_material(const std::string& name_or_path);

/// Parses a material from TOML text. Keys (values are strings with units unless dimensionless):
///   name, description, surface_energy, youngs_modulus, poisson_ratio, density, xi_crit,
///   asperity_epsilon, effective_modulus, default_radius, rolling_multiplier, sliding_multiplier,
///   twisting_multiplier, viscoelastic_time, references (array of strings), notes.
/// Unknown keys, missing required keys, missing units and out-of-range values are errors.
Material material_from_toml(const std::string& text, const std::string& source_name = "<string>");
Material load_material_toml(const std::string& path);
/// Writes a material back as TOML with units (round-trips through material_from_toml).
std::string material_to_toml(const Material& m);

}  // namespace dustcake
