// The miluphcuda Sirono snippet: parsed back with libconfig, every key a float (the silent-zero trap),
// values identical to the parameters, the comment block complete, NaN-producing sets refused.
#include <doctest/doctest.h>
#include <libconfig.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/miluphcuda.hpp"
#include "dustcake/tables/quality.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

namespace {

SironoParameters params() {
  SironoParameters p;
  p.strength = {1000.0, 0.02, 0.62, 0.8, 1.0};  // pm = 1000 and alpha = 1: integers in disguise
  p.K_0 = 2000.0;
  p.rho_0 = 500.0;
  p.gamma_K = 3.0;
  p.rho_s = 2000.0;
  return p;
}

struct Cfg {
  config_t c;
  explicit Cfg(const std::string& text) {
    config_init(&c);
    ok = config_read_string(&c, text.c_str()) == CONFIG_TRUE;
    if (!ok) error = std::string(config_error_text(&c)) + " at line " + std::to_string(config_error_line(&c));
  }
  ~Cfg() { config_destroy(&c); }
  bool ok = false;
  std::string error;
};

}  // namespace

TEST_CASE("miluphcuda: libconfig_float always has a '.' or an exponent") {
  CHECK(libconfig_float(1000.0) == "1000.0");
  CHECK(libconfig_float(1.0) == "1.0");
  CHECK(libconfig_float(0.0) == "0.0");
  CHECK(libconfig_float(-3.0) == "-3.0");
  CHECK(libconfig_float(0.5) == "0.5");
  CHECK(libconfig_float(1e22) == "1e+22");
  CHECK(libconfig_float(2.5e-7) == "2.4999999999999999e-07");
  CHECK_THROWS_AS(libconfig_float(NAN), InputError);
  CHECK_THROWS_AS(libconfig_float(INFINITY), InputError);
}

TEST_CASE("miluphcuda: the snippet parses with libconfig and every key is a float with the exact value") {
  const SironoParameters p = params();
  MiluphcudaOptions o;
  o.material_name = "test dust";
  o.sml = 1e-3;
  const std::string text = miluphcuda_sirono_cfg(p, o);
  Cfg cfg(text);
  REQUIRE_MESSAGE(cfg.ok, cfg.error << "\n" << text);
  config_setting_t* mats = config_lookup(&cfg.c, "materials");
  REQUIRE(mats);
  REQUIRE(config_setting_length(mats) == 1);
  config_setting_t* m = config_setting_get_elem(mats, 0);
  int id = -1, type = -1;
  CHECK(config_setting_lookup_int(m, "ID", &id) == CONFIG_TRUE);  // IDs and eos.type are ints in miluphcuda
  CHECK(id == 0);
  const char* name = nullptr;
  CHECK(config_setting_lookup_string(m, "name", &name) == CONFIG_TRUE);
  CHECK(std::string(name) == "test dust");
  double sml = 0;
  CHECK(config_setting_lookup_float(m, "sml", &sml) == CONFIG_TRUE);
  CHECK(sml == 1e-3);
  config_setting_t* eos = config_setting_get_member(m, "eos");
  REQUIRE(eos);
  CHECK(config_setting_lookup_int(eos, "type", &type) == CONFIG_TRUE);
  CHECK(type == 10);
  // Every other member of eos is a float; config_setting_lookup_float (what miluphcuda calls) succeeds.
  const int n = config_setting_length(eos);
  int floats = 0;
  for (int i = 0; i < n; ++i) {
    config_setting_t* s = config_setting_get_elem(eos, static_cast<unsigned>(i));
    const std::string key = config_setting_name(s);
    if (key == "type") continue;
    CAPTURE(key);
    CHECK(config_setting_type(s) == CONFIG_TYPE_FLOAT);
    ++floats;
  }
  CHECK(floats == static_cast<int>(miluphcuda_sirono_float_keys().size()));
  auto get = [&](const char* k) {
    double v = std::nan("");
    CHECK_MESSAGE(config_setting_lookup_float(eos, k, &v) == CONFIG_TRUE, k);
    return v;
  };
  CHECK(get("porsirono_K_0") == p.K_0);
  CHECK(get("porsirono_rho_0") == p.rho_0);
  CHECK(get("porsirono_rho_s") == p.rho_s);
  CHECK(get("porsirono_gamma_K") == p.gamma_K);
  CHECK(get("porsirono_alpha") == p.strength.alpha);
  CHECK(get("porsirono_pm") == p.strength.pm);
  CHECK(get("porsirono_phimax") == p.strength.phimax);
  CHECK(get("porsirono_phi0") == p.strength.phi0);
  CHECK(get("porsirono_delta") == p.strength.delta);
  CHECK(get("shear_modulus") == 0.5 * p.K_0);
}

TEST_CASE("miluphcuda: an integer literal would be the silent zero (the trap the emitter avoids)") {
  // What miluphcuda would see for `porsirono_pm = 1000;`: lookup_float fails, the calloc'ed 0.0 stays.
  Cfg cfg("eos = { porsirono_pm = 1000; };");
  REQUIRE(cfg.ok);
  config_setting_t* eos = config_lookup(&cfg.c, "eos");
  double v = 0.0;
  CHECK(config_setting_lookup_float(eos, "porsirono_pm", &v) == CONFIG_FALSE);
  CHECK(v == 0.0);
}

TEST_CASE("miluphcuda: comment block states the hard-coded parts and the jump") {
  const SironoParameters p = params();
  const std::string text = miluphcuda_sirono_cfg(p);
  for (const char* s : {"31.45166 Pa", "0.125", "0.58", "10^(2.8 + 1.48 phi)", "2000 Pa", "mu = K/2", "SIRONO_POROSITY",
                        "VON_MISES_PLASTICITY", "SOLID", "silently becomes 0.0", "add it below"})
    CHECK_MESSAGE(text.find(s) != std::string::npos, s);
  const double jump = sirono::jump_at_plateau(p.strength);
  CHECK(text.find("jump " + format_number(jump) + " Pa") != std::string::npos);
  // without sml, no sml key (and a comment asking for it)
  Cfg cfg(text);
  REQUIRE(cfg.ok);
  double sml = -1;
  CHECK(config_setting_lookup_float(config_setting_get_elem(config_lookup(&cfg.c, "materials"), 0), "sml", &sml) == CONFIG_FALSE);
}

TEST_CASE("miluphcuda: parameter sets that give NaN in miluphcuda are refused unless forced") {
  SironoParameters p = params();
  p.strength.phi0 = 0.13;
  CHECK_THROWS_AS(miluphcuda_sirono_cfg(p), InputError);
  p = params();
  p.strength.phimax = 0.45;
  CHECK_THROWS_AS(miluphcuda_sirono_cfg(p), InputError);
  MiluphcudaOptions o;
  o.allow_nan_region = true;
  const std::string forced = miluphcuda_sirono_cfg(p, o);
  CHECK(forced.find("WARNING") != std::string::npos);
  p = params();
  p.K_0 = 0;
  CHECK_THROWS_AS(miluphcuda_sirono_cfg(p), InputError);
}

TEST_CASE("miluphcuda: parameters from fits map K = a (phi/phi_ref)^n to K_0 (rho/rho_0)^gamma_K") {
  FitRecord s;
  s.name = "sirono_geretshauser";
  s.parameters = {{"pm", "Pa", 900, false}, {"phi0", "1", 0.05, false}, {"phimax", "1", 0.7, false},
                  {"delta", "1", 0.6, false}, {"alpha", "1", 1, true}};
  FitRecord k;
  k.name = "bulk_modulus_power_law";
  k.parameters = {{"a", "Pa", 3e4, false}, {"n", "1", 2.7, false}, {"phi_ref", "1", 0.25, true}};
  const SironoParameters p = sirono_parameters(s, k, 2650.0);
  CHECK(p.K_0 == 3e4);
  CHECK(p.gamma_K == 2.7);
  CHECK_REL(p.rho_0, 0.25 * 2650.0, 1e-15);
  // Same K at any density from both forms.
  const double rho = 800.0;
  CHECK_REL(p.K_0 * std::pow(rho / p.rho_0, p.gamma_K), 3e4 * std::pow(rho / 2650.0 / 0.25, 2.7), 1e-13);
  CHECK(p.strength.pm == 900);
}

TEST_CASE("miluphcuda: Sirono initial state for a stress-free start") {
  const SironoParameters p = params();  // rho_s = 2000, K = 2000 Pa (rho/500)^3
  const auto s = sirono_initial_state(p, 600.0);  // phi = 0.3
  CHECK(s.rho_0prime == 600.0);
  CHECK(s.rho_c_plus == 600.0);
  CHECK(s.rho_c_minus == 600.0);
  CHECK_REL(s.K, 2000.0 * 1.2 * 1.2 * 1.2, 1e-14);
  CHECK(s.compressive_strength == sirono::miluphcuda_strength(p.strength, 0.3));
  CHECK_REL(s.tensile_strength, -std::pow(10.0, 2.8 + 1.48 * 0.3), 1e-14);
  CHECK_REL(s.shear_strength, std::sqrt(-s.tensile_strength * s.compressive_strength), 1e-15);
  CHECK(s.flag_plastic == -1);
  CHECK(s.flag_rho_0prime == -1);
  // K floor at 2000 Pa below rho_0; plateau strength below phi = 0.125.
  const auto low = sirono_initial_state(p, 200.0);
  CHECK(low.K == 2000.0);
  CHECK(low.compressive_strength == 31.45166);
  // ASCII order: rho_0prime rho_c_plus rho_c_minus Sigma T K flag_rho_0prime flag_plastic Y
  const std::string a = sirono_initial_state_ascii(s);
  CHECK(a.rfind("600 600 600 ", 0) == 0);
  CHECK(a.find(" -1 -1 ") != std::string::npos);
  CHECK_THROWS_AS(sirono_initial_state(p, 2000.0 * 0.6), InputError);  // above phi_cut
}

TEST_CASE("miluphcuda: the plateau-continuous fit meets 31.45166 Pa and recovers a set that does") {
  // The omnidirectional laboratory set miluphcuda defaults to (pm 13 kPa, 0.12, 0.58, 0.58) meets its plateau; points
  // above 0.125 with 3 % scatter (fixed seed) give it back with the branch continuous at 0.125.
  const sirono::StrengthParams truth{13e3, 0.12, 0.58, 0.58, 1.0};
  std::vector<double> phi, q, sl;
  unsigned long long x = 88172645463325252ULL;
  auto gauss = [&] {  // xorshift + Box-Muller: fixed, platform-independent
    auto u = [&] {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      return (static_cast<double>(x >> 11) + 0.5) / 9007199254740992.0;
    };
    return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * M_PI * u());
  };
  for (int i = 0; i < 30; ++i) {
    phi.push_back(0.13 + 0.012 * i);
    q.push_back(sirono::branch(truth, phi.back()) * std::exp(0.03 * gauss()));
    sl.push_back(0.03);
  }
  FitOptions o = miluphcuda_plateau_fit_options();
  o.sigma_ln = sl;
  const FitRecord f = fit_sirono_strength(phi, q, o);
  const auto sp = strength_params(f);
  CHECK(std::abs(sirono::jump_at_plateau(sp)) <= 1e-9 * sirono::plateau_pa);
  CHECK(f.extra_numbers.back().first == "plateau_continuous");
  for (const char* p : {"phi0", "phimax", "delta"}) {
    CAPTURE(p);
    CHECK(std::abs(f.value(p) - (std::string(p) == "phi0" ? 0.12 : 0.58)) <= 3.0 * f.sigma(p));
  }
  CHECK(std::abs(f.value("pm") - 13e3) <= 3.0 * f.sigma("pm"));
  // Sigma as miluphcuda evaluates it is non-decreasing through the plateau.
  double prev = 0;
  for (double p = 0.05; p < 0.57; p += 0.0005) {
    const double v = sirono::miluphcuda_strength(sp, p);
    CHECK(v >= prev * (1 - 1e-12));
    prev = v;
  }
  // Too few points above 0.125: refused.
  CHECK_THROWS_AS(fit_sirono_strength({0.08, 0.09, 0.1, 0.11, 0.12, 0.13}, {1, 2, 3, 4, 5, 6}, miluphcuda_plateau_fit_options()),
                  InputError);
}

TEST_CASE("miluphcuda: a set whose Sigma drops at the plateau is refused with the size of the jump") {
  SironoParameters p = params();
  p.strength = {1000.0, 0.11, 0.9, 1.1, 1.0};  // branch(0.125) = 0.16 Pa: an 200x drop from 31.45 Pa
  const double above = sirono::branch(p.strength, 0.125);
  REQUIRE(above < 0.01 * sirono::plateau_pa);
  try {
    (void)miluphcuda_sirono_cfg(p);
    FAIL("a dropping set was written");
  } catch (const InputError& e) {
    const std::string w = e.what();
    CHECK(w.find("DROP") != std::string::npos);
    CHECK(w.find(format_number(sirono::plateau_pa - above)) != std::string::npos);
  }
  MiluphcudaOptions o;
  o.allow_plateau_drop = true;
  const std::string text = miluphcuda_sirono_cfg(p, o);
  CHECK(text.find("# WARNING: Sigma drops at phi = 0.125") != std::string::npos);
  // A set that rises at 0.125 (monotone) is written without a warning.
  CHECK(miluphcuda_sirono_cfg(params()).find("Sigma rises there") != std::string::npos);
}

// ---------------------------------------------------------------------------------------------------------
// The P-alpha crush curve (miluphcuda crushcurve_style 0 and 1) and the choice of model.

namespace {

/// Noisy samples of a crush curve read as Sigma(phi): pressures log-spaced from p_e to 0.9 p_s, phi = 1/alpha(P),
/// Sigma = P e^(noise), noise N(0, s) from a fixed seed.
void crush_samples(const palpha::CrushCurve& c, int n, double s, std::vector<double>& phi, std::vector<double>& sig) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, s);
  for (int i = 0; i < n; ++i) {
    const double p = c.p_e * std::pow(0.9 * c.p_s / c.p_e, static_cast<double>(i) / (n - 1));
    phi.push_back(1.0 / palpha::alpha(c, p));
    sig.push_back(i == 0 ? p : p * std::exp(g(rng)));  // the first point is the start of the curve (alpha_0 = 1/phi_min)
  }
}

/// A table whose compressive_strength is sigma(phi) at measured nodes in [lo, hi] (2 % sigma), with the stored
/// Sirono fits a build makes (plateau-continuous), a K power law, a constant sound speed of 40 m/s and silica's matrix.
Table synthetic_table(const std::function<double(double)>& sigma, double lo, double hi) {
  MaterialInfo m;
  m.name = "synthetic";
  m.matrix_density = 2000.0;
  m.youngs_modulus = 5.4e10;
  m.poisson_ratio = 0.17;
  m.monomer_radius = 0.6e-6;
  std::vector<double> grid;
  for (double x = 0.01; x < 0.7401; x += 0.005) grid.push_back(x);
  Table t = make_table(m, grid, "test");
  Quantity q;
  q.name = "compressive_strength";
  q.unit = "Pa";
  q.valid_phi_min = lo;
  q.valid_phi_max = hi;
  q.above = RangePolicy::clamp;
  std::vector<double> ph, v, sl;
  for (double x : grid) {
    const double c = std::min(std::max(x, lo), hi);
    q.values.push_back(sigma(c));
    q.sigma.push_back(0.02 * sigma(c));
    const bool in = x >= lo - 1e-12 && x <= hi + 1e-12;
    q.flags.push_back(static_cast<std::uint8_t>(in ? PointFlag::measured : PointFlag::extrapolated));
    if (in) {
      ph.push_back(x);
      v.push_back(sigma(x));
      sl.push_back(0.02);
    }
  }
  t.add(q);
  Quantity cs;
  cs.name = "sound_speed";
  cs.unit = "m s-1";
  cs.valid_phi_min = lo;
  cs.valid_phi_max = hi;
  cs.values.assign(grid.size(), 40.0);
  t.add(cs);
  FitOptions fo = miluphcuda_plateau_fit_options();
  std::vector<double> p2, v2, s2;
  for (std::size_t i = 0; i < ph.size(); ++i)
    if (ph[i] > 0.125) {
      p2.push_back(ph[i]);
      v2.push_back(v[i]);
      s2.push_back(sl[i]);
    }
  fo.sigma_ln = s2;
  FitRecord sf = fit_sirono_strength(p2, v2, fo);
  scale_covariance(sf, p2, v2, s2);
  store_quality(sf, assess_fit(sf, p2, v2, s2));
  t.fits.push_back(sf);
  std::vector<double> kp{0.2, 0.25, 0.3, 0.35, 0.4}, kv, ks(5, 0.03);
  for (double x : kp) kv.push_back(1e5 * std::pow(x / 0.3, 4.0) * (1 + 0.01 * std::sin(100 * x)));
  FitOptions ko;
  ko.sigma_ln = ks;
  FitRecord kf = fit_power_law(kp, kv, "bulk_modulus_power_law", "bulk_modulus", "Pa", 0, ko);
  scale_covariance(kf, kp, kv, ks);
  store_quality(kf, assess_fit(kf, kp, kv, ks));
  t.fits.push_back(kf);
  return t;
}

}  // namespace

TEST_CASE("miluphcuda: P-alpha crush curves as miluphcuda evaluates them (alpha, dalpha/dp, the inverse)") {
  palpha::CrushCurve c;
  c.style = 1;
  c.p_e = 100.0;
  c.p_t = 1e4;
  c.p_s = 1e5;
  c.alpha_0 = c.alpha_e = 3.0;
  c.alpha_t = 1.8;
  c.n1 = 3.0;
  c.n2 = 2.0;
  CHECK(palpha::alpha(c, 50.0) == 3.0);   // elastic below p_e
  CHECK(palpha::alpha(c, 100.0) == 3.0);  // alpha_0 at p_e
  CHECK(palpha::alpha(c, 2e5) == 1.0);    // compacted above p_s
  // alpha(p_t) = 1 + (alpha_t - 1) ((p_s - p_t)/(p_s - p_e))^n2
  CHECK_REL(palpha::alpha(c, 1e4), 1.0 + 0.8 * std::pow(9e4 / 99900.0, 2.0), 1e-14);
  // dalpha/dp is miluphcuda's expression (src/pressure.cu) and the derivative of alpha(p).
  for (double p : {200.0, 5e3, 2e4, 9e4}) {
    CAPTURE(p);
    const double F = (c.alpha_0 - 1.0) / (c.alpha_e - 1.0);
    double lit = -F * (c.alpha_t - 1.0) * c.n2 * std::pow(c.p_s - p, c.n2 - 1.0) / std::pow(c.p_s - c.p_e, c.n2);
    if (p < c.p_t) lit -= F * (c.alpha_e - c.alpha_t) * c.n1 * std::pow(c.p_t - p, c.n1 - 1.0) / std::pow(c.p_t - c.p_e, c.n1);
    CHECK_REL(palpha::dalpha_dp(c, p), lit, 1e-12);
    const double h = 1e-5 * p;
    CHECK_REL(palpha::dalpha_dp(c, p), (palpha::alpha(c, p + h) - palpha::alpha(c, p - h)) / (2 * h), 1e-6);
    CHECK_REL(palpha::pressure(c, palpha::alpha(c, p)), p, 1e-12);
  }
  CHECK(palpha::dalpha_dp(c, 50.0) == 0.0);
  CHECK(palpha::pressure(c, 5.0) == c.p_e);
  CHECK(palpha::pressure(c, 1.0) == c.p_s);
  CHECK(palpha::miluphcuda_pow_safe(c));
  c.n1 = 200.0;  // 200 ln(9900) = 1840: pow(p_t - p_e, n1) = inf in miluphcuda
  CHECK_FALSE(palpha::miluphcuda_pow_safe(c));
  palpha::CrushCurve q;
  q.style = 0;
  q.p_e = 10.0;
  q.p_s = 1e3;
  q.alpha_0 = 2.0;
  CHECK_REL(palpha::alpha(q, 505.0), 1.0 + std::pow(495.0 / 990.0, 2.0), 1e-14);
  CHECK_REL(palpha::dalpha_dp(q, 505.0), -2.0 * 1.0 * 495.0 / (990.0 * 990.0), 1e-14);
}

TEST_CASE("miluphcuda: the P-alpha fit recovers a known crush curve from noisy samples (styles 1 and 0)") {
  palpha::CrushCurve c;
  c.style = 1;
  c.p_e = 100.0;
  c.p_t = 1e4;
  c.p_s = 1e5;
  c.alpha_0 = c.alpha_e = 3.0;
  c.alpha_t = 1.8;
  c.n1 = 3.0;
  c.n2 = 2.0;
  std::vector<double> phi, sig;
  crush_samples(c, 60, 0.01, phi, sig);
  FitOptions o;
  o.sigma_ln.assign(phi.size(), 0.01);
  const FitRecord f = fit_palpha_crush_curve(phi, sig, 1, o);
  CHECK(f.name == "palpha_jutzi");
  CHECK(extra_number(f, "crushcurve_style") == 1.0);
  CHECK_REL(f.value("alpha_0"), 3.0, 1e-12);
  const FitQuality fq = assess_fit(f, phi, sig, o.sigma_ln);
  CAPTURE(fq.summary());
  CHECK(fq.chi2_dof < 2.0);
  CHECK_FALSE(fq.degenerate);
  const std::pair<const char*, double> truth[] = {{"p_elastic", 100.0}, {"p_transition", 1e4}, {"p_compacted", 1e5},
                                                  {"alpha_t", 1.8},     {"n1", 3.0},           {"n2", 2.0}};
  for (const auto& [name, v] : truth) {
    CAPTURE(name);
    CHECK(std::abs(f.value(name) - v) <= 4.0 * f.sigma(name));  // within 4 sigma of the truth
    CHECK(f.sigma(name) < 0.5 * v);                              // and determined
  }
  // Style 0 (quadratic): p_e and p_s.
  palpha::CrushCurve q;
  q.style = 0;
  q.p_e = 50.0;
  q.p_s = 1e4;
  q.alpha_0 = 2.5;
  std::vector<double> p0, s0;
  crush_samples(q, 30, 0.02, p0, s0);
  FitOptions o0;
  o0.sigma_ln.assign(p0.size(), 0.02);
  const FitRecord g = fit_palpha_crush_curve(p0, s0, 0, o0);
  CHECK(extra_number(g, "crushcurve_style") == 0.0);
  CHECK(std::abs(g.value("p_elastic") - 50.0) <= 4.0 * g.sigma("p_elastic"));
  CHECK(std::abs(g.value("p_compacted") - 1e4) <= 4.0 * g.sigma("p_compacted"));
  CHECK(g.find("n1")->fixed);
  CHECK(assess_fit(g, p0, s0, o0.sigma_ln).chi2_dof < 2.0);
  CHECK_THROWS_AS(fit_palpha_crush_curve(p0, s0, 2, o0), InputError);
}

TEST_CASE("miluphcuda: the P-alpha snippet parses with libconfig, every key a float (ints: type, crushcurve_style)") {
  PalphaParameters p;
  p.crush.style = 1;
  p.crush.p_e = 100.0;  // integers in disguise: written 100.0
  p.crush.p_t = 1e4;
  p.crush.p_s = 1e5;
  p.crush.alpha_0 = p.crush.alpha_e = 3.0;
  p.crush.alpha_t = 2.0;
  p.crush.n1 = 3.0;
  p.crush.n2 = 2.0;
  p.bulk_modulus = 2.5e10;
  p.shear_modulus = 2.3e10;
  p.rho_0 = 2000.0;
  p.cs_porous = 40.0;
  MiluphcudaOptions o;
  o.material_name = "test_dust";
  const std::string text = miluphcuda_palpha_cfg(p, o);
  Cfg cfg(text);
  REQUIRE_MESSAGE(cfg.ok, cfg.error << "\n" << text);
  config_setting_t* m = config_setting_get_elem(config_lookup(&cfg.c, "materials"), 0);
  REQUIRE(m);
  config_setting_t* eos = config_setting_get_member(m, "eos");
  REQUIRE(eos);
  int type = -1, style = -1;
  CHECK(config_setting_lookup_int(eos, "type", &type) == CONFIG_TRUE);
  CHECK(type == 6);
  CHECK(config_setting_lookup_int(eos, "crushcurve_style", &style) == CONFIG_TRUE);  // config_setting_lookup_int in miluphcuda
  CHECK(style == 1);
  int floats = 0;
  for (int i = 0; i < config_setting_length(eos); ++i) {
    config_setting_t* s = config_setting_get_elem(eos, static_cast<unsigned>(i));
    const std::string key = config_setting_name(s);
    if (key == "type" || key == "crushcurve_style") continue;
    CAPTURE(key);
    CHECK(config_setting_type(s) == CONFIG_TYPE_FLOAT);
    ++floats;
  }
  CHECK(floats == static_cast<int>(miluphcuda_palpha_float_keys().size()));
  auto get = [&](const char* k) {
    double v = std::nan("");
    CHECK_MESSAGE(config_setting_lookup_float(eos, k, &v) == CONFIG_TRUE, k);
    return v;
  };
  CHECK(get("porjutzi_p_elastic") == 100.0);
  CHECK(get("porjutzi_p_transition") == 1e4);
  CHECK(get("porjutzi_p_compacted") == 1e5);
  CHECK(get("porjutzi_alpha_0") == 3.0);
  CHECK(get("porjutzi_alpha_e") == 3.0);
  CHECK(get("porjutzi_alpha_t") == 2.0);
  CHECK(get("porjutzi_n1") == 3.0);
  CHECK(get("porjutzi_n2") == 2.0);
  CHECK(get("cs_porous") == 40.0);
  CHECK(get("bulk_modulus") == 2.5e10);
  CHECK(get("rho_0") == 2000.0);
  CHECK(get("n") == 1.0);
  CHECK(get("rho_limit") == 0.9);
  // Sets miluphcuda cannot evaluate are refused.
  PalphaParameters bad = p;
  bad.crush.n1 = 200.0;  // pow(p_t - p_e, n1) overflows in miluphcuda
  CHECK_THROWS_AS(miluphcuda_palpha_cfg(bad, o), InputError);
  bad = p;
  bad.crush.p_t = 2e5;  // above p_compacted
  CHECK_THROWS_AS(miluphcuda_palpha_cfg(bad, o), InputError);
  bad = p;
  bad.cs_porous = 0.0;
  CHECK_THROWS_AS(miluphcuda_palpha_cfg(bad, o), InputError);
}

TEST_CASE("miluphcuda: auto writes the Sirono snippet for a Sirono-shaped table") {
  // A plateau-continuous Sirono set: pm makes the branch meet 31.45166 Pa at phi = 0.125.
  sirono::StrengthParams sp{1.0, 0.05, 0.62, 0.8, 1.0};
  sp.pm = sirono::plateau_pa / sirono::branch(sp, sirono::phi_plateau);
  const Table t = synthetic_table([&](double x) { return sirono::branch(sp, x) * (1 + 0.005 * std::sin(300 * x)); }, 0.13, 0.55);
  const MiluphcudaSnippet s = miluphcuda_snippet(t, MiluphcudaTableOptions{});
  CHECK(s.model == MiluphcudaModel::sirono);
  CHECK_FALSE(s.forced);
  CHECK(s.cfg.find("type = 10;") != std::string::npos);
  CHECK_FALSE(s.palpha.assessed);  // not needed
  REQUIRE(s.sirono.quality.has_value());
  CHECK_FALSE(s.sirono.quality->degenerate);
  CHECK(s.sirono.max_abs_dln < 0.05);
  CHECK(miluphcuda_from_table(t, MiluphcudaTableOptions{}) == s.cfg);
}

TEST_CASE("miluphcuda: auto writes the P-alpha snippet where only the crush curve fits, and says why") {
  // A quadratic crush curve from phi = 0.2 (1e4 Pa) to alpha = 1 at 1e7 Pa: miluphcuda's Sirono plateau (31.45 Pa at
  // phi = 0.125) cannot reach it, the crush curve can.
  palpha::CrushCurve c;
  c.style = 0;
  c.p_e = 1e4;
  c.p_s = 1e7;
  c.alpha_0 = 5.0;
  const double hi = 1.0 / palpha::alpha(c, 0.8e7);
  const Table t = synthetic_table([&](double x) { return palpha::pressure(c, 1.0 / x) * (1 + 0.005 * std::sin(300 * x)); }, 0.2, hi);
  const MiluphcudaSnippet s = miluphcuda_snippet(t, MiluphcudaTableOptions{});
  CAPTURE(s.why);
  REQUIRE(s.sirono.assessed);
  CHECK_FALSE(s.sirono.refusals.empty());
  CHECK(s.model == MiluphcudaModel::palpha);
  CHECK(s.why.find("the Sirono snippet is refused") != std::string::npos);
  CHECK(s.cfg.find("type = 6;") != std::string::npos);
  CHECK(s.cfg.find("Sirono snippet is refused") != std::string::npos);  // the recipe in the comment
  CHECK(s.cfg.find("cs_porous = 40.0;") != std::string::npos);         // the table's sound speed at alpha_0
  REQUIRE(s.palpha.quality.has_value());
  CHECK_FALSE(s.palpha.quality->degenerate);
  CHECK(s.palpha.max_abs_dln < 0.05);
  Cfg cfg(s.cfg);
  CHECK_MESSAGE(cfg.ok, cfg.error);
  // Asked for, Sirono is refused with its reasons.
  MiluphcudaTableOptions so;
  so.model = MiluphcudaModel::sirono;
  CHECK_THROWS_AS(miluphcuda_snippet(t, so), DomainError);
}

TEST_CASE("miluphcuda: a curve neither model fits is refused naming both fits' quality") {
  // A power law with a 30 % wiggle at 2 % errors: chi2/dof >> 10 for every smooth form.
  const Table t = synthetic_table([](double x) { return 50.0 * std::pow(x / 0.2, 6.0) * (1 + 0.3 * std::sin(60 * x)); }, 0.13, 0.5);
  std::string msg;
  MiluphcudaTableOptions ns;
  ns.scan_phi_ranges = false;  // (the scan of the refusal: the tests below)
  try {
    miluphcuda_snippet(t, ns);
  } catch (const DomainError& e) {
    msg = e.what();
  }
  CAPTURE(msg);
  CHECK(msg.find("miluphcuda snippet not written") != std::string::npos);
  CHECK(msg.find("phi ranges") == std::string::npos);  // not scanned
  CHECK(msg.find("sirono_geretshauser is degenerate") != std::string::npos);
  CHECK(msg.find("no P-alpha snippet") != std::string::npos);
  CHECK(msg.find("palpha_jutzi") != std::string::npos);
  CHECK(msg.find("chi2/dof") != std::string::npos);
  // Forced, a snippet with WARNING lines (the Sirono one, as --miluphcuda-force always wrote).
  MiluphcudaTableOptions f;
  f.force = true;
  const MiluphcudaSnippet s = miluphcuda_snippet(t, f);
  CHECK(s.forced);
  CHECK(s.cfg.find("WARNING (forced)") != std::string::npos);
}

TEST_CASE("miluphcuda: a phi range fits only the points inside it and says what lies outside") {
  palpha::CrushCurve c;
  c.style = 0;
  c.p_e = 1e4;
  c.p_s = 1e7;
  c.alpha_0 = 5.0;
  const Table t = synthetic_table([&](double x) { return palpha::pressure(c, 1.0 / x); }, 0.2, 0.6);
  MiluphcudaTableOptions o;
  o.model = MiluphcudaModel::palpha;
  o.phi_lo = 0.3;
  o.phi_hi = 0.45;
  const MiluphcudaSnippet s = miluphcuda_snippet(t, o);
  CHECK(s.model == MiluphcudaModel::palpha);
  CHECK(s.phi_lo >= 0.3 - 1e-12);
  CHECK(s.phi_hi <= 0.45 + 1e-12);
  CHECK_REL(s.palpha.fit->value("alpha_0"), 1.0 / s.phi_lo, 1e-12);  // the crush curve starts at the range's low end
  CHECK(s.cfg.find("NOT REPRESENTED outside phi in [") != std::string::npos);
  o.phi_lo = 0.5;
  o.phi_hi = 0.4;
  CHECK_THROWS_AS(miluphcuda_snippet(t, o), InputError);
  CHECK_THROWS_AS(parse_miluphcuda_model("quadratic"), InputError);
  CHECK(parse_miluphcuda_model("palpha") == MiluphcudaModel::palpha);
  CHECK(to_string(MiluphcudaModel::automatic) == "auto");
}

TEST_CASE("miluphcuda: a refusal on the whole range lists the phi ranges whose snippet passes, with their command") {
  // A crush curve (style 0) on [0.2, 0.45] with a 30 % wiggle of period 0.031 above phi = 0.32 (2 % errors): no smooth
  // form passes a range that reaches into the wiggle, so only [0.2, 0.3] of the 4 ranges (LO = 0.2 ... 0.35) passes.
  palpha::CrushCurve c;
  c.style = 0;
  c.p_e = 1e4;
  c.p_s = 1e7;
  c.alpha_0 = 5.0;
  const Table t = synthetic_table(
      [&](double x) { return palpha::pressure(c, 1.0 / x) * (x > 0.32 ? 1.0 + 0.3 * std::sin(200.0 * (x - 0.32)) : 1.0); }, 0.2, 0.45);
  MiluphcudaTableOptions o;
  o.cfg.material_name = "synthetic";
  o.table_file = "synthetic.h5";
  o.snippet_file = "out/synthetic.cfg";
  std::string msg;
  MiluphcudaRangeScan scan;
  try {
    miluphcuda_snippet(t, o);
  } catch (const MiluphcudaRefused& e) {
    msg = e.what();
    scan = e.scan();
    CHECK(e.tried().sirono.assessed);
    CHECK(e.tried().palpha.assessed);
  }
  CAPTURE(msg);
  REQUIRE(scan.scanned);
  CHECK(scan.phi_min == 0.2);
  CHECK(scan.phi_max == 0.45);
  CHECK(scan.tried == 4);
  REQUIRE(scan.passing.size() == 1);
  const MiluphcudaPassingRange& r = scan.passing[0];
  CHECK(r.phi_lo == 0.2);
  CHECK(r.phi_hi == 0.3);
  const std::string cmd = "dustcake table miluphcuda synthetic.h5 --miluphcuda-phi-range 0.2:0.3 -o out/synthetic_phi0.2-0.3.cfg";
  CHECK(r.command == cmd);
  CHECK(msg.find("phi ranges whose snippet passes (1 of 4 scanned") != std::string::npos);
  CHECK(msg.find(cmd) != std::string::npos);
  // The command's range writes that snippet: the same model, style and figures (what the list reports).
  MiluphcudaTableOptions ro = o;
  ro.phi_lo = 0.2;
  ro.phi_hi = 0.3;
  const MiluphcudaSnippet s = miluphcuda_snippet(t, ro);
  CHECK(s.model == r.model);
  const MiluphcudaCandidate& sc = s.model == MiluphcudaModel::palpha ? s.palpha : s.sirono;
  CHECK(sc.crushcurve_style == r.crushcurve_style);
  REQUIRE(sc.quality.has_value());
  CHECK(sc.quality->chi2_dof == r.chi2_dof);
  CHECK(sc.max_abs_dln == r.max_abs_dln);
  CHECK(r.max_abs_dln < 0.05);  // noise-free crush-curve data there
  CHECK(r.text().find("chi2/dof = ") != std::string::npos);
  // A model asked for is in the command (a coarser scan: LO = 0.2 only, 0.4:0.5 lies outside); a range asked for
  // scans nothing.
  MiluphcudaTableOptions po = o;
  po.model = MiluphcudaModel::palpha;
  const MiluphcudaRangeScan ps = miluphcuda_scan_phi_ranges(t, po, 0.1, 0.2);
  CHECK(ps.tried == 1);
  REQUIRE(ps.passing.size() == 1);
  CHECK(ps.passing[0].model == MiluphcudaModel::palpha);
  CHECK(ps.passing[0].crushcurve_style == 0);
  CHECK(ps.passing[0].command ==
        "dustcake table miluphcuda synthetic.h5 --miluphcuda-phi-range 0.2:0.3 --miluphcuda-model palpha -o out/synthetic_phi0.2-0.3.cfg");
  MiluphcudaTableOptions wo = o;
  wo.phi_lo = 0.3;
  wo.phi_hi = 0.45;
  try {
    miluphcuda_snippet(t, wo);
    FAIL("the wiggly range passed");
  } catch (const MiluphcudaRefused& e) {
    CHECK_FALSE(e.scan().scanned);
    CHECK(std::string(e.what()).find("phi ranges whose snippet passes") == std::string::npos);
  }
  CHECK_THROWS_AS(miluphcuda_scan_phi_ranges(t, o, 0.0), InputError);
  CHECK_THROWS_AS(miluphcuda_scan_phi_ranges(t, o, 0.1, -0.05), InputError);
}

TEST_CASE("miluphcuda: a refusal where no phi range passes lists none and says so") {
  // A 30 % wiggle of period 0.031 over the whole of [0.13, 0.5] (2 % errors): every 0.1-wide range fails.
  const Table t = synthetic_table([](double x) { return 50.0 * std::pow(x / 0.2, 6.0) * (1 + 0.3 * std::sin(200 * x)); }, 0.13, 0.5);
  std::string msg;
  MiluphcudaRangeScan scan;
  try {
    miluphcuda_snippet(t, MiluphcudaTableOptions{});
  } catch (const MiluphcudaRefused& e) {
    msg = e.what();
    scan = e.scan();
  }
  CAPTURE(msg);
  REQUIRE(scan.scanned);
  CHECK(scan.tried == 6);  // LO = 0.15, 0.2, ..., 0.4
  CHECK(scan.passing.empty());
  CHECK(msg.find("miluphcuda snippet not written") != std::string::npos);
  CHECK(msg.find("no phi range passes either: none of the 6 phi ranges scanned") != std::string::npos);
  // A simulated range narrower than the width: nothing to scan, said so.
  const MiluphcudaRangeScan narrow = miluphcuda_scan_phi_ranges(t, MiluphcudaTableOptions{}, 0.5);
  CHECK(narrow.tried == 0);
  CHECK(narrow.text().find("no phi range scanned") != std::string::npos);
}
