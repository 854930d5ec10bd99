#pragma once
// Options shared by the N-body subcommands (collide, wave chain, vibrate): the sub-model keywords of the
// registry (lib/dustcake/nbody/registry.cpp), the closed-form conventions and the time step.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::cli {

struct ModelOptions {
  nbody::ModelConfig cfg;
  std::string twisting_modulus = "half-shear", rolling_critical = "material", hertz = "hertz";
  double dt_fraction = 1.0 / 50.0;

  /// Binds --normal, --damping, --rolling, --sliding, --twisting, --asperity, the conventions and --dt-fraction.
  /// `defaults` gives the initial keywords.
  void bind(CLI::App* cmd, const nbody::ModelConfig& defaults) {
    cfg = defaults;
    auto kw = [&](const char* name, std::string& target, nbody::Kind k) {
      cmd->add_option(name, target, std::string(to_string(k)) + " sub-model: " + nbody::keywords_of(k))
          ->capture_default_str();
    };
    kw("--normal", cfg.normal, nbody::Kind::normal);
    kw("--damping", cfg.damping, nbody::Kind::damping);
    kw("--rolling", cfg.rolling, nbody::Kind::rolling);
    kw("--sliding", cfg.sliding, nbody::Kind::sliding);
    kw("--twisting", cfg.twisting, nbody::Kind::twisting);
    kw("--asperity", cfg.asperity, nbody::Kind::asperity);
    cmd->add_option("--twisting-modulus", twisting_modulus, "half-shear (G/2) or effective (G*)")->capture_default_str();
    cmd->add_option("--rolling-critical", rolling_critical, "material or krijt2014 (a0/12)")->capture_default_str();
    cmd->add_option("--hertz-prefactor", hertz, "eq. 4.9 prefactor: hertz or pd08-printed")->capture_default_str();
    cmd->add_option("--dt-fraction", dt_fraction,
                    "time step as a fraction of the shortest contact period (warning above 0.1, error above 1/3)")
        ->capture_default_str();
  }
  /// The configuration with the conventions parsed (throws InputError on bad keywords).
  nbody::ModelConfig config() const {
    nbody::ModelConfig c = cfg;
    c.pair_options.twisting_modulus = contact::parse_twisting_modulus(twisting_modulus);
    c.pair_options.rolling_critical = contact::parse_rolling_critical(rolling_critical);
    c.pair_options.hertz_prefactor = contact::parse_hertz_prefactor(hertz);
    nbody::ContactModel check(c);  // validates the keywords against the registry
    require_in_range("--dt-fraction", dt_fraction, 0.0, nbody::kDtMaxFraction, "of the shortest contact period",
                     false, true);
    if (dt_fraction > nbody::kDtWarnFraction)
      std::cerr << "dustcake: warning: --dt-fraction " << dt_fraction << " is above " << nbody::kDtWarnFraction
                << " of the shortest contact period: energies and verdicts lose accuracy (default 0.02)\n";
    return c;
  }
  static Json to_json(const nbody::ModelConfig& c, double dt_fraction) {
    Json o = Json::object();
    o["normal"] = c.normal;
    o["damping"] = c.damping;
    o["rolling"] = c.rolling;
    o["sliding"] = c.sliding;
    o["twisting"] = c.twisting;
    o["asperity"] = c.asperity;
    o["twisting_modulus"] = std::string(contact::to_string(c.pair_options.twisting_modulus));
    o["rolling_critical"] = std::string(contact::to_string(c.pair_options.rolling_critical));
    o["hertz_prefactor"] = std::string(contact::to_string(c.pair_options.hertz_prefactor));
    o["dt_fraction_of_period"] = dt_fraction;
    return o;
  }
};

/// Prints the registry table (keyword, kind, description).
inline void print_registry(std::ostream& os) {
  for (const auto& e : nbody::registry())
    os << "  " << to_string(e.kind) << std::string(10 - to_string(e.kind).size(), ' ') << e.keyword
       << std::string(e.keyword.size() < 14 ? 14 - e.keyword.size() : 1, ' ') << e.description << "\n";
}

}  // namespace dustcake::cli
