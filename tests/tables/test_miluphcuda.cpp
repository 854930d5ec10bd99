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
