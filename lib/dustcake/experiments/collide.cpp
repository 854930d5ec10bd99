#include "dustcake/experiments/collide.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <numbers>

#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/impact_rule.hpp"

namespace dustcake::experiments {

using nbody::System;
using nbody::Wall;
using nbody::EngineOptions;

namespace {
constexpr std::array<Keyword<Target>, 3> kTargets{
    {{Target::sphere, "sphere"}, {Target::flat, "flat"}, {Target::wall_grain, "wall-grain"}}};
}  // namespace

Target parse_target(const std::string& s) { return parse_keyword(kTargets, s, "--target"); }
std::string to_string(Target t) { return std::string(keyword_of(kTargets, t)); }

void CollideSetup::validate(double v) const {
  require_positive("impact velocity", v, "m/s");
  require_in_range("--velocity", v, 0.0, 1e4, "m/s");
  require_in_range("--radius", radius, 0.0, 1e-2, "m");
  require_in_range("step phase", phase, 0.0, 1.0, "", true, false);
  if (impact_parameter != 0.0 && target != Target::sphere)
    throw InputError("--impact-parameter", format_number(impact_parameter) + " m",
                     "0 unless --target sphere (use --angle for flat)");
  if (angle != 0.0 && target != Target::flat)
    throw InputError("--angle", format_number(angle), "0 unless --target flat (use --impact-parameter for sphere)");
  if (target == Target::sphere)
    require_in_range("--impact-parameter", impact_parameter, 0.0, 2.0 * radius, "m", true, false);
  if (target == Target::wall_grain) require_in_range("wall grain radius", wall_grain_radius, radius, 1e-2, "m");
  require_in_range("--angle", angle, 0.0, 0.5 * std::numbers::pi, "rad", true, false);
}

contact::PairProperties collision_pair(const CollideSetup& s) {
  if (s.target == Target::wall_grain)
    return contact::pair_properties(s.material, s.radius, s.material, s.wall_grain_radius, s.model.pair_options);
  return contact::pair_properties(s.material, s.radius,
                                  s.target == Target::sphere ? contact::Geometry::sphere_sphere
                                                             : contact::Geometry::sphere_flat,
                                  s.model.pair_options);
}

double predicted_critical_velocity(const CollideSetup& s) { return nbody::sticking_velocity(s.model, collision_pair(s)); }

CollisionResult simulate_collision(const CollideSetup& s, double v) {
  s.validate(v);
  const double r = s.radius;
  EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  opt.resolve_events = s.resolve_events;
  const bool sphere = s.target == Target::sphere, big = s.target == Target::wall_grain;
  std::vector<Eigen::Vector3d> x = {Eigen::Vector3d(sphere ? -10 * r : 10 * r, 0, 0)};
  if (sphere) x.emplace_back(10 * r, 0, 0);
  auto agg = equal_grains(x, r, s.material.name);
  if (big) {
    agg.position = {Eigen::Vector3d(s.wall_grain_radius + 10 * r, 0, 0), Eigen::Vector3d::Zero()};
    agg.radius = {r, s.wall_grain_radius};
    agg.material = {0, 0};
  }
  System sys(agg, {s.material}, opt);
  if (big) sys.set_prescribed(1, Eigen::Vector3d::Zero());
  int wall_index = -1;
  if (s.target == Target::flat) {
    Wall w;
    w.point0 = Eigen::Vector3d::Zero();
    w.normal = Eigen::Vector3d::UnitX();
    w.material = 0;
    wall_index = sys.add_wall(w);
  }
  sys.refresh_forces();  // fixes dt
  const double dt = sys.dt();
  const double approach = v * dt * (2.0 + s.phase);  // surfaces touch at t = (2 + phase) dt
  if (sphere) {
    const double b = s.impact_parameter;
    const double sx = std::sqrt(4.0 * r * r - b * b) + approach;
    sys.set_position(0, Eigen::Vector3d(-0.5 * sx, -0.5 * b, 0));
    sys.set_position(1, Eigen::Vector3d(0.5 * sx, 0.5 * b, 0));
    sys.set_velocity(0, Eigen::Vector3d(0.5 * v, 0, 0));
    sys.set_velocity(1, Eigen::Vector3d(-0.5 * v, 0, 0));
  } else if (big) {
    sys.set_position(0, Eigen::Vector3d(r + s.wall_grain_radius + approach, 0, 0));
    sys.set_velocity(0, Eigen::Vector3d(-v, 0, 0));
  } else {
    const double vn = v * std::cos(s.angle);
    sys.set_position(0, Eigen::Vector3d(r + vn * dt * (2.0 + s.phase), 0, 0));
    sys.set_velocity(0, Eigen::Vector3d(-vn, v * std::sin(s.angle), 0));
  }
  sys.refresh_forces();
  const auto pair = collision_pair(s);
  const double E_start = sys.energies().balance();
  const double K_start = sys.energies().kinetic();
  CollisionResult res;
  res.velocity = v;
  double t_onset = -1;
  Eigen::Vector3d n_impact = Eigen::Vector3d::UnitX();
  const long max_steps = 10 + static_cast<long>((s.stick_periods + 5.0) * pair.period / dt) + 1000;
  for (long k = 0; k < max_steps; ++k) {
    sys.step();
    ++res.steps;
    const ImpactStep verdict = impact_step(sys.time(), sys.events().onsets > 0,
                                           sys.events().ruptures > 0 && sys.contacts().empty(),
                                           s.stick_periods * pair.period, t_onset);
    if (verdict.onset) n_impact = sys.contacts().front().n;
    if (verdict.bounce) {
      res.stuck = false;
      res.contact_time = sys.time() - t_onset;
      double u_after;
      if (sphere || big) {
        const Eigen::Vector3d d = sys.positions()[1] - sys.positions()[0];
        u_after = (sys.velocities()[1] - sys.velocities()[0]).dot(d.normalized());
        res.restitution = u_after / std::abs(v * n_impact.x());
      } else {
        u_after = sys.velocities()[0].dot(sys.walls()[wall_index].normal);
        res.restitution = u_after / (v * std::cos(s.angle));
      }
      break;
    }
    if (verdict.stick) {
      res.stuck = true;
      res.contact_time = sys.time() - t_onset;
      break;
    }
    if (k == max_steps - 1) throw Error("collision: no verdict within the step budget (v = " + format_number(v) + ")");
  }
  res.final_energies = sys.energies();
  res.energy_balance_error = std::abs(res.final_energies.balance() - E_start) / K_start;
  return res;
}

CriticalVelocity find_critical_velocity(const CollideSetup& s, double v_lo, double v_hi, double rel_precision) {
  return find_critical_velocity([&s](double v) { return simulate_collision(s, v).stuck; }, v_lo, v_hi, rel_precision);
}

CriticalVelocity find_critical_velocity(const std::function<bool(double)>& sticks, double v_lo, double v_hi,
                                        double rel_precision) {
  require_in_range("bisection precision", rel_precision, 1e-8, 0.5);
  CriticalVelocity out;
  out.rel_precision = rel_precision;
  auto stuck = [&](double v) {
    ++out.simulations;
    return sticks(v);
  };
  for (int k = 0; !stuck(v_lo); ++k) {
    if (k > 30) throw Error("critical velocity: no sticking found down to " + format_number(v_lo) + " m/s");
    v_hi = v_lo;
    v_lo *= 0.5;
  }
  for (int k = 0; stuck(v_hi); ++k) {
    if (k > 30) throw Error("critical velocity: no bouncing found up to " + format_number(v_hi) + " m/s");
    v_lo = v_hi;
    v_hi *= 2.0;
  }
  while (v_hi - v_lo > rel_precision * 0.5 * (v_hi + v_lo)) {
    const double mid = 0.5 * (v_lo + v_hi);
    (stuck(mid) ? v_lo : v_hi) = mid;
  }
  out.v_stick = v_lo;
  out.v_bounce = v_hi;
  out.v_crit = 0.5 * (v_lo + v_hi);
  return out;
}

// ------------------------------------------------------------------------------------------- on an engine
CollisionResult collide(Engine& engine, const CollideSetup& s, double v, const std::string& run) {
  s.validate(v);
  return engine.collide(s, v, run);
}

double predicted_critical_velocity(const Engine& engine, const CollideSetup& s) {
  CollideSetup runs = s;
  runs.model = engine.use_model(s.model).runs;
  return predicted_critical_velocity(runs);
}

CriticalVelocity critical_velocity(Engine& engine, const CollideSetup& s, double rel_precision) {
  const double predicted = predicted_critical_velocity(engine, s);
  int k = 0;
  return find_critical_velocity(
      [&](double v) {
        char name[32];
        std::snprintf(name, sizeof name, "vcrit%03d", k++);
        return collide(engine, s, v, name).stuck;
      },
      0.7 * predicted, 1.4 * predicted, rel_precision);
}

}  // namespace dustcake::experiments
