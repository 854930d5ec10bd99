#pragma once
// miluphcuda material-file (libconfig) snippet for the Sirono/Geretshauser porosity model (eos.type = 10).
// miluphcuda reads the keys with config_setting_lookup_float into calloc'ed arrays (src/config_parameter.cu):
// a missing key, or one written as an integer ("1000"), silently stays 0.0. Every float key is therefore
// written, always with a '.' or an exponent. The comment block lists what miluphcuda hard-codes.
#include <limits>
#include <string>
#include <vector>

#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

/// Everything eos.type = 10 reads (SI units).
struct SironoParameters {
  sirono::StrengthParams strength;  ///< porsirono_pm, _phi0, _phimax, _delta, _alpha
  double K_0 = 0;       ///< porsirono_K_0 [Pa]: K = K_0 (rho / rho_0)^gamma_K
  double rho_0 = 0;     ///< porsirono_rho_0 [kg m^-3]
  double gamma_K = 0;   ///< porsirono_gamma_K [1]
  double rho_s = 0;     ///< porsirono_rho_s [kg m^-3], phi = rho / rho_s
};

/// From a Sirono strength fit and a power-law bulk-modulus fit K = a (phi/phi_ref)^n:
/// K_0 = a, rho_0 = phi_ref rho_s, gamma_K = n.
SironoParameters sirono_parameters(const FitRecord& strength_fit, const FitRecord& bulk_modulus_fit, double rho_s);

struct MiluphcudaOptions {
  int material_id = 0;
  std::string material_name = "dust";
  double sml = std::numeric_limits<double>::quiet_NaN();  ///< smoothing length [m]; NaN: a comment asks for it
  std::string source;         ///< table file / command the parameters came from (for the comment)
  bool allow_nan_region = false;  ///< write parameters that make miluphcuda produce NaN (phi0 >= 0.125 or phimax <= 0.58)
  /// Write a set whose Sigma DROPS at miluphcuda's plateau (the branch just above phi = 0.125 below 31.45166 Pa x
  /// alpha: a non-monotone Sigma, runaway compaction in an SPH run); with a WARNING line. Off: refused.
  bool allow_plateau_drop = false;
  /// Extra comment lines (e.g. WARNING lines of a forced snippet, the measured shear modulus); each written as "# ...".
  std::vector<std::string> notes;
  /// Shear modulus to write [Pa]; NaN: K_0 / 2 (what miluphcuda sets on yield anyway).
  double shear_modulus = std::numeric_limits<double>::quiet_NaN();
};

/// The snippet: `materials = ( { ID; name; [sml;] eos = { type = 10; porsirono_*...; bulk_modulus;
/// shear_modulus; rho_0 }; } );` preceded by the comment block (hard-coded parts, Sigma at phi = 0.125, the fit
/// residuals and quality figures when fits are given, the compile flags). Throws InputError for non-finite or
/// non-positive parameters, (unless allow_nan_region) for phi0 >= 0.125 or phimax <= 0.58, where miluphcuda would
/// compute pow(negative) = NaN, and (unless allow_plateau_drop) when Sigma drops at phi = 0.125, naming the jump.
std::string miluphcuda_sirono_cfg(const SironoParameters& p, const MiluphcudaOptions& opt = {},
                                  const FitRecord* strength_fit = nullptr, const FitRecord* bulk_modulus_fit = nullptr);

/// Relative tolerance of the plateau rule: a branch value at phi = 0.125 below the plateau by more than this
/// fraction is a drop (the plateau-constrained fit meets it to round-off).
inline constexpr double plateau_drop_tolerance = 1e-6;

/// What `dustcake table miluphcuda` and `table build --miluphcuda` write from a table.
struct MiluphcudaTableOptions {
  std::string strength_fit = "sirono_geretshauser";    ///< the Sirono fit to write
  /// The power-law bulk-modulus fit; "" = bulk_modulus_relaxed_power_law where the table has it (the relaxed
  /// modulus of the live moduli probe: what an SPH step sees, docs/tables.md "Which modulus"), else
  /// bulk_modulus_power_law (the unloading modulus of the expansion probe).
  std::string k_fit;
  /// Write even from a degenerate fit or a set whose Sigma drops at phi = 0.125 (WARNING lines in the comment).
  bool force = false;
  MiluphcudaOptions cfg;                                ///< name, sml, source, allow_nan_region
};
/// The snippet from a table's fits, or a DomainError saying why not: the fits' quality figures (a degenerate fit --
/// a parameter at its bound, a relative error > 100 %, chi2/dof > 10 -- is refused unless forced; a fit from a file
/// that predates the figures is assessed against the file's compressive-strength samples when it has them, else
/// refused unless forced) and the plateau rule (Sigma must not drop at phi = 0.125; the jump is named). The shear
/// modulus key takes the table's shear_modulus at rho_0 when the table has one. InputError for a missing fit.
std::string miluphcuda_from_table(const Table& t, const MiluphcudaTableOptions& o);

/// A float literal that libconfig parses as a float: %.17g, with ".0" added when it has no '.'/exponent.
std::string libconfig_float(double v);

/// Per-particle initial fields miluphcuda's Sirono model requires in the input file (src/io.cu) for a
/// stress-free start at density rho. OUR INFERENCE, not confirmed upstream: rho_0' = rho_c+ = rho_c- = rho,
/// K = K_0 (rho/rho_0)^gamma_K floored at 2000 Pa (the floor miluphcuda applies on yield), flags -1, and the
/// strengths as miluphcuda computes them (Sigma from its piecewise form, T = -10^(2.8 + 1.48 phi) < 0,
/// Y = sqrt(|T| Sigma)).
struct SironoInitialState {
  double rho_0prime = 0, rho_c_plus = 0, rho_c_minus = 0;  ///< [kg m^-3]
  double K = 0;                                            ///< [Pa]
  double compressive_strength = 0, tensile_strength = 0, shear_strength = 0;  ///< [Pa]; T negative
  int flag_rho_0prime = -1, flag_plastic = -1;
};
SironoInitialState sirono_initial_state(const SironoParameters& p, double rho);
/// The nine ASCII input columns after the deviatoric stress, in miluphcuda's order: rho_0prime, rho_c_plus,
/// rho_c_minus, compressive_strength, tensile_strength, K, flag_rho_0prime, flag_plastic, shear_strength
/// (%.17g, space-separated). The HDF5 input uses datasets of the same names.
std::string sirono_initial_state_ascii(const SironoInitialState& s);

/// Names of the float keys miluphcuda_sirono_cfg writes inside eos {} (for tests and docs).
const std::vector<std::string>& miluphcuda_sirono_float_keys();

}  // namespace dustcake::tables
