#include "dustcake/tables/miluphcuda.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dustcake/core/error.hpp"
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
/// compressive-strength samples, binned per seed as table build does.
std::optional<FitQuality> assess_from_samples(const Table& t, const FitRecord& f) {
  const SampleSet* raw = nullptr;
  for (const auto& s : t.provenance.samples)
    if (s.quantity == "compressive_strength") raw = &s;
  if (!raw || raw->seed.size() != raw->phi.size() || raw->phi.empty()) return std::nullopt;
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
    std::vector<double> phi, q, sl;
    for (const auto& b : cc.used)
      if (b.phi >= f.phi_min - 1e-12 && b.phi <= f.phi_max + 1e-12) {
        phi.push_back(b.phi);
        q.push_back(b.pressure);
        sl.push_back(std::max(0.01, b.sigma / b.pressure));
      }
    if (phi.size() < 5) return std::nullopt;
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

std::string miluphcuda_from_table(const Table& t, const MiluphcudaTableOptions& o) {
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
  MiluphcudaOptions mo = o.cfg;
  std::vector<std::string> refusals;
  auto check = [&](const FitRecord& f, const char* what) {
    std::optional<FitQuality> q = stored_quality(f);
    std::string origin = "stored";
    if (!q) {
      q = std::string(what) == "Sigma" ? assess_from_samples(t, f) : assess_power_law_from_samples(t, f);
      origin = "assessed now against the file's " + f.quantity + " samples (the file predates the quality figures)";
    }
    if (!q) {
      refusals.push_back(std::string(what) + " fit " + f.name + ": no quality figures (a file that predates them, without samples to "
                         "assess it against)");
      return;
    }
    if (origin != "stored") mo.notes.push_back(std::string(what) + " fit " + f.name + " quality (" + origin + "): " + q->summary());
    if (q->degenerate) refusals.push_back(std::string(what) + " fit " + f.name + " is degenerate: " + q->summary());
  };
  check(*sf, "Sigma");
  check(*kf, "K");
  const SironoParameters sp = sirono_parameters(*sf, *kf, t.material.matrix_density);
  const double above = sirono::branch(sp.strength, sirono::phi_plateau), plateau = sp.strength.alpha * sirono::plateau_pa;
  if (!(above >= plateau * (1.0 - plateau_drop_tolerance))) {
    std::string jump = "Sigma of " + sf->name + " drops at miluphcuda's plateau: " + format_number(plateau) + " Pa at phi = 0.125, " +
                       format_number(above) + " Pa just above (a jump of " + format_number(above - plateau) + " Pa, ratio " +
                       format_number(above / plateau) + ")";
    for (const auto& f : t.fits)
      if (f.name == "sirono_geretshauser_nan_safe" && f.name != sf->name) {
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
  if (!refusals.empty()) {
    std::string all;
    for (const auto& r : refusals) all += (all.empty() ? "" : "; ") + r;
    if (!o.force) throw DomainError("miluphcuda snippet not written: " + all + " (force with --miluphcuda-force / --force)");
    for (const auto& r : refusals) mo.notes.push_back("WARNING (forced): " + r);
    mo.allow_plateau_drop = true;
  }
  return miluphcuda_sirono_cfg(sp, mo, sf, kf);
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
