#pragma once
// Options of the contact model shared by the experiment subcommands: --model PRESET (default: `default`, the
// paper's model, for every command), one keyword option per sub-model kind (--normal, --damping, ... from the
// registry, lib/dustcake/nbody/registry.cpp; given explicitly they override the preset), the closed-form
// conventions and the time step.
#include <CLI/CLI.hpp>
#include <array>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/core/units.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::cli {

/// --material and --radius of the commands that build their own grains (collide, wave chain, vibrate).
struct GrainOptions {
  std::string material = "silica-pd08";
  std::string radius;
  void bind(CLI::App* cmd) {
    cmd->add_option("--material,-m", material, "Built-in material name or .toml file")->capture_default_str();
    cmd->add_option("--radius,-r", radius, "Monomer radius with unit, e.g. 0.6um (default: the material's)");
  }
  /// The material and the radius (the material's default when --radius is not given) [m].
  std::pair<Material, double> resolve() const {
    const Material m = find_material(material);
    const double r = radius.empty() ? m.default_radius : units::parse_quantity(radius, units::dim::length, "--radius");
    require_in_range("--radius", r, 0.0, 1e-2, "m");
    return {m, r};
  }
};

struct ModelOptions {
  std::string preset = "default";
  std::array<std::string, nbody::kKinds.size()> keywords;
  std::string twisting_modulus = "half-shear", rolling_critical = "material", hertz = "hertz";
  double dt_fraction = 1.0 / 50.0;
  CLI::Option* preset_opt = nullptr;
  std::array<CLI::Option*, nbody::kKinds.size()> kind_opts{};

  void bind(CLI::App* cmd) {
    preset_opt = cmd->add_option("--model", preset,
                                 "sub-model preset (" + nbody::preset_names() +
                                     "; default: the paper's model): sets all six keywords; explicit --normal ... "
                                     "override it")
                     ->capture_default_str();
    nbody::ModelConfig shown;
    nbody::apply_preset("default", shown);
    for (std::size_t k = 0; k < nbody::kKinds.size(); ++k) {
      const nbody::Kind kind = nbody::kKinds[k];
      keywords[k] = shown[kind];
      kind_opts[k] = cmd->add_option("--" + std::string(nbody::to_string(kind)), keywords[k],
                                     std::string(nbody::to_string(kind)) + " sub-model: " + nbody::keywords_of(kind))
                         ->capture_default_str();
    }
    cmd->add_option("--twisting-modulus", twisting_modulus, "half-shear (G/2) or effective (G*)")->capture_default_str();
    cmd->add_option("--rolling-critical", rolling_critical, "material or krijt2014 (a0/12)")->capture_default_str();
    cmd->add_option("--hertz-prefactor", hertz, "eq. 4.9 prefactor: hertz or pd08-printed")->capture_default_str();
    cmd->add_option("--dt-fraction", dt_fraction,
                    "time step as a fraction of the shortest contact period (warning above 0.1, error above 1/3)")
        ->capture_default_str();
  }

  /// The configuration for grains of `material`: the preset (nbody::preset_for: the paper's plastic asperities
  /// only for a material with a calibrated eps), the keywords given explicitly over it, the conventions. Throws
  /// InputError on bad keywords.
  nbody::ModelConfig config(const Material& material) const {
    nbody::ModelConfig c = nbody::preset_for(preset, material);
    for (std::size_t k = 0; k < nbody::kKinds.size(); ++k)
      if (kind_opts[k] && kind_opts[k]->count() > 0) c[nbody::kKinds[k]] = keywords[k];
    c.pair_options = pair_options();
    nbody::ContactModel check(c);  // validates the keywords against the registry
    require_in_range("--dt-fraction", dt_fraction, 0.0, nbody::kDtMaxFraction, "of the shortest contact period",
                     false, true);
    if (dt_fraction > nbody::kDtWarnFraction)
      std::cerr << "dustcake: warning: --dt-fraction " << dt_fraction << " is above " << nbody::kDtWarnFraction
                << " of the shortest contact period: energies and verdicts lose accuracy (default 0.02)\n";
    return c;
  }
  /// The preset with the keywords given over it and the conventions, before any material's calibration is known
  /// (which engine forms a model needs, e.g. an engine's refusals before an aggregate is read); unchecked.
  nbody::ModelConfig requested() const {
    nbody::ModelConfig c;
    nbody::apply_preset(preset, c);
    for (std::size_t k = 0; k < nbody::kKinds.size(); ++k)
      if (kind_opts[k] && kind_opts[k]->count() > 0) c[nbody::kKinds[k]] = keywords[k];
    c.pair_options = pair_options();
    return c;
  }
  /// The closed-form conventions (--twisting-modulus, --rolling-critical, --hertz-prefactor).
  contact::PairOptions pair_options() const {
    contact::PairOptions p;
    p.twisting_modulus = contact::parse_twisting_modulus(twisting_modulus);
    p.rolling_critical = contact::parse_rolling_critical(rolling_critical);
    p.hertz_prefactor = contact::parse_hertz_prefactor(hertz);
    return p;
  }
  /// The configuration for an aggregate of the named materials (the first one's calibration decides the preset).
  nbody::ModelConfig config(const std::vector<std::string>& materials) const {
    return config(find_material(materials.empty() ? std::string("silica-pd08") : materials.front()));
  }
  /// The kinds the user asked for: given explicitly, or all of them when --model was given.
  std::vector<nbody::Kind> explicit_kinds() const {
    std::vector<nbody::Kind> v;
    for (std::size_t k = 0; k < nbody::kKinds.size(); ++k)
      if ((preset_opt && preset_opt->count() > 0) || (kind_opts[k] && kind_opts[k]->count() > 0))
        v.push_back(nbody::kKinds[k]);
    return v;
  }
};

/// Prints the registry table (keyword, kind, description) and the presets.
inline void print_registry(std::ostream& os) {
  for (const auto& e : nbody::registry())
    os << "  " << to_string(e.kind) << std::string(10 - to_string(e.kind).size(), ' ') << e.keyword
       << std::string(e.keyword.size() < 16 ? 16 - e.keyword.size() : 1, ' ') << e.description << "\n";
  os << "presets (--model NAME):\n";
  for (const auto& p : nbody::model_presets()) {
    nbody::ModelConfig c;
    c.keywords = p.keywords;
    os << "  " << p.name << std::string(p.name.size() < 14 ? 14 - p.name.size() : 1, ' ') << nbody::describe(c) << "\n"
       << std::string(16, ' ') << p.description << "\n";
  }
}

}  // namespace dustcake::cli
