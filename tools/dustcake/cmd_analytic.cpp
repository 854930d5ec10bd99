// `dustcake analytic`: every closed-form contact quantity of one material and radius.
#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/contact/report.hpp"

namespace dustcake::cli {

namespace {
struct AnalyticOptions {
  std::string material = "silica-pd08";
  std::string radius;  // default: the material's default radius
  std::string geometry = "sphere-sphere";
  int chain_length = 50;
  bool json = false;
  std::string twisting = "half-shear";
  std::string rolling_critical = "material";
  std::string hertz = "hertz";
  std::string sticking = "hysteresis-cycle";
  std::string rolling_spring = "pd08";
  std::string chain_springs = "pd08";
  std::string calibrate_velocity, calibrate_radius;
  std::string impact_velocity, impact_time = "1e-9 s", yield_pressure = "104 MPa";
  std::string plot;
};

void run_analytic(const AnalyticOptions& o) {
  Files().out("--plot", o.plot).check();
  contact::AnalyticRequest req;
  req.material = find_material(o.material);
  req.radius = o.radius.empty() ? req.material.default_radius : quantity(o.radius, units::dim::length, "--radius");
  req.geometry = contact::parse_geometry(o.geometry);
  req.chain_length = o.chain_length;
  req.options.twisting_modulus = contact::parse_twisting_modulus(o.twisting);
  req.options.rolling_critical = contact::parse_rolling_critical(o.rolling_critical);
  req.options.hertz_prefactor = contact::parse_hertz_prefactor(o.hertz);
  req.options.sticking_energy = contact::parse_sticking_energy(o.sticking);
  req.rolling_spring = contact::parse_rolling_spring(o.rolling_spring);
  req.chain_springs = contact::parse_chain_springs(o.chain_springs);
  if (!o.calibrate_velocity.empty()) {
    req.calibrate_velocity = quantity(o.calibrate_velocity, units::dim::velocity, "--calibrate-velocity");
    require_positive("--calibrate-velocity", req.calibrate_velocity, "m/s");
  }
  if (!o.calibrate_radius.empty()) {
    req.calibrate_radius = quantity(o.calibrate_radius, units::dim::length, "--calibrate-radius");
    require_in_range("--calibrate-radius", req.calibrate_radius, 0.0, 1e-2, "m");
  }
  if (!o.impact_velocity.empty()) {
    req.impact_velocity = quantity(o.impact_velocity, units::dim::velocity, "--impact-velocity");
    require_positive("--impact-velocity", req.impact_velocity, "m/s");
  }
  req.impact_time = quantity(o.impact_time, units::dim::time, "--impact-time");
  req.yield_pressure = quantity(o.yield_pressure, units::dim::pressure, "--yield-pressure");
  const auto rep = contact::analytic_report(req);
  if (!o.plot.empty()) {
    const auto pp = contact::pair_properties(req.material, req.radius, req.geometry, req.options);
    contact::write_jkr_curve_svg(pp, "JKR contact with hysteresis: " + req.material.name + ", " +
                                         std::string(contact::to_string(req.geometry)), o.plot);
  }
  if (o.json) {
    std::cout << rep.json.dump() << "\n";
  } else {
    std::cout << rep.text();
  }
}
}  // namespace

void setup_analytic(CLI::App& app) {
  auto o = std::make_shared<AnalyticOptions>();
  auto* cmd = app.add_subcommand("analytic", "Closed-form contact mechanics of one material and monomer radius");
  cmd->add_option("--material,-m", o->material, "Built-in material name or .toml file")->capture_default_str();
  cmd->add_option("--radius,-r", o->radius, "Monomer radius with unit, e.g. 0.6um (default: the material's)");
  cmd->add_option("--geometry", o->geometry, "sphere-sphere (equal grains) or sphere-flat")->capture_default_str();
  cmd->add_option("--chain-length", o->chain_length, "Grains in the chain of eq. 4.29 (>= 2)")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object in SI units");
  cmd->add_option("--twisting-modulus", o->twisting, "half-shear (G/2) or effective (G*)")->capture_default_str();
  cmd->add_option("--rolling-critical", o->rolling_critical, "material or krijt2014 (a0/12)")->capture_default_str();
  cmd->add_option("--hertz-prefactor", o->hertz, "eq. 4.9 prefactor: hertz or pd08-printed")->capture_default_str();
  cmd->add_option("--sticking-energy", o->sticking, "hysteresis-cycle or breaking")->capture_default_str();
  cmd->add_option("--rolling-spring", o->rolling_spring, "pd08 (6 pi gamma), no-slip (3 pi gamma), wada (12 pi gamma)")
      ->capture_default_str();
  cmd->add_option("--chain-springs", o->chain_springs, "pd08 (1 - 1/n) or n-minus-one")->capture_default_str();
  cmd->add_option("--calibrate-velocity", o->calibrate_velocity,
                  "Calibrate the asperity parameter to this measured v_crit onto a flat, e.g. 1.2m/s");
  cmd->add_option("--calibrate-radius", o->calibrate_radius, "Radius of the calibration measurement (default --radius)");
  cmd->add_option("--impact-velocity", o->impact_velocity, "Report the PD08 impact estimate (F = mu v/dt) at this speed");
  cmd->add_option("--impact-time", o->impact_time, "dt of the impact estimate")->capture_default_str();
  cmd->add_option("--yield-pressure", o->yield_pressure, "Yield pressure for the impact estimate")->capture_default_str();
  cmd->add_option("--plot", o->plot, "Write the JKR force-overlap curve with its hysteresis path as SVG");
  cmd->callback([o] { run_analytic(*o); });
}

}  // namespace dustcake::cli
