#include "dustcake/core/material.hpp"

#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "dustcake/core/error.hpp"
#include "dustcake/core/units.hpp"

namespace dustcake {

namespace u = units;

double Material::pair_effective_modulus() const {
  if (effective_modulus) return *effective_modulus;
  return youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
}

double Material::shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }

void Material::validate() const {
  const double inf = std::numeric_limits<double>::infinity();
  const std::string who = "material '" + name + "' ";
  if (name.empty()) throw InputError("material name", "\"\"", "a non-empty name");
  require_in_range(who + "surface_energy", surface_energy, 0.0, 10.0, "J m^-2");
  require_in_range(who + "youngs_modulus", youngs_modulus, 0.0, 2e12, "Pa");
  require_in_range(who + "poisson_ratio", poisson_ratio, 0.0, 0.5, "", true, false);
  require_in_range(who + "density", density, 0.0, 3e4, "kg m^-3");
  require_in_range(who + "xi_crit", xi_crit, 0.0, 1e-6, "m");
  require_in_range(who + "asperity_epsilon", asperity_epsilon, 0.0, 1e4, "J m^-2", true, false);
  if (effective_modulus) require_in_range(who + "effective_modulus", *effective_modulus, 0.0, 2e12, "Pa");
  require_in_range(who + "default_radius", default_radius, 0.0, 1e-2, "m");
  require_in_range(who + "rolling_multiplier", rolling_multiplier, 0.0, 1e4);
  require_in_range(who + "sliding_multiplier", sliding_multiplier, 0.0, 1e4);
  require_in_range(who + "twisting_multiplier", twisting_multiplier, 0.0, 1e4);
  require_in_range(who + "viscoelastic_time", viscoelastic_time, 0.0, inf, "s", true, false);
}

const std::vector<Material>& builtin_materials() {
  static const std::vector<Material> mats = [] {
    std::vector<Material> v;
    {
      Material m;
      m.name = "silica-pd08";
      m.description = "Amorphous silica as used by Paszun & Dominik 2008 (Table 4.1), xi_crit = 20 A";
      m.surface_energy = 25.0 * u::erg_per_cm2;
      m.youngs_modulus = 54e9;
      m.poisson_ratio = 0.17;
      m.density = 2.65 * u::g_per_cm3;
      m.xi_crit = 20.0 * u::angstrom;
      m.effective_modulus = 2.78e11 * u::dyn_per_cm2;
      m.default_radius = 0.6 * u::micron;
      // Calibrated with `dustcake analytic` to Poppe et al. 2000 (1.2 m/s, 0.6 um onto a flat) with the
      // Hertz-consistent eq. 4.9 prefactor and the hysteresis-cycle JKR energy; see docs/physics.md section 6.
      // = contact::calibrate_asperity_epsilon(1.2 m/s, sphere-flat, r0 = 0.6 um, hertz, hysteresis-cycle);
      // the test "silica-pd08 asperity parameter is its own calibration" keeps this number honest.
      m.asperity_epsilon = 0.34879095391127224;
      m.references = {
          "Paszun, D. & Dominik, C. 2008, A&A 484, 859 (Table 4.1: E* = 2.78e11 dyn/cm^2, gamma = 25 erg/cm^2, "
          "rho = 2.65 g/cm^3; xi_crit = 20 A)",
          "E = 54 GPa, nu = 0.17 for silica (Heim et al. 1999, PRL 83, 3328), used for the shear moduli",
          "Poppe, Blum & Henning 2000, ApJ 533, 454 (sticking velocity used to calibrate asperity_epsilon)"};
      m.notes = "E* is taken from Table 4.1 directly; E and nu enter only through G and G*.";
      v.push_back(m);
    }
    {
      // silica-pd08 with the rolling and sliding factors of `dustcake calibrate` against the omnidirectional
      // laboratory curve (docs/tables.md section 8, docs/validation.md "A laboratory-calibrated silica"), at the
      // laboratory grains' radius 0.75 um. Provenance (target, command, seed) in notes.
      Material m = v.front();
      m.name = "silica-lab";
      m.description = "PROVISIONAL, not a calibrated result: silica-pd08 with rolling x 80, sliding x 0.16 fitted to "
                      "the omnidirectional laboratory compression curve, the sliding factor on the edge of its "
                      "calibration grid and the rolling factor not jointly constrained (one 64-grain seed), "
                      "r0 = 0.75 um";
      m.default_radius = 0.75 * u::micron;
      m.rolling_multiplier = 80;
      m.sliding_multiplier = 0.15999999999999998;  // = 2.5^-2, the grid point itself
      m.references.push_back(
          "calibration target: the omnidirectional laboratory compression curve miluphcuda's Sirono model defaults to "
          "(Sigma = 13 kPa ((0.58 - 0.12)/(0.58 - phi) - 1)^(0.58 ln 10), r0 = 0.75 um; attributed to Guettler et al. "
          "2009, ApJ 701, 130, used by Geretshauser et al. 2010, A&A 513, A58)");
      m.references.push_back("Seizinger, A., Speith, R. & Kley, W. 2012, A&A 541, A59 (rolling and sliding raised to match "
                             "laboratory compression curves)");
      m.notes = "Calibrated by `dustcake calibrate --material silica-pd08 --rolling-grid 20,40,80 --sliding-grid 1,2.5 "
          "--refine 1 --seeds 1 --threads 1 --grains 64 --seed 1` (17 isotropic compressions of one 64-grain RBD cake, "
          "seed 1, r0 = 0.75 um, strain rate 2504 /s = table build's) against the default target, the omnidirectional "
          "laboratory curve at phi = 0.15 .. 0.45: rms ln(model/lab) = 0.24 (ratios 0.84 .. 1.68). FLAGGED, provisional: "
          "the sliding factor lies on the edge of the searched grid (the objective still fell towards weaker "
          "sliding), and the rolling factor is not jointly constrained (80 +- 28 with the sliding factor held); "
          "one seed of 64 grains. Other values as silica-pd08.";
      v.push_back(m);
    }
    {
      Material m;
      m.name = "silica-seizinger";
      m.description = "Silica of the Seizinger/Lumajord DustSimulation code (gamma = 20 mJ/m^2), xi_crit = 20 A";
      m.surface_energy = 20.0 * u::erg_per_cm2;
      m.youngs_modulus = 54e9;
      m.poisson_ratio = 0.17;
      m.density = 2.65 * u::g_per_cm3;
      m.xi_crit = 20.0 * u::angstrom;
      m.default_radius = 0.6 * u::micron;
      m.references = {"Seizinger, A., Speith, R. & Kley, W. 2012, A&A 541, A59 (silica, gamma = 20 mJ/m^2)",
                      "Heim, L.-O., Blum, J., Preuss, M. & Butt, H.-J. 1999, PRL 83, 3328 (E, nu, rolling)"};
      m.notes = "Values as in the Materials/Silicate.mat file of the public DustSimulation code.";
      v.push_back(m);
    }
    {
      Material m;
      m.name = "ice-dt97";
      m.description = "Water ice of Dominik & Tielens 1997 (gamma = 370 mJ/m^2)";
      m.surface_energy = 370.0 * u::erg_per_cm2;
      m.youngs_modulus = 7e9;
      m.poisson_ratio = 0.25;
      m.density = 1.0 * u::g_per_cm3;
      m.xi_crit = 8.0 * u::angstrom;
      m.default_radius = 0.1 * u::micron;
      m.references = {"Dominik, C. & Tielens, A. G. G. M. 1997, ApJ 480, 647 (Table 3: ice gamma = 370 erg/cm^2, "
                      "E = 7e10 dyn/cm^2, nu = 0.25, rho = 1 g/cm^3)",
                      "xi_crit = 8 A as in Wada et al. 2007, ApJ 661, 320"};
      m.notes = "rho = 1 g/cm^3 as in DT97; the seed's ice sound speeds (885/250 m/s) need this set.";
      v.push_back(m);
    }
    {
      Material m;
      m.name = "ice-wada";
      m.description = "Water ice of Wada et al. 2007 (gamma = 100 mJ/m^2), xi_crit = 8 A";
      m.surface_energy = 100.0 * u::erg_per_cm2;
      m.youngs_modulus = 7e9;
      m.poisson_ratio = 0.25;
      m.density = 1.0 * u::g_per_cm3;
      m.xi_crit = 8.0 * u::angstrom;
      m.default_radius = 0.1 * u::micron;
      m.references = {"Wada, K., Tanaka, H., Suyama, T., Kimura, H. & Yamamoto, T. 2007, ApJ 661, 320 "
                      "(ice: gamma = 100 mJ/m^2, E = 7 GPa, nu = 0.25, rho = 1 g/cm^3, xi_crit = 8 A, r0 = 0.1 um)"};
      v.push_back(m);
    }
    return v;
  }();
  return mats;
}

Material find_material(const std::string& name_or_path) {
  if (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".toml") {
    return load_material_toml(name_or_path);
  }
  for (const auto& m : builtin_materials())
    if (m.name == name_or_path) return m;
  std::string names;
  for (const auto& m : builtin_materials()) names += (names.empty() ? "" : ", ") + m.name;
  throw InputError("material", "\"" + name_or_path + "\"", "one of " + names + ", or a path to a .toml file");
}

namespace {

double read_quantity(const toml::node& node, const std::string& key, u::Dimension d, const std::string& src) {
  const std::string param = src + ": " + key;
  if (auto s = node.value<std::string>()) return u::parse_quantity(*s, d, param);
  if (auto x = node.value<double>()) {
    if (d == u::dim::dimensionless) return *x;
    throw InputError(param, format_number(*x),
                     "a string with a unit, e.g. \"" + format_number(*x) + " " + u::si_symbol(d) + "\"");
  }
  throw InputError(param, "(non-numeric value)", "a number or a string with a unit");
}

}  // namespace

Material material_from_toml(const std::string& text, const std::string& source_name) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source_name << ": TOML syntax error: " << e.description() << " (line " << e.source().begin.line << ")";
    throw IoError(os.str());
  }
  const std::set<std::string> required = {"name", "surface_energy", "youngs_modulus", "poisson_ratio", "density",
                                          "xi_crit"};
  Material m;
  m.asperity_epsilon = 0.0;
  std::set<std::string> seen;
  // A text key holds a string: `name = 5` is refused with the value as written, never read as "".
  auto as_text = [&source_name](const toml::node& node, const std::string& key) {
    if (const auto* v = node.as_string()) return v->get();
    std::ostringstream shown;
    node.visit([&shown](auto&& v) { shown << v; });
    throw InputError(source_name + ": " + key, shown.str(), "a string in quotes");
  };
  for (auto&& [k, node] : tbl) {
    const std::string key(k.str());
    seen.insert(key);
    if (key == "name") {
      m.name = as_text(node, key);
    } else if (key == "description") {
      m.description = as_text(node, key);
    } else if (key == "notes") {
      m.notes = as_text(node, key);
    } else if (key == "references") {
      if (auto arr = node.as_array()) {
        for (auto& e : *arr) m.references.push_back(as_text(e, key));
      } else {
        throw InputError(source_name + ": references", "(not an array)", "an array of strings");
      }
    } else if (key == "surface_energy") {
      m.surface_energy = read_quantity(node, key, u::dim::surface_energy, source_name);
    } else if (key == "youngs_modulus") {
      m.youngs_modulus = read_quantity(node, key, u::dim::pressure, source_name);
    } else if (key == "poisson_ratio") {
      m.poisson_ratio = read_quantity(node, key, u::dim::dimensionless, source_name);
    } else if (key == "density") {
      m.density = read_quantity(node, key, u::dim::density, source_name);
    } else if (key == "xi_crit") {
      m.xi_crit = read_quantity(node, key, u::dim::length, source_name);
    } else if (key == "asperity_epsilon") {
      m.asperity_epsilon = read_quantity(node, key, u::dim::surface_energy, source_name);
    } else if (key == "effective_modulus") {
      m.effective_modulus = read_quantity(node, key, u::dim::pressure, source_name);
    } else if (key == "default_radius") {
      m.default_radius = read_quantity(node, key, u::dim::length, source_name);
    } else if (key == "rolling_multiplier") {
      m.rolling_multiplier = read_quantity(node, key, u::dim::dimensionless, source_name);
    } else if (key == "sliding_multiplier") {
      m.sliding_multiplier = read_quantity(node, key, u::dim::dimensionless, source_name);
    } else if (key == "twisting_multiplier") {
      m.twisting_multiplier = read_quantity(node, key, u::dim::dimensionless, source_name);
    } else if (key == "viscoelastic_time") {
      m.viscoelastic_time = read_quantity(node, key, u::dim::time, source_name);
    } else {
      throw InputError(source_name + ": key", "\"" + key + "\"",
                       "one of name, description, surface_energy, youngs_modulus, poisson_ratio, density, xi_crit, "
                       "asperity_epsilon, effective_modulus, default_radius, rolling_multiplier, sliding_multiplier, "
                       "twisting_multiplier, viscoelastic_time, references, notes");
    }
  }
  for (const auto& r : required)
    if (!seen.count(r)) throw InputError(source_name + ": " + r, "(missing)", "a required key");
  if (m.default_radius == 0.0) m.default_radius = 0.6e-6;
  m.validate();
  return m;
}

Material load_material_toml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open material file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return material_from_toml(ss.str(), path);
}

std::string material_to_toml(const Material& m) {
  std::ostringstream os;
  auto q = [&](const char* key, double v, const char* unit) {
    os << key << " = \"" << format_number(v) << " " << unit << "\"\n";
  };
  auto str = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o + "\"";
  };
  os << "name = " << str(m.name) << "\n";
  if (!m.description.empty()) os << "description = " << str(m.description) << "\n";
  q("surface_energy", m.surface_energy, "J/m^2");
  q("youngs_modulus", m.youngs_modulus, "Pa");
  os << "poisson_ratio = " << format_number(m.poisson_ratio) << "\n";
  q("density", m.density, "kg/m^3");
  q("xi_crit", m.xi_crit, "m");
  q("asperity_epsilon", m.asperity_epsilon, "J/m^2");
  if (m.effective_modulus) q("effective_modulus", *m.effective_modulus, "Pa");
  q("default_radius", m.default_radius, "m");
  os << "rolling_multiplier = " << format_number(m.rolling_multiplier) << "\n";
  os << "sliding_multiplier = " << format_number(m.sliding_multiplier) << "\n";
  os << "twisting_multiplier = " << format_number(m.twisting_multiplier) << "\n";
  q("viscoelastic_time", m.viscoelastic_time, "s");
  os << "references = [";
  for (std::size_t i = 0; i < m.references.size(); ++i) os << (i ? ", " : "") << str(m.references[i]);
  os << "]\n";
  if (!m.notes.empty()) os << "notes = " << str(m.notes) << "\n";
  return os.str();
}

}  // namespace dustcake
