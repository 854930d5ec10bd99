// `dustcake materials [show NAME] [--json]`: list the built-in materials, or print one with units and sources.
#include <iostream>

#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"

namespace dustcake::cli {

namespace {

Json material_json(const Material& m) {
  Json o = Json::object();
  o["name"] = m.name;
  o["description"] = m.description;
  o["surface_energy_J_per_m2"] = m.surface_energy;
  o["youngs_modulus_Pa"] = m.youngs_modulus;
  o["poisson_ratio"] = m.poisson_ratio;
  o["density_kg_per_m3"] = m.density;
  o["xi_crit_m"] = m.xi_crit;
  o["asperity_epsilon_J_per_m2"] = m.asperity_epsilon;
  o["effective_modulus_Pa"] = m.pair_effective_modulus();
  o["effective_modulus_given"] = m.effective_modulus.has_value();
  o["shear_modulus_Pa"] = m.shear_modulus();
  o["default_radius_m"] = m.default_radius;
  o["rolling_multiplier"] = m.rolling_multiplier;
  o["sliding_multiplier"] = m.sliding_multiplier;
  o["twisting_multiplier"] = m.twisting_multiplier;
  o["viscoelastic_time_s"] = m.viscoelastic_time;
  Json refs = Json::array();
  for (const auto& r : m.references) refs.push_back(r);
  o["references"] = refs;
  o["notes"] = m.notes;
  return o;
}

void print_material(const Material& m) {
  auto line = [](const char* label, const std::string& val) { std::cout << "  " << label << val << "\n"; };
  std::cout << m.name << ": " << m.description << "\n";
  line("surface energy gamma      ", format_number(m.surface_energy) + " J/m^2 (per surface)");
  line("Young's modulus E         ", format_number(m.youngs_modulus) + " Pa");
  line("Poisson ratio nu          ", format_number(m.poisson_ratio));
  line("effective modulus E*      ", format_number(m.pair_effective_modulus()) + " Pa" +
                                         (m.effective_modulus ? " (given)" : " (from E, nu)"));
  line("shear modulus G           ", format_number(m.shear_modulus()) + " Pa");
  line("density rho               ", format_number(m.density) + " kg/m^3");
  line("critical rolling xi_crit  ", format_number(m.xi_crit) + " m");
  line("asperity parameter eps    ", format_number(m.asperity_epsilon) + " J/m^2");
  line("default monomer radius    ", format_number(m.default_radius) + " m");
  line("stiffening k_r, k_s, k_t  ", format_number(m.rolling_multiplier) + ", " + format_number(m.sliding_multiplier) +
                                         ", " + format_number(m.twisting_multiplier));
  if (m.viscoelastic_time > 0) line("viscoelastic T_vis        ", format_number(m.viscoelastic_time) + " s");
  std::cout << "  sources:\n";
  for (const auto& r : m.references) std::cout << "    - " << r << "\n";
  if (!m.notes.empty()) std::cout << "  notes: " << m.notes << "\n";
}

}  // namespace

void setup_materials(CLI::App& app) {
  auto* cmd = app.add_subcommand("materials", "List the built-in materials, or show one with units and sources");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON (SI units)");
  auto* show = cmd->add_subcommand("show", "Print every value of one material (built-in name or .toml file)");
  auto name = std::make_shared<std::string>();
  show->add_option("NAME", *name, "Material name or path to a .toml file")->required();
  show->add_flag("--json", *json, "Print JSON (SI units)");
  auto toml = std::make_shared<bool>(false);
  show->add_flag("--toml", *toml, "Print as a TOML material file with units (loads back with --material FILE.toml)");
  show->callback([json, toml, name] {
    const Material m = find_material(*name);
    if (*toml) {
      std::cout << "# Written by `dustcake materials show " << m.name << " --toml`\n" << material_to_toml(m);
    } else if (*json) {
      std::cout << material_json(m).dump() << "\n";
    } else {
      print_material(m);
    }
  });
  cmd->callback([cmd, json] {
    if (cmd->got_subcommand("show")) return;
    if (*json) {
      Json arr = Json::array();
      for (const auto& m : builtin_materials()) arr.push_back(material_json(m));
      std::cout << arr.dump() << "\n";
      return;
    }
    for (const auto& m : builtin_materials()) std::cout << m.name << "\t" << m.description << "\n";
  });
}

}  // namespace dustcake::cli
