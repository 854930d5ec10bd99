#include "dustcake/tables/miluphcuda.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/tables/assemble.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/quality.hpp"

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
  const bool drop = !(above >= plateau * (1.0 - plateau_drop_tolerance));
  if (drop && !o.allow_plateau_drop)
    throw InputError("Sigma at phi = 0.125", format_number(above) + " Pa just above the plateau " + format_number(plateau) + " Pa",
                     "at least the plateau (miluphcuda's hard-coded 31.45166 Pa x alpha at and below phi = 0.125): this set "
                     "makes Sigma DROP by " + format_number(plateau - above) + " Pa (to " + format_number(above / plateau) +
                     " of the plateau), a non-monotone Sigma; fit with miluphcuda_plateau_fit_options()");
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
    << format_number(above / plateau) << "): "
    << (drop ? "Sigma DROPS there (non-monotone; written only because it was forced)"
             : std::fabs(above - plateau) <= 1e-6 * plateau ? "continuous, Sigma non-decreasing"
                                                           : "Sigma rises there (non-decreasing)")
    << ".\n";
  if (drop) c << "# WARNING: Sigma drops at phi = 0.125: an SPH run can compact without resistance there.\n";
  for (const auto& n : o.notes) c << "# " << n << "\n";
  if (st.phi0 >= sirono::phi_plateau || st.phimax <= sirono::phi_cut)
    c << "# WARNING: phi0 >= 0.125 or phimax <= 0.58: miluphcuda will compute NaN strengths in part of "
         "0.125 < phi < 0.58.\n";
  if (sf)
    c << "# Sigma fit: " << sf->n_points << " points, phi in [" << format_number(sf->phi_min) << ", "
      << format_number(sf->phi_max) << "], rms of ln(Sigma/fit) = " << format_number(sf->rms_dlog)
      << "; 1-sigma: pm " << format_number(sf->sigma("pm")) << " Pa, phi0 " << format_number(sf->sigma("phi0"))
      << ", phimax " << format_number(sf->sigma("phimax")) << ", delta " << format_number(sf->sigma("delta")) << ".\n"
      << "# Outside the fitted phi range the formula is an extrapolation.\n";
  if (sf)
    if (const auto q = stored_quality(*sf)) c << "# Sigma fit quality: " << q->summary() << ".\n";
  if (kf)
    if (const auto q = stored_quality(*kf)) c << "# K fit quality: " << q->summary() << ".\n";
  if (kf)
    c << "# K fit (" << kf->name << "): " << kf->n_points << " points, phi in [" << format_number(kf->phi_min) << ", "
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
    << "      shear_modulus = " << f(std::isfinite(o.shear_modulus) ? o.shear_modulus : 0.5 * p.K_0) << ";\n"
    << "      rho_0 = " << f(p.rho_0) << ";\n"
    << "    };\n"
    << "  }\n"
    << ");\n";
  return c.str();
}

namespace {

/// Quality of a stored Sirono fit from a file that predates the quality figures: against the file's own
/// compressive-strength samples, binned per seed as table build does (compression_points).
std::optional<FitQuality> assess_from_samples(const Table& t, const FitRecord& f) {
  const CompressionPoints cp = compression_points(t);
  if (cp.source != "binned samples") return std::nullopt;
  std::vector<double> phi, q, sl;
  for (std::size_t i = 0; i < cp.phi.size(); ++i)
    if (cp.phi[i] >= f.phi_min - 1e-12 && cp.phi[i] <= f.phi_max + 1e-12) {
      phi.push_back(cp.phi[i]);
      q.push_back(cp.sigma_pa[i]);
      sl.push_back(cp.sigma_ln[i]);
    }
  if (phi.size() < 5) return std::nullopt;
  try {
    // The bounds its parametrisation had (fit_sirono_strength): phi0 below the data (and 0.125), phimax in (the
    // top of the data or 0.58, 1).
    FitRecord g = f;
    for (auto& par : g.parameters) {
      if (par.name == "phi0") par.upper = std::min(phi.front(), sirono::phi_plateau);
      if (par.name == "phimax") {
        par.lower = std::max(phi.back(), sirono::phi_cut);
        par.upper = 1.0;
      }
      if (par.name == "pm" || par.name == "delta") par.lower = 0.0;
    }
    return assess_fit(g, phi, q, sl);
  } catch (const Error&) {
    return std::nullopt;
  }
}

/// The same for a power-law fit of a probed quantity: against the file's samples of that quantity, grouped into
/// nodes as table build does (sample_nodes).
std::optional<FitQuality> assess_power_law_from_samples(const Table& t, const FitRecord& f) {
  for (const auto& s : t.provenance.samples)
    if (s.quantity == f.quantity) {
      const SampleNodes n = sample_nodes(s);
      if (n.phi.size() < 3) return std::nullopt;
      FitRecord g = f;
      for (auto& par : g.parameters)
        if (par.name == "a") par.lower = 0.0;
      return assess_fit(g, n.phi, n.value, n.sigma_ln);
    }
  return std::nullopt;
}

}  // namespace

CompressionPoints compression_points(const Table& t) {
  CompressionPoints out;
  const SampleSet* raw = nullptr;
  for (const auto& s : t.provenance.samples)
    if (s.quantity == "compressive_strength") raw = &s;
  if (raw && raw->seed.size() == raw->phi.size() && !raw->phi.empty()) {
    std::vector<RunRecord> runs;
    std::vector<std::uint64_t> seeds;
    for (std::size_t i = 0; i < raw->phi.size(); ++i) {
      std::size_t k = 0;
      while (k < seeds.size() && seeds[k] != raw->seed[i]) ++k;
      if (k == seeds.size()) {
        seeds.push_back(raw->seed[i]);
        runs.emplace_back();
        runs.back().seed = raw->seed[i];
      }
      experiments::IsotropicSample x;
      x.filling_factor = raw->phi[i];
      x.pressure = raw->value[i];
      runs[k].samples.push_back(x);
    }
    try {
      const CompressionCurve cc = compression_curve(runs, static_cast<int>(runs.size()));
      // Inside the table's own simulated range of Sigma (the build's bins; the re-binned samples may reach a bin
      // further).
      const Quantity* q = t.find("compressive_strength");
      for (const auto& b : cc.used) {
        if (q && (b.phi < q->valid_phi_min * (1 - 1e-9) || b.phi > q->valid_phi_max * (1 + 1e-9))) continue;
        out.phi.push_back(b.phi);
        out.sigma_pa.push_back(b.pressure);
        out.sigma_ln.push_back(std::max(0.01, b.sigma / b.pressure));  // compressive_strength_curve's floor
      }
      out.source = "binned samples";
      return out;
    } catch (const Error&) {
      out = {};
    }
  }
  if (const Quantity* q = t.find("compressive_strength")) {
    for (std::size_t i = 0; i < q->values.size(); ++i) {
      const bool measured = !q->flags.empty() && q->flags[i] == static_cast<std::uint8_t>(PointFlag::measured);
      const bool bound = !q->bounds.empty() && q->bounds[i] != 0;
      if (!measured || bound || !(q->values[i] > 0) || !std::isfinite(q->values[i])) continue;
      out.phi.push_back(t.phi[i]);
      out.sigma_pa.push_back(q->values[i]);
      out.sigma_ln.push_back(q->sigma.empty() ? 0.01 : std::max(0.01, q->sigma[i] / q->values[i]));
    }
    if (!out.phi.empty()) out.source = "measured nodes";
  }
  return out;
}

namespace {
constexpr std::array<Keyword<MiluphcudaModel>, 3> kMiluphcudaModels{
    {{MiluphcudaModel::automatic, "auto"}, {MiluphcudaModel::sirono, "sirono"}, {MiluphcudaModel::palpha, "palpha"}}};
}  // namespace

MiluphcudaModel parse_miluphcuda_model(const std::string& s, const std::string& option) {
  return parse_keyword(kMiluphcudaModels, s, option,
                       "auto (the Sirono snippet when its fits pass, else the P-alpha one), sirono or palpha");
}
std::string to_string(MiluphcudaModel m) { return std::string(keyword_of(kMiluphcudaModels, m)); }

const std::vector<std::string>& miluphcuda_palpha_float_keys() {
  static const std::vector<std::string> k{"porjutzi_p_elastic", "porjutzi_p_transition", "porjutzi_p_compacted",
                                          "porjutzi_alpha_0",   "porjutzi_alpha_e",      "porjutzi_alpha_t",
                                          "porjutzi_n1",        "porjutzi_n2",           "cs_porous",
                                          "bulk_modulus",       "shear_modulus",         "rho_0",
                                          "n",                  "rho_limit"};
  return k;
}

std::string miluphcuda_palpha_cfg(const PalphaParameters& p, const MiluphcudaOptions& o, const FitRecord* cf) {
  const auto& c = p.crush;
  if (c.style != 0 && c.style != 1) throw InputError("crushcurve_style", std::to_string(c.style), "0 or 1");
  require_positive("porjutzi_p_elastic", c.p_e, "Pa");
  if (!(c.p_s > c.p_e) || !std::isfinite(c.p_s))
    throw InputError("porjutzi_p_compacted", format_number(c.p_s), "> porjutzi_p_elastic = " + format_number(c.p_e) + " Pa, finite");
  if (c.style == 1 && !(c.p_t > c.p_e && c.p_t <= c.p_s))
    throw InputError("porjutzi_p_transition", format_number(c.p_t),
                     "in (p_elastic, p_compacted] = (" + format_number(c.p_e) + ", " + format_number(c.p_s) + "] Pa");
  if (!(c.alpha_0 > 1) || !std::isfinite(c.alpha_0)) throw InputError("porjutzi_alpha_0", format_number(c.alpha_0), "> 1, finite");
  if (c.style == 1) {
    if (!(c.alpha_e > 1) || !std::isfinite(c.alpha_e)) throw InputError("porjutzi_alpha_e", format_number(c.alpha_e), "> 1, finite");
    require_in_range("porjutzi_alpha_t", c.alpha_t, 1.0, c.alpha_e);
    require_positive("porjutzi_n1", c.n1);
    require_positive("porjutzi_n2", c.n2);
    if (!palpha::miluphcuda_pow_safe(c))
      throw InputError("porjutzi_n1, porjutzi_n2", format_number(c.n1) + ", " + format_number(c.n2),
                       "n1 |ln(p_transition - p_elastic)| and n2 |ln(p_compacted - p_elastic)| < 708 (miluphcuda computes "
                       "pow(p_t - p, n1 - 1)/pow(p_t - p_e, n1) in Pa: beyond it inf/inf = NaN in dalphadp)");
  }
  require_positive("cs_porous", p.cs_porous, "m/s");
  require_positive("bulk_modulus", p.bulk_modulus, "Pa");
  require_positive("shear_modulus", p.shear_modulus, "Pa");
  require_positive("rho_0", p.rho_0, "kg m-3");
  require_positive("n", p.murnaghan_n);
  require_in_range("rho_limit", p.rho_limit, 0.0, 1.0);
  const double cs_solid = std::sqrt(p.bulk_modulus / p.rho_0 / c.alpha_0);
  std::ostringstream h;
  h << "# miluphcuda material: P-alpha porosity model (Jutzi et al. 2008) on a Murnaghan matrix (eos.type = 6), SI units.\n"
    << "# Written by dustcake " << version_string << " (" << git_sha << ")"
    << (o.source.empty() ? std::string() : " from " + o.source) << ".\n"
    << "# Compile miluphcuda with PALPHA_POROSITY (include/parameter.h; SOLID for the deviatoric stress, and\n"
    << "# STRESS_PALPHA_POROSITY to scale it with the distention). Keys are read with config_setting_lookup_float (a\n"
    << "# missing key or an integer literal silently becomes 0.0): every float key is written with a '.'; eos.type,\n"
    << "# crushcurve_style and ID are integers (config_setting_lookup_int).\n"
    << "# Why type 6: the table knows the matrix through its density and elastic moduli only; Tillotson (type 5) needs\n"
    << "# energies and coefficients (till_*) the table does not measure, and quasi-static compaction at P << K_s\n"
    << "# does not reach them.\n"
    << "#\n"
    << "# The crush curve (src/pressure.cu, calculatePressure: dalphadp; alpha = 1/phi, P = p_solid/alpha; alpha\n"
    << "# is advanced by dalphadt <= 0, src/internal_forces.cu), crushcurve_style " << c.style << ":\n";
  if (c.style == 0)
    h << "#   alpha(P) = 1 + (alpha_0 - 1)((p_compacted - P)/(p_compacted - p_elastic))^2 for p_elastic < P < p_compacted\n";
  else
    h << "#   alpha(P) = 1 + (alpha_0 - 1)/(alpha_e - 1) [(alpha_e - alpha_t)((p_transition - P)/(p_transition - p_elastic))^n1\n"
      << "#              (P < p_transition) + (alpha_t - 1)((p_compacted - P)/(p_compacted - p_elastic))^n2]\n";
  h << "#   dalpha/dp = 0 for P <= p_elastic (elastic) and for P >= p_compacted (alpha = 1). The table's compressive\n"
    << "#   strength is this curve read as P = Sigma(phi) at alpha = 1/phi.\n"
    << "# Start the particles at alpha_jutzi = porjutzi_alpha_0 = " << format_number(c.alpha_0) << " (phi = "
    << format_number(1.0 / c.alpha_0) << ", rho = " << format_number(p.rho_0 / c.alpha_0) << " kg m-3) and p <= p_elastic:\n"
    << "#   miluphcuda integrates dalpha/dp from the initial alpha, so a particle that starts elsewhere does not follow\n"
    << "#   the table. /alpha_jutzi and /p must be in the input file.\n"
    << "# miluphcuda also limits the pressure change per time step to porjutzi_p_elastic (src/config_parameter.cu,\n"
    << "#   max_abs_pressure_change).\n";
  if (cf) {
    h << "# Crush-curve fit " << cf->name << ": " << cf->n_points << " points, phi in [" << format_number(cf->phi_min) << ", "
      << format_number(cf->phi_max) << "], rms of ln(Sigma/fit) = " << format_number(cf->rms_dlog) << ".\n";
    if (const auto q = stored_quality(*cf)) h << "# Crush-curve fit quality: " << q->summary() << ".\n";
    h << "# NOT REPRESENTED outside phi in [" << format_number(cf->phi_min) << ", " << format_number(cf->phi_max)
      << "]: below, the material is elastic (no crushing below p_elastic);\n"
      << "#   above, the curve runs on to alpha = 1 at p_compacted = " << format_number(c.p_s)
      << " Pa, an extrapolation of the form, not the table.\n";
  }
  h << "# Sound speed (src/soundspeed.cu): linear in alpha from cs_porous at alpha_0 to sqrt(bulk_modulus/(rho_0 alpha_0))\n"
    << "#   = " << format_number(cs_solid) << " m/s at alpha = 1 (src/config_parameter.cu, cs_solid); the table's c_s(phi)\n"
    << "#   is followed only at alpha_0 (cs_porous = the table's sound_speed there).\n"
    << "# Not set by this snippet: the tensile and shear strength (the plasticity model's keys; the P-alpha model has\n"
    << "#   no tensile strength), the time step and the smoothing length.\n"
    << "# Matrix (the material's): bulk_modulus = E/(3(1 - 2 nu)), shear_modulus = E/(2(1 + nu)), rho_0 = matrix density;\n"
    << "#   Murnaghan n = " << format_number(p.murnaghan_n) << " (miluphcuda's default: p_solid = K_s (eta - 1), the table knows no\n"
    << "#   matrix exponent), rho_limit = " << format_number(p.rho_limit) << " (miluphcuda's default: p_solid = 0 below eta = rho alpha/rho_0 = rho_limit).\n";
  for (const auto& n : o.notes) h << "# " << n << "\n";
  if (!(o.sml > 0)) h << "# sml (smoothing length [m]) is a property of the run, not of the table: add it below.\n";
  const auto f = libconfig_float;
  h << "materials = (\n"
    << "  {\n"
    << "    ID = " << o.material_id << ";\n"
    << "    name = \"" << o.material_name << "\";\n";
  if (o.sml > 0) h << "    sml = " << f(o.sml) << ";\n";
  h << "    eos = {\n"
    << "      type = 6;\n"
    << "      crushcurve_style = " << c.style << ";\n"
    << "      porjutzi_p_elastic = " << f(c.p_e) << ";\n"
    << "      porjutzi_p_transition = " << f(c.p_t) << ";\n"
    << "      porjutzi_p_compacted = " << f(c.p_s) << ";\n"
    << "      porjutzi_alpha_0 = " << f(c.alpha_0) << ";\n"
    << "      porjutzi_alpha_e = " << f(c.alpha_e) << ";\n"
    << "      porjutzi_alpha_t = " << f(c.alpha_t) << ";\n"
    << "      porjutzi_n1 = " << f(c.n1) << ";\n"
    << "      porjutzi_n2 = " << f(c.n2) << ";\n"
    << "      cs_porous = " << f(p.cs_porous) << ";\n"
    << "      bulk_modulus = " << f(p.bulk_modulus) << ";\n"
    << "      shear_modulus = " << f(p.shear_modulus) << ";\n"
    << "      rho_0 = " << f(p.rho_0) << ";\n"
    << "      n = " << f(p.murnaghan_n) << ";\n"
    << "      rho_limit = " << f(p.rho_limit) << ";\n"
    << "    };\n"
    << "  }\n"
    << ");\n";
  return h.str();
}

namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep = "; ") {
  std::string all;
  for (const auto& r : v) all += (all.empty() ? "" : sep) + r;
  return all;
}

bool has_range(const MiluphcudaTableOptions& o) { return std::isfinite(o.phi_lo) || std::isfinite(o.phi_hi); }

/// The compression points inside the options' phi range.
CompressionPoints points_in_range(const Table& t, const MiluphcudaTableOptions& o) {
  CompressionPoints all = compression_points(t), out;
  out.source = all.source;
  const double lo = std::isfinite(o.phi_lo) ? o.phi_lo : 0.0, hi = std::isfinite(o.phi_hi) ? o.phi_hi : 1.0;
  for (std::size_t i = 0; i < all.phi.size(); ++i)
    if (all.phi[i] >= lo - 1e-12 && all.phi[i] <= hi + 1e-12) {
      out.phi.push_back(all.phi[i]);
      out.sigma_pa.push_back(all.sigma_pa[i]);
      out.sigma_ln.push_back(all.sigma_ln[i]);
    }
  return out;
}

/// max |ln(fit / table Sigma)| over the table's grid points inside the fit's phi range (and its ends).
void compare_with_table(const Table& t, MiluphcudaCandidate& c) {
  const Quantity* q = t.find("compressive_strength");
  if (!q || !c.fit) return;
  std::vector<double> ph{c.fit->phi_min, c.fit->phi_max};
  for (double x : t.phi)
    if (x > c.fit->phi_min && x < c.fit->phi_max) ph.push_back(x);
  double worst = -1, where = 0;
  for (double x : ph) {
    const double v = fit_value(*c.fit, x), s = evaluate(t, *q, x).value;
    if (!(v > 0 && s > 0) || !std::isfinite(v) || !std::isfinite(s)) continue;
    const double d = std::fabs(std::log(v / s));
    if (d > worst) {
      worst = d;
      where = x;
    }
  }
  if (worst >= 0) {
    c.max_abs_dln = worst;
    c.max_abs_dln_phi = where;
  }
}

/// The largest miss of the fit against the table inside its range, as a comment line (a WARNING beyond a factor 2:
/// the degenerate rule weighs each point by its error, and the bins near a steep rise carry large ones).
void add_miss_note(const MiluphcudaCandidate& c, MiluphcudaOptions& mo) {
  if (!std::isfinite(c.max_abs_dln)) return;
  const std::string line = "max |ln(Sigma_fit/Sigma_table)| over the fitted range = " + format_number(c.max_abs_dln) + " (a factor " +
                           format_number(std::exp(c.max_abs_dln)) + ", at phi = " + format_number(c.max_abs_dln_phi) + ")";
  mo.notes.push_back(c.max_abs_dln > std::log(2.0) ? "WARNING: " + line + ": the fit passes the degenerate rule on the points' "
                                                                          "errors but misses the table by more than 2x there"
                                                   : line);
}

std::string range_text(double lo, double hi) { return "phi in [" + format_number(lo) + ", " + format_number(hi) + "]"; }

struct SironoPlan {
  MiluphcudaCandidate cand;
  SironoParameters sp;
  MiluphcudaOptions mo;
  FitRecord kf;
};

/// The Sirono candidate: the stored fits (or, with a phi range, the plateau fit made now on the range's points)
/// against the degenerate rule and the plateau rule. InputError for a missing fit.
SironoPlan sirono_plan(const Table& t, const MiluphcudaTableOptions& o) {
  SironoPlan pl;
  auto& cand = pl.cand;
  cand.assessed = true;
  const FitRecord* sf = nullptr;
  const FitRecord* kf = nullptr;
  std::string k_fit = o.k_fit;
  if (k_fit.empty()) {
    k_fit = "bulk_modulus_power_law";
    for (const auto& f : t.fits)
      if (f.name == "bulk_modulus_relaxed_power_law") k_fit = f.name;
  }
  for (const auto& f : t.fits) {
    if (f.name == o.strength_fit) sf = &f;
    if (f.name == k_fit) kf = &f;
  }
  if (!sf) throw InputError("fit", o.strength_fit, "a Sirono fit of the table (/fits/" + o.strength_fit + ")");
  if (!kf)
    throw InputError("--k-fit", k_fit,
                     "a power-law bulk-modulus fit of the table (this table has none: the fit needs >= 3 bulk-modulus "
                     "nodes with K > 2 sigma_K, see the bulk_modulus method; a higher --quality gives more probes)");
  pl.kf = *kf;
  MiluphcudaOptions& mo = pl.mo;
  mo = o.cfg;
  auto& refusals = cand.refusals;
  auto check = [&](const FitRecord& f, const char* what) -> std::optional<FitQuality> {
    std::optional<FitQuality> q = stored_quality(f);
    std::string origin = "stored";
    if (!q) {
      q = std::string(what) == "Sigma" ? assess_from_samples(t, f) : assess_power_law_from_samples(t, f);
      origin = "assessed now against the file's " + f.quantity + " samples (the file predates the quality figures)";
    }
    if (!q) {
      refusals.push_back(std::string(what) + " fit " + f.name + ": no quality figures (a file that predates them, without samples to "
                         "assess it against)");
      return q;
    }
    if (origin != "stored") mo.notes.push_back(std::string(what) + " fit " + f.name + " quality (" + origin + "): " + q->summary());
    if (q->degenerate) refusals.push_back(std::string(what) + " fit " + f.name + " is degenerate: " + q->summary());
    return q;
  };
  if (has_range(o)) {
    // The plateau-continuous fit made now on the range's points (the form miluphcuda evaluates).
    const CompressionPoints pts = points_in_range(t, o);
    FitRecord g;
    try {
      FitOptions fo = miluphcuda_plateau_fit_options();
      std::vector<double> ph, q, sl;
      for (std::size_t i = 0; i < pts.phi.size(); ++i)
        if (pts.phi[i] > sirono::phi_plateau * (1 + 1e-12)) {
          ph.push_back(pts.phi[i]);
          q.push_back(pts.sigma_pa[i]);
          sl.push_back(pts.sigma_ln[i]);
        }
      fo.sigma_ln = sl;
      g = fit_sirono_strength(ph, q, fo);
      g.name = o.strength_fit + "_phi_range";
      scale_covariance(g, ph, q, sl);
      store_quality(g, assess_fit(g, ph, q, sl));
      set_extra_text(g, "note", "made by table miluphcuda on the table's compression data in " +
                                    range_text(o.phi_lo, o.phi_hi) + " (" + pts.source + ")");
    } catch (const Error& e) {
      cand.fit_name = o.strength_fit + "_phi_range";
      refusals.push_back("the Sirono fit on " + range_text(o.phi_lo, o.phi_hi) + " is not possible: " + e.what());
      return pl;
    }
    cand.fit = g;
    mo.notes.push_back("Sigma fit " + g.name + ": refitted on the table's compression data in " + range_text(o.phi_lo, o.phi_hi) +
                       "; outside it miluphcuda's Sigma is NOT the table's (the form's extrapolation; the plateau below 0.125)");
  } else {
    cand.fit = *sf;
  }
  const FitRecord& use = *cand.fit;
  cand.fit_name = use.name;
  cand.quality = check(use, "Sigma");
  check(*kf, "K");
  pl.sp = sirono_parameters(use, *kf, t.material.matrix_density);
  const SironoParameters& sp = pl.sp;
  const double above = sirono::branch(sp.strength, sirono::phi_plateau), plateau = sp.strength.alpha * sirono::plateau_pa;
  if (!(above >= plateau * (1.0 - plateau_drop_tolerance))) {
    std::string jump = "Sigma of " + use.name + " drops at miluphcuda's plateau: " + format_number(plateau) + " Pa at phi = 0.125, " +
                       format_number(above) + " Pa just above (a jump of " + format_number(above - plateau) + " Pa, ratio " +
                       format_number(above / plateau) + ")";
    for (const auto& f : t.fits)
      if (f.name == "sirono_geretshauser_nan_safe" && f.name != use.name) {
        const double a2 = sirono::branch(strength_params(f), sirono::phi_plateau);
        jump += "; the unconstrained NaN-safe fit would jump to " + format_number(a2) + " Pa (ratio " + format_number(a2 / sirono::plateau_pa) + ")";
      }
    refusals.push_back(jump);
  }
  if (const Quantity* g = t.find("shear_modulus")) {
    const double phi_ref = kf->value("phi_ref");
    mo.shear_modulus = evaluate(t, *g, phi_ref).value;
    mo.notes.push_back("shear_modulus: the table's measured G at rho_0 (phi = " + format_number(phi_ref) +
                       "); miluphcuda's Sirono model overrides it with mu = K/2 on plastic yield");
  }
  compare_with_table(t, cand);
  add_miss_note(cand, mo);
  return pl;
}

struct PalphaPlan {
  MiluphcudaCandidate cand;
  PalphaParameters pp;
  MiluphcudaOptions mo;
};

/// The P-alpha candidate: the crush curve fitted now to the table's compression data (the stored palpha_jutzi fit
/// where the table has one and no range is asked), styles 0 and 1 unless one is asked, the better one that passes.
PalphaPlan palpha_plan(const Table& t, const MiluphcudaTableOptions& o) {
  PalphaPlan pl;
  auto& cand = pl.cand;
  cand.assessed = true;
  cand.fit_name = "palpha_jutzi";
  pl.mo = o.cfg;
  const FitRecord* stored = nullptr;
  for (const auto& f : t.fits)
    if (f.name == "palpha_jutzi") stored = &f;
  if (stored && !has_range(o) && (o.crushcurve_style < 0 || extra_number(*stored, "crushcurve_style") == o.crushcurve_style)) {
    cand.fit = *stored;
    cand.quality = stored_quality(*stored);
    cand.crushcurve_style = static_cast<int>(extra_number(*stored, "crushcurve_style").value_or(1));
    cand.style_choice = "the table's stored fit";
  } else {
    const CompressionPoints pts = points_in_range(t, o);
    if (pts.phi.size() < 5) {
      cand.refusals.push_back("the P-alpha fit needs >= 5 compression points" +
                              (has_range(o) ? " in " + range_text(o.phi_lo, o.phi_hi) : std::string()) + ", the table has " +
                              std::to_string(pts.phi.size()));
      return pl;
    }
    std::vector<int> styles = o.crushcurve_style >= 0 ? std::vector<int>{o.crushcurve_style} : std::vector<int>{1, 0};
    struct Tried {
      int style;
      FitRecord f;
      FitQuality q;
    };
    std::vector<Tried> tried;
    std::vector<std::string> failed;
    for (int st : styles) {
      try {
        FitOptions fo;
        fo.sigma_ln = pts.sigma_ln;
        FitRecord f = fit_palpha_crush_curve(pts.phi, pts.sigma_pa, st, fo);
        scale_covariance(f, pts.phi, pts.sigma_pa, pts.sigma_ln);
        const FitQuality q = assess_fit(f, pts.phi, pts.sigma_pa, pts.sigma_ln);
        store_quality(f, q);
        set_extra_text(f, "note", "made by table miluphcuda on the table's compression data (" + pts.source + ") in " +
                                      range_text(f.phi_min, f.phi_max));
        tried.push_back({st, f, q});
      } catch (const Error& e) {
        failed.push_back("style " + std::to_string(st) + ": " + e.what());
      }
    }
    if (tried.empty()) {
      cand.refusals.push_back("the P-alpha fit is not possible: " + join(failed));
      return pl;
    }
    // The better style: one that passes the degenerate rule before one that does not, then the lower chi2/dof.
    std::size_t k = 0;
    for (std::size_t i = 1; i < tried.size(); ++i) {
      const bool bi = !tried[i].q.degenerate, bk = !tried[k].q.degenerate;
      if ((bi && !bk) || (bi == bk && tried[i].q.chi2_dof < tried[k].q.chi2_dof)) k = i;
    }
    std::string choice;
    for (const auto& x : tried)
      choice += (choice.empty() ? "" : "; ") + std::string("style ") + std::to_string(x.style) + ": " + x.q.summary();
    cand.style_choice = tried.size() == 1 ? "crushcurve_style " + std::to_string(tried[k].style) + " as asked (" + choice + ")"
                                          : "crushcurve_style " + std::to_string(tried[k].style) +
                                                " (passing the degenerate rule first, then the lower chi2/dof; " + choice + ")";
    cand.fit = tried[k].f;
    cand.quality = tried[k].q;
    cand.crushcurve_style = tried[k].style;
  }
  const FitRecord& f = *cand.fit;
  if (!cand.quality) cand.refusals.push_back("crush-curve fit " + f.name + ": no quality figures");
  else if (cand.quality->degenerate)
    cand.refusals.push_back("crush-curve fit " + f.name + " (crushcurve_style " + std::to_string(cand.crushcurve_style) +
                            ", " + range_text(f.phi_min, f.phi_max) + ") is degenerate: " + cand.quality->summary());
  compare_with_table(t, cand);
  // The matrix and cs_porous.
  PalphaParameters& pp = pl.pp;
  pp.crush = crush_curve(f);
  const auto& m = t.material;
  if (!(m.youngs_modulus > 0) || !(m.poisson_ratio > -1 && m.poisson_ratio < 0.5) || !(m.matrix_density > 0)) {
    cand.refusals.push_back("the table's material lacks the matrix's E, nu or density (E = " + format_number(m.youngs_modulus) +
                            " Pa, nu = " + format_number(m.poisson_ratio) + ")");
    return pl;
  }
  pp.bulk_modulus = m.youngs_modulus / (3.0 * (1.0 - 2.0 * m.poisson_ratio));
  pp.shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  pp.rho_0 = m.matrix_density;
  const double phi0 = 1.0 / pp.crush.alpha_0;
  const Quantity* cs = t.find("sound_speed");
  if (!cs) {
    cand.refusals.push_back("the table has no sound_speed for cs_porous");
    return pl;
  }
  const auto e = evaluate(t, *cs, phi0);
  pp.cs_porous = e.value;
  pl.mo.notes.push_back("cs_porous: the table's sound_speed at phi = " + format_number(phi0) + " (alpha_0)" +
                        ((e.flags & (DUSTCAKE_FLAG_BELOW_VALID | DUSTCAKE_FLAG_ABOVE_VALID)) ? ", OUTSIDE its measured phi range [" +
                                                                                                   format_number(cs->valid_phi_min) + ", " +
                                                                                                   format_number(cs->valid_phi_max) + "]"
                                                                                             : std::string()) +
                        ((e.flags & (DUSTCAKE_FLAG_LOWER_BOUND | DUSTCAKE_FLAG_UPPER_BOUND)) ? " (a bound there, not an estimate)" : ""));
  if (const Quantity* g = t.find("shear_modulus"))
    pl.mo.notes.push_back("the table's measured shear modulus at alpha_0 is " + format_number(evaluate(t, *g, phi0).value) +
                          " Pa; shear_modulus below is the matrix's (P-alpha scales the deviatoric response with the distention "
                          "only under STRESS_PALPHA_POROSITY)");
  pl.mo.notes.push_back("crush-curve style: " + cand.style_choice);
  add_miss_note(cand, pl.mo);
  return pl;
}

std::string candidate_text(const char* model, const MiluphcudaCandidate& c) {
  return std::string(model) + " (" + (c.fit_name.empty() ? std::string("no fit") : c.fit_name) + "): " + join(c.refusals);
}

}  // namespace

MiluphcudaSnippet miluphcuda_snippet(const Table& t, const MiluphcudaTableOptions& o) {
  if (has_range(o)) {
    const double lo = std::isfinite(o.phi_lo) ? o.phi_lo : 0.0, hi = std::isfinite(o.phi_hi) ? o.phi_hi : 1.0;
    if (!(lo >= 0 && hi <= 1 && lo < hi))
      throw InputError("--miluphcuda-phi-range", format_number(lo) + ":" + format_number(hi), "lo:hi with 0 <= lo < hi <= 1");
  }
  MiluphcudaSnippet out;
  std::optional<SironoPlan> sp;
  std::optional<PalphaPlan> pp;
  if (o.model != MiluphcudaModel::palpha) {
    try {
      sp = sirono_plan(t, o);
    } catch (const InputError& e) {
      if (o.model == MiluphcudaModel::sirono) throw;
      sp.emplace();
      sp->cand.assessed = true;
      sp->cand.fit_name = o.strength_fit;
      sp->cand.refusals.push_back(std::string("no Sirono snippet: ") + e.what());
    }
    out.sirono = sp->cand;
  }
  const bool sirono_ok = sp && sp->cand.refusals.empty();
  if (o.model == MiluphcudaModel::palpha || (o.model == MiluphcudaModel::automatic && !sirono_ok)) {
    pp = palpha_plan(t, o);
    out.palpha = pp->cand;
  }
  const bool palpha_ok = pp && pp->cand.refusals.empty();
  auto write_sirono = [&](bool forced) {
    MiluphcudaOptions mo = sp->mo;
    if (forced) {
      for (const auto& r : sp->cand.refusals) mo.notes.push_back("WARNING (forced): " + r);
      mo.allow_plateau_drop = true;
    }
    if (o.model == MiluphcudaModel::automatic)
      mo.notes.push_back("model: sirono (--miluphcuda-model auto: " + out.why + ")");
    out.model = MiluphcudaModel::sirono;
    out.forced = forced;
    out.phi_lo = sp->cand.fit->phi_min;
    out.phi_hi = sp->cand.fit->phi_max;
    out.cfg = miluphcuda_sirono_cfg(sp->sp, mo, &*sp->cand.fit, &sp->kf);
  };
  auto write_palpha = [&](bool forced) {
    MiluphcudaOptions mo = pp->mo;
    if (forced)
      for (const auto& r : pp->cand.refusals) mo.notes.push_back("WARNING (forced): " + r);
    mo.notes.insert(mo.notes.begin(), "model: palpha (" + out.why + ")");
    out.model = MiluphcudaModel::palpha;
    out.forced = forced;
    out.phi_lo = pp->cand.fit->phi_min;
    out.phi_hi = pp->cand.fit->phi_max;
    out.cfg = miluphcuda_palpha_cfg(pp->pp, mo, &*pp->cand.fit);
  };
  const std::string force_hint = " (force with --miluphcuda-force / --force)";
  // A refusal: on the whole range (not forced) with the phi ranges whose snippet passes, each with its command.
  auto refuse = [&](std::string msg) {
    MiluphcudaRangeScan scan;
    if (!has_range(o) && o.scan_phi_ranges) {
      scan = miluphcuda_scan_phi_ranges(t, o);
      msg += "\n" + scan.text();
    }
    return MiluphcudaRefused(msg, out, scan);
  };
  if (o.model == MiluphcudaModel::sirono) {
    if (!sirono_ok && !o.force) throw refuse("miluphcuda snippet not written: " + join(sp->cand.refusals) + force_hint);
    out.why = sirono_ok ? "asked for (--miluphcuda-model sirono); its fits pass" : "asked for and FORCED: " + join(sp->cand.refusals);
    write_sirono(!sirono_ok);
    return out;
  }
  if (o.model == MiluphcudaModel::palpha) {
    if (!palpha_ok && (!o.force || !pp->cand.fit || !(pp->pp.cs_porous > 0)))
      throw refuse("miluphcuda snippet not written: " + candidate_text("P-alpha", pp->cand) + force_hint);
    out.why = palpha_ok ? "asked for (--miluphcuda-model palpha); its fit passes" : "asked for and FORCED: " + join(pp->cand.refusals);
    write_palpha(!palpha_ok);
    return out;
  }
  if (sirono_ok) {
    out.why = "the Sirono fits pass the degenerate rule and the plateau rule";
    write_sirono(false);
    return out;
  }
  if (palpha_ok) {
    out.why = "--miluphcuda-model auto: the Sirono snippet is refused (" + join(sp->cand.refusals) +
              "); the P-alpha crush-curve fit passes";
    write_palpha(false);
    return out;
  }
  const std::string both = join(sp->cand.refusals) + "; and no P-alpha snippet: " + candidate_text("P-alpha", pp->cand);
  if (!o.force)
    throw refuse("miluphcuda snippet not written: " + both +
                      (has_range(o) ? force_hint
                                    : " (force with --miluphcuda-force / --force, or fit only the phi range your run visits "
                                      "with --miluphcuda-phi-range LO:HI)"));
  // Forced with both refused: the Sirono snippet as before (--miluphcuda-force kept as it was), else P-alpha.
  out.why = "FORCED, both refused: " + both;
  if (sp->cand.fit) {
    try {
      write_sirono(true);
      return out;
    } catch (const InputError&) {
      if (!pp->cand.fit || !(pp->pp.cs_porous > 0)) throw;  // (a Sirono set miluphcuda cannot evaluate: NaN region)
    }
  }
  write_palpha(true);
  return out;
}

std::string miluphcuda_from_table(const Table& t, const MiluphcudaTableOptions& o) { return miluphcuda_snippet(t, o).cfg; }

namespace {

/// A word of a shell command, single-quoted unless it is made of characters no shell treats specially.
std::string shell_word(const std::string& w) {
  const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || std::strchr("_-.,/:=+@%", ch) != nullptr;
  });
  if (plain) return w;
  std::string q = "'";
  for (char ch : w) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// The command that writes the snippet of `o` on [lo, hi] (the options `table miluphcuda` has for what `o` sets).
std::string range_command(const Table& t, const MiluphcudaTableOptions& o, double lo, double hi) {
  const std::string range = format_number(lo) + ":" + format_number(hi);
  const std::string tag = "_phi" + format_number(lo) + "-" + format_number(hi);
  std::string cfg;
  if (o.snippet_file.empty()) {
    cfg = (o.cfg.material_name.empty() ? std::string("miluphcuda") : o.cfg.material_name) + tag + ".cfg";
  } else {
    std::filesystem::path p(o.snippet_file);
    const std::string ext = p.extension().empty() ? std::string(".cfg") : p.extension().string();
    p.replace_filename(p.stem().string() + tag + ext);
    cfg = p.string();
  }
  std::string c = "dustcake table miluphcuda " + shell_word(o.table_file.empty() ? std::string("FILE.h5") : o.table_file) +
                  " --miluphcuda-phi-range " + range;
  if (o.model != MiluphcudaModel::automatic) c += " --miluphcuda-model " + to_string(o.model);
  if (o.strength_fit != "sirono_geretshauser") c += " --fit " + shell_word(o.strength_fit);
  if (!o.k_fit.empty()) c += " --k-fit " + shell_word(o.k_fit);
  if (!o.cfg.material_name.empty() && o.cfg.material_name != t.material.name) c += " --name " + shell_word(o.cfg.material_name);
  if (std::isfinite(o.cfg.sml)) c += " --sml " + format_number(o.cfg.sml) + "m";
  if (o.cfg.allow_nan_region) c += " --allow-nan-region";
  return c + " -o " + shell_word(cfg);
}

/// Three significant digits (the figures of the scan's text; JSON keeps every digit).
std::string g3(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

/// k step rounded to 1e-9 (0.05 x 6 = 0.3, not 0.30000000000000004: the range text is the command's).
double grid_value(double v) { return std::round(v * 1e9) / 1e9; }

}  // namespace

std::string MiluphcudaPassingRange::text() const {
  std::string s = "phi " + format_number(phi_lo) + ":" + format_number(phi_hi) + ": " + to_string(model) + " (" + fit_name;
  if (model == MiluphcudaModel::palpha) s += ", crushcurve_style " + std::to_string(crushcurve_style);
  s += "), chi2/dof = " + (std::isfinite(chi2_dof) ? g3(chi2_dof) : std::string("n/a"));
  if (std::isfinite(max_abs_dln))
    s += ", max |ln(Sigma_fit/Sigma_table)| = " + g3(max_abs_dln) + " (a factor " + g3(std::exp(max_abs_dln)) +
         ", at phi = " + g3(max_abs_dln_phi) + (max_abs_dln > std::log(2.0) ? "; WARNING: it misses the table by more than 2x there" : "") +
         ")";
  return s + ": " + command;
}

std::string MiluphcudaRangeScan::text() const {
  if (!scanned) return "";
  const std::string how = "width " + format_number(width) + ", LO every " + format_number(step) + " inside the simulated range " +
                          "phi in [" + g3(phi_min) + ", " + g3(phi_max) + "]";
  if (tried == 0) return "no phi range scanned (" + how + "): none fits inside";
  if (passing.empty())
    return "no phi range passes either: none of the " + std::to_string(tried) + " phi ranges scanned (" + how +
           ") gives a snippet that passes";
  std::string s = "phi ranges whose snippet passes (" + std::to_string(passing.size()) + " of " + std::to_string(tried) +
                  " scanned, " + how + "; the snippet represents the table only inside its range):";
  for (const auto& r : passing) s += "\n  " + r.text();
  return s;
}

MiluphcudaRangeScan miluphcuda_scan_phi_ranges(const Table& t, const MiluphcudaTableOptions& o, double width, double step) {
  if (!(width > 0 && width <= 1)) throw InputError("phi-range scan width", format_number(width), "0 < width <= 1");
  if (!(step > 0 && step <= 1)) throw InputError("phi-range scan step", format_number(step), "0 < step <= 1");
  MiluphcudaRangeScan s;
  s.scanned = true;
  s.width = width;
  s.step = step;
  const Quantity* q = t.find("compressive_strength");
  if (q && std::isfinite(q->valid_phi_min) && std::isfinite(q->valid_phi_max) && q->valid_phi_max > q->valid_phi_min) {
    s.phi_min = q->valid_phi_min;
    s.phi_max = q->valid_phi_max;
  } else {
    const CompressionPoints pts = compression_points(t);
    if (pts.phi.empty()) return s;
    s.phi_min = *std::min_element(pts.phi.begin(), pts.phi.end());
    s.phi_max = *std::max_element(pts.phi.begin(), pts.phi.end());
  }
  const double eps = 1e-9;
  for (long k = static_cast<long>(std::ceil(s.phi_min / step - eps));; ++k) {
    const double lo = grid_value(k * step), hi = grid_value(k * step + width);
    if (hi > s.phi_max + eps || hi > 1.0) break;
    if (lo < 0) continue;
    ++s.tried;
    MiluphcudaTableOptions sub = o;
    sub.phi_lo = lo;
    sub.phi_hi = hi;
    sub.force = false;
    sub.scan_phi_ranges = false;
    MiluphcudaSnippet sn;
    try {
      sn = miluphcuda_snippet(t, sub);
    } catch (const Error&) {
      continue;  // refused there (or its fit not possible): not listed
    }
    MiluphcudaPassingRange r;
    r.phi_lo = lo;
    r.phi_hi = hi;
    r.model = sn.model;
    const MiluphcudaCandidate& c = sn.model == MiluphcudaModel::palpha ? sn.palpha : sn.sirono;
    r.crushcurve_style = sn.model == MiluphcudaModel::palpha ? c.crushcurve_style : -1;
    r.fit_name = c.fit_name;
    if (c.quality) r.chi2_dof = c.quality->chi2_dof;
    r.max_abs_dln = c.max_abs_dln;
    r.max_abs_dln_phi = c.max_abs_dln_phi;
    r.command = range_command(t, o, lo, hi);
    s.passing.push_back(std::move(r));
  }
  return s;
}

SironoInitialState sirono_initial_state(const SironoParameters& p, double rho) {
  require_positive("rho", rho, "kg m-3");
  require_positive("porsirono_rho_s", p.rho_s, "kg m-3");
  require_positive("porsirono_rho_0", p.rho_0, "kg m-3");
  const double phi = rho / p.rho_s;
  require_in_range("phi = rho / rho_s", phi, 0.0, sirono::phi_cut);  // DBL_MAX strength at and above phi_cut
  SironoInitialState s;
  s.rho_0prime = s.rho_c_plus = s.rho_c_minus = rho;
  s.K = std::max(p.K_0 * std::pow(rho / p.rho_0, p.gamma_K), sirono::k_floor_pa);
  s.compressive_strength = sirono::miluphcuda_strength(p.strength, phi);
  if (!std::isfinite(s.compressive_strength))
    throw InputError("rho", format_number(rho), "a density where miluphcuda's Sigma is real (phi0 < phi < phimax)");
  s.tensile_strength = -sirono::miluphcuda_tensile(phi);
  s.shear_strength = std::sqrt(-s.tensile_strength * s.compressive_strength);
  return s;
}

std::string sirono_initial_state_ascii(const SironoInitialState& s) {
  char b[512];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g %.17g %.17g %.17g %d %d %.17g", s.rho_0prime, s.rho_c_plus, s.rho_c_minus,
                s.compressive_strength, s.tensile_strength, s.K, s.flag_rho_0prime, s.flag_plastic, s.shear_strength);
  return b;
}

}  // namespace dustcake::tables
