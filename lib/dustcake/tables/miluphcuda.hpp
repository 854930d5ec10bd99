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
};

/// The snippet: `materials = ( { ID; name; [sml;] eos = { type = 10; porsirono_*...; bulk_modulus;
/// shear_modulus; rho_0 }; } );` preceded by the comment block (hard-coded parts, the jump at
/// phi = 0.125, the fit residuals when fits are given, the compile flags). Throws InputError for
/// non-finite or non-positive parameters, and (unless allow_nan_region) for phi0 >= 0.125 or
/// phimax <= 0.58, where miluphcuda would compute pow(negative) = NaN.
std::string miluphcuda_sirono_cfg(const SironoParameters& p, const MiluphcudaOptions& opt = {},
                                  const FitRecord* strength_fit = nullptr, const FitRecord* bulk_modulus_fit = nullptr);

/// A float literal that libconfig parses as a float: %.17g, with ".0" added when it has no '.'/exponent.
std::string libconfig_float(double v);

/// Names of the float keys miluphcuda_sirono_cfg writes inside eos {} (for tests and docs).
const std::vector<std::string>& miluphcuda_sirono_float_keys();

}  // namespace dustcake::tables
