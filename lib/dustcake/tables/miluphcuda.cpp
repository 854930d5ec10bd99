#include "dustcake/tables/miluphcuda.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"

namespace dustcake::tables {

std::string libconfig_float(double v) {
  if (!std::isfinite(v)) throw InputError("miluphcuda key value", format_number(v), "finite");
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

const std::vector<std::string>& miluphcuda_sirono_float_keys() {
  static const std::vector<std::string> k{"porsirono_K_0",   "porsirono_rho_0", "porsirono_rho_s",
                                          "porsirono_gamma_K", "porsirono_alpha", "porsirono_pm",
                                          "porsirono_phimax", "porsirono_phi0",  "porsirono_delta",
                                          "bulk_modulus",     "shear_modulus",   "rho_0"};
  return k;
}

SironoParameters sirono_parameters(const FitRecord& s, const FitRecord& k, double rho_s) {
  require_positive("rho_s", rho_s, "kg m-3");
  SironoParameters p;
  p.strength = strength_params(s);
  p.K_0 = k.value("a");
  p.rho_0 = k.value("phi_ref") * rho_s;
  p.gamma_K = k.value("n");
  p.rho_s = rho_s;
  return p;
}

std::string miluphcuda_sirono_cfg(const SironoParameters& p, const MiluphcudaOptions& o, const FitRecord* sf,
                                  const FitRecord* kf) {
  const auto& st = p.strength;
  require_positive("porsirono_pm", st.pm, "Pa");
  require_positive("porsirono_delta", st.delta);
  require_positive("porsirono_alpha", st.alpha);
  require_positive("porsirono_K_0", p.K_0, "Pa");
  require_positive("porsirono_rho_0", p.rho_0, "kg m-3");
  require_positive("porsirono_rho_s", p.rho_s, "kg m-3");
  if (!std::isfinite(p.gamma_K)) throw InputError("porsirono_gamma_K", format_number(p.gamma_K), "finite");
  require_in_range("porsirono_phimax", st.phimax, st.phi0, 1.0);
  if (!o.allow_nan_region) {
    if (!(st.phi0 < sirono::phi_plateau))
      throw InputError("porsirono_phi0", format_number(st.phi0),
                       "< 0.125 (miluphcuda computes pow(negative) = NaN for 0.125 < phi < phi0; refit with "
                       "miluphcuda_safe_fit_options())");
    if (!(st.phimax > sirono::phi_cut))
      throw InputError("porsirono_phimax", format_number(st.phimax),
                       "> 0.58 (miluphcuda's hard-coded phi_cut; NaN for phimax < phi < 0.58; refit with "
                       "miluphcuda_safe_fit_options())");
  }
  const double above = sirono::branch(st, sirono::phi_plateau), plateau = st.alpha * sirono::plateau_pa;
  std::ostringstream c;
  c << "# miluphcuda material: Sirono/Geretshauser porosity model (eos.type = 10), SI units.\n"
    << "# Written by dustcake " << version_string << " (" << git_sha << ")"
    << (o.source.empty() ? std::string() : " from " + o.source) << ".\n"
    << "# Compile miluphcuda with SOLID, SIRONO_POROSITY and VON_MISES_PLASTICITY (include/parameter.h).\n"
    << "# miluphcuda reads these keys with config_setting_lookup_float: a missing key or an integer literal\n"
    << "# silently becomes 0.0, so every key is written as a float. eos.type and ID are integers.\n"
    << "#\n"
    << "# Hard-coded in miluphcuda; this fit cannot change them:\n"
    << "#   - Sigma = alpha * 31.45166 Pa for phi <= 0.125 (plateau, src/porosity.cu)\n"
    << "#   - Sigma = DBL_MAX for phi >= 0.58 (cut-off phi_cut; it is not porsirono_phimax)\n"
    << "#   - tensile strength T = -10^(2.8 + 1.48 phi) Pa, no key (src/porosity.cu)\n"
    << "#   - shear strength Y = sqrt(|T| Sigma) (von Mises branch, src/plasticity.cu)\n"
    << "#   - on plastic yield K = K_0 (rho/rho_0)^gamma_K is floored at 2000 Pa; mu = K/2 and\n"
    << "#     E = 9 K mu / (3 K + mu) override the material's moduli (src/pressure.cu)\n"
    << "#   - sound speed sqrt(Sigma/rho) when plastic, sqrt(K/rho_0') when elastic (src/soundspeed.cu)\n"
    << "#\n"
    << "# Jump of Sigma at phi = 0.125: formula " << format_number(above) << " Pa just above, plateau "
    << format_number(plateau) << " Pa at and below: jump " << format_number(above - plateau) << " Pa (ratio "
    << format_number(above / plateau) << ").\n";
  if (st.phi0 >= sirono::phi_plateau || st.phimax <= sirono::phi_cut)
    c << "# WARNING: phi0 >= 0.125 or phimax <= 0.58: miluphcuda will compute NaN strengths in part of "
         "0.125 < phi < 0.58.\n";
  if (sf)
    c << "# Sigma fit: " << sf->n_points << " points, phi in [" << format_number(sf->phi_min) << ", "
      << format_number(sf->phi_max) << "], rms of ln(Sigma/fit) = " << format_number(sf->rms_dlog)
      << "; 1-sigma: pm " << format_number(sf->sigma("pm")) << " Pa, phi0 " << format_number(sf->sigma("phi0"))
      << ", phimax " << format_number(sf->sigma("phimax")) << ", delta " << format_number(sf->sigma("delta")) << ".\n"
      << "# Outside the fitted phi range the formula is an extrapolation.\n";
  if (kf)
    c << "# K fit: " << kf->n_points << " points, phi in [" << format_number(kf->phi_min) << ", "
      << format_number(kf->phi_max) << "], rms of ln(K/fit) = " << format_number(kf->rms_dlog) << ".\n";
  if (!(o.sml > 0)) c << "# sml (smoothing length [m]) is a property of the run, not of the table: add it below.\n";
  const auto f = libconfig_float;
  c << "materials = (\n"
    << "  {\n"
    << "    ID = " << o.material_id << ";\n"
    << "    name = \"" << o.material_name << "\";\n";
  if (o.sml > 0) c << "    sml = " << f(o.sml) << ";\n";
  c << "    eos = {\n"
    << "      type = 10;\n"
    << "      porsirono_K_0 = " << f(p.K_0) << ";\n"
    << "      porsirono_rho_0 = " << f(p.rho_0) << ";\n"
    << "      porsirono_rho_s = " << f(p.rho_s) << ";\n"
    << "      porsirono_gamma_K = " << f(p.gamma_K) << ";\n"
    << "      porsirono_alpha = " << f(st.alpha) << ";\n"
    << "      porsirono_pm = " << f(st.pm) << ";\n"
    << "      porsirono_phimax = " << f(st.phimax) << ";\n"
    << "      porsirono_phi0 = " << f(st.phi0) << ";\n"
    << "      porsirono_delta = " << f(st.delta) << ";\n"
    << "      # initial moduli; miluphcuda recomputes K from the K law and sets mu = K/2\n"
    << "      bulk_modulus = " << f(p.K_0) << ";\n"
    << "      shear_modulus = " << f(0.5 * p.K_0) << ";\n"
    << "      rho_0 = " << f(p.rho_0) << ";\n"
    << "    };\n"
    << "  }\n"
    << ");\n";
  return c.str();
}

}  // namespace dustcake::tables
