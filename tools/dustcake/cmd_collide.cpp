// `dustcake collide`: two-body impacts, a stick/bounce verdict per velocity, the coefficient of restitution and
// the measured critical velocity (bisection), beside the closed forms. Library: experiments/collide.hpp.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <tuple>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/report.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct CollideOptions {
  GrainOptions grain;
  std::string target = "sphere";
  std::string velocity = "0.05:3m/s";
  int samples = 8;
  bool json = false;
  std::string impact_parameter, angle = "0";
  std::string asperity_epsilon, calibrate_asperity;
  double precision = 1e-3;
  bool no_vcrit = false, list_models = false;
  bool no_event_resolution = false;
  double phase = 0.37;
  ModelOptions model;
  EngineOptions engine;
};

void run_collide(CollideOptions& o) {
  if (o.list_models) {
    std::cout << "contact sub-models (lib/dustcake/nbody/registry.cpp):\n";
    print_registry(std::cout);
    return;
  }
  experiments::CollideSetup s;
  std::tie(s.material, s.radius) = o.grain.resolve();
  s.target = experiments::parse_target(o.target);
  s.dt_fraction = o.model.dt_fraction;
  s.phase = o.phase;
  s.resolve_events = !o.no_event_resolution;
  if (!o.impact_parameter.empty()) s.impact_parameter = quantity(o.impact_parameter, units::dim::length, "--impact-parameter");
  s.angle = units::parse_quantity(o.angle, units::dim::dimensionless, "--angle (rad)");
  if (!o.asperity_epsilon.empty())
    s.material.asperity_epsilon = quantity(o.asperity_epsilon, units::dim::surface_energy, "--asperity-epsilon");
  if (!o.calibrate_asperity.empty()) {
    // "V" or "V@R": calibrate eps to a measured v_crit V of radius R (default --radius) onto a flat (mu = m).
    const auto at = o.calibrate_asperity.find('@');
    const double v = quantity(o.calibrate_asperity.substr(0, at), units::dim::velocity, "--calibrate-asperity");
    const double r = at == std::string::npos
                         ? s.radius
                         : quantity(o.calibrate_asperity.substr(at + 1), units::dim::length, "--calibrate-asperity radius");
    const auto conventions = o.model.pair_options();
    const auto pf = contact::pair_properties(s.material, r, contact::Geometry::sphere_flat, conventions);
    s.material.asperity_epsilon = contact::calibrate_asperity_epsilon(
        v, pf.mu, pf.jkr, contact::StickingEnergy::hysteresis_cycle, conventions.hertz_prefactor);
  }
  s.model = o.model.config(s.material);
  // Bare numbers are m/s: the issue's contract spells the option as `--velocity 0.05:3`.
  const auto [v_lo, v_hi] = quantity_range(o.velocity, units::dim::velocity, "--velocity", true);
  require_positive("--velocity (lower end)", v_lo, "m/s");
  if (v_hi < v_lo) throw InputError("--velocity", o.velocity, "lo:hi with lo <= hi");
  if (o.samples < 1 || o.samples > 1000) throw InputError("--samples", std::to_string(o.samples), "1 .. 1000");
  require_in_range("--precision", o.precision, 1e-6, 0.5);
  s.validate(v_lo);

  const auto engine = o.engine.make("", "collide");
  const auto choice = experiments::choose_model(*engine, s.model, o.model.explicit_kinds());
  s.model = choice.config;
  engine->check(s);  // what the engine cannot run for this model (e.g. --target flat on stock LAMMPS), before any run
  {
    nbody::ContactModel check(s.model);  // sub-model parameter checks (e.g. asperity eps) before any output
    check.add_pair_type(experiments::collision_pair(s));
  }
  const auto pair = experiments::collision_pair(s);
  const double predicted = experiments::predicted_critical_velocity(*engine, s);
  Json out = Json::object();
  out["command"] = "collide";
  out["material"] = s.material.name;
  out["radius_m"] = s.radius;
  out["target"] = o.target;
  out["model"] = experiments::model_json(s.model, s.dt_fraction, o.model.preset);
  out["reduced_radius_m"] = pair.jkr.R;
  out["reduced_mass_kg"] = pair.mu;
  out["period_s"] = pair.period;
  out["asperity_epsilon_J_per_m2"] = s.material.asperity_epsilon;
  if (s.target == experiments::Target::sphere) out["impact_parameter_m"] = s.impact_parameter;
  else out["angle_rad"] = s.angle;
  const Json analytic = experiments::collide_analytic_json(s);
  out["analytic"] = analytic;
  out["v_crit_predicted_m_per_s"] = predicted;
  merge_json(out, o.engine.json(*engine, choice.not_mapped(), {"energy_balance_error"}));

  if (!o.json) {
    std::printf("collide: %s, r0 = %s m, target %s; %s (preset %s); dt = %s T_min\n", s.material.name.c_str(),
                format_number(s.radius).c_str(), o.target.c_str(), nbody::describe(s.model).c_str(),
                o.model.preset.c_str(), format_number(s.dt_fraction).c_str());
    if (const auto line = o.engine.describe(*engine); !line.empty()) std::printf("  %s\n", line.c_str());
    std::printf("  %-14s %-8s %-12s %-14s\n", "v [m/s]", "verdict", "restitution", "contact [s]");
  }
  Json samples = Json::array();
  for (int k = 0; k < o.samples; ++k) {
    const double v = o.samples == 1 || v_hi == v_lo ? v_lo : v_lo * std::pow(v_hi / v_lo, double(k) / (o.samples - 1));
    char run[32];
    std::snprintf(run, sizeof run, "v%03d", k);
    const auto r = experiments::collide(*engine, s, v, run);
    samples.push_back(experiments::collision_json(r, engine->features()));
    if (!o.json)
      std::printf("  %-14.5g %-8s %-12.5f %-14.4g\n", v, r.stuck ? "stick" : "bounce", r.restitution, r.contact_time);
    if (v_hi == v_lo) break;
  }
  out["samples"] = samples;
  if (!o.no_vcrit) {
    const auto vc = experiments::critical_velocity(*engine, s, o.precision);
    out["v_crit_measured_m_per_s"] = vc.v_crit;
    out["v_crit_bracket_m_per_s"] = Json(Json::Array{vc.v_stick, vc.v_bounce});
    out["v_crit_relative_precision"] = o.precision;
    out["v_crit_simulations"] = vc.simulations;
    if (!o.json) {
      std::printf("  v_crit measured  %.6g m/s (bisection to %.1e relative; %d collisions)\n", vc.v_crit, o.precision,
                  vc.simulations);
      std::printf("  v_crit predicted %.6g m/s (closed form matching the sub-models)\n", predicted);
      std::printf("  closed forms: hysteresis cycle %.4g, E_break %.4g, DT97 (1.07) %.4g, Chokshi (3.86) %.4g m/s\n",
                  analytic.find("hysteresis_cycle_m_per_s")->as_number(),
                  analytic.find("breaking_energy_m_per_s")->as_number(),
                  analytic.find("dominik_tielens_1997_m_per_s")->as_number(),
                  analytic.find("chokshi_1993_m_per_s")->as_number());
    }
  }
  if (o.json) std::cout << out.dump() << "\n";
}
}  // namespace

void setup_collide(CLI::App& app) {
  auto o = std::make_shared<CollideOptions>();
  auto* cmd = app.add_subcommand("collide", "Two-body impacts: stick/bounce, restitution, v_crit (default: the paper's model)");
  o->grain.bind(cmd);
  cmd->add_option("--target", o->target, "sphere (an equal grain, centre-of-mass frame), flat (fixed wall) or wall-grain (fixed PD08 wall grain, r = 100 um)")
      ->capture_default_str();
  cmd->add_option("--velocity,-v", o->velocity, "Impact speed or range lo:hi (relative speed; unit optional, bare numbers are m/s: 0.05:3 = 0.05:3m/s)")
      ->capture_default_str();
  cmd->add_option("--samples", o->samples, "Velocities sampled (log-spaced) over the range")->capture_default_str();
  cmd->add_option("--impact-parameter", o->impact_parameter, "Oblique sphere impact: centre offset, e.g. 0.3um");
  cmd->add_option("--angle", o->angle, "Oblique flat impact: angle from the normal [rad]")->capture_default_str();
  cmd->add_option("--asperity-epsilon", o->asperity_epsilon, "PD08 asperity parameter eps = Y h, e.g. 350mJ/m^2");
  cmd->add_option("--calibrate-asperity", o->calibrate_asperity,
                  "Calibrate eps to a measured v_crit onto a flat: V or V@R, e.g. 1.2m/s@0.6um");
  cmd->add_option("--precision", o->precision, "Relative precision of the v_crit bisection")->capture_default_str();
  cmd->add_flag("--no-vcrit", o->no_vcrit, "Skip the v_crit bisection");
  cmd->add_option("--phase", o->phase, "Fraction of a time step at which the surfaces touch (0..1)")->capture_default_str();
  cmd->add_flag("--no-event-resolution", o->no_event_resolution,
                "Switch contact forces on/off at the detecting step only (the plain scheme; for convergence studies)");
  cmd->add_flag("--list-models", o->list_models, "Print the sub-model registry and exit");
  cmd->add_flag("--json", o->json, "Print one JSON object in SI units");
  o->engine.bind(cmd);
  o->model.bind(cmd);
  cmd->callback([o] { run_collide(*o); });
}

}  // namespace dustcake::cli
