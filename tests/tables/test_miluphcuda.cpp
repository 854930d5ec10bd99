// The miluphcuda Sirono snippet: parsed back with libconfig, every key a float (the silent-zero trap),
// values identical to the parameters, the comment block complete, NaN-producing sets refused.
#include <doctest/doctest.h>
#include <libconfig.h>

#include <cmath>
#include <cstring>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/miluphcuda.hpp"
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
