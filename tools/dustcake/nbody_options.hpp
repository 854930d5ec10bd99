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
  std::string preset;  ///< --model NAME: a registry preset, applied first (explicit --normal etc. win)

  /// Binds --normal, --damping, --rolling, --sliding, --twisting, --asperity, the conventions and --dt-fraction.
  /// `defaults` gives the initial keywords.
  void bind(CLI::App* cmd, const nbody::ModelConfig& defaults) {
    cfg = defaults;
    std::string presets;
    for (const auto& p : nbody::model_presets()) presets += (presets.empty() ? "" : "|") + p.name;
    cmd->add_option("--model", preset,
                    "sub-model preset (" + presets + "): sets all six keywords; explicit --normal ... override it");
    auto kw = [&](const char* name, std::string nbody::ModelConfig::*member, nbody::Kind k) {
      auto* opt = cmd->add_option(name, cfg.*member, std::string(to_string(k)) + " sub-model: " + nbody::keywords_of(k))
                      ->capture_default_str();
      explicit_opts.push_back({opt, member});
    };
    kw("--normal", &nbody::ModelConfig::normal, nbody::Kind::normal);
    kw("--damping", &nbody::ModelConfig::damping, nbody::Kind::damping);
    kw("--rolling", &nbody::ModelConfig::rolling, nbody::Kind::rolling);
    kw("--sliding", &nbody::ModelConfig::sliding, nbody::Kind::sliding);
    kw("--twisting", &nbody::ModelConfig::twisting, nbody::Kind::twisting);
    kw("--asperity", &nbody::ModelConfig::asperity, nbody::Kind::asperity);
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
    if (!preset.empty()) {
      nbody::apply_preset(preset, c);
      // keywords given explicitly on the command line override the preset
      for (const auto& [opt, member] : explicit_opts)
        if (opt->count() > 0) c.*member = cfg.*member;
    }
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
  std::vector<std::pair<CLI::Option*, std::string nbody::ModelConfig::*>> explicit_opts;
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
       << std::string(e.keyword.size() < 16 ? 16 - e.keyword.size() : 1, ' ') << e.description << "\n";
  os << "presets (--model NAME):\n";
  for (const auto& p : nbody::model_presets())
    os << "  " << p.name << std::string(p.name.size() < 14 ? 14 - p.name.size() : 1, ' ') << "normal=" << p.normal
       << " damping=" << p.damping << " rolling=" << p.rolling << " sliding=" << p.sliding
       << " twisting=" << p.twisting << " asperity=" << p.asperity << "\n"
       << std::string(16, ' ') << p.description << "\n";
}

}  // namespace dustcake::cli
