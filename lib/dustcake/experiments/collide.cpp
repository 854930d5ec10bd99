#include "dustcake/nbody/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/lammps/mapping.hpp"

namespace dustcake::nbody {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

aggregate::Aggregate grains(const std::vector<Eigen::Vector3d>& x, double r, const std::string& material) {
  aggregate::Aggregate a;
  a.position = x;
  a.radius.assign(x.size(), r);
  a.material.assign(x.size(), 0);
  a.materials = {material};
  return a;
}
}  // namespace

Target parse_target(const std::string& s) {
  if (s == "sphere") return Target::sphere;
  if (s == "flat") return Target::flat;
  if (s == "wall-grain") return Target::wall_grain;
  throw InputError("--target", s, "sphere, flat or wall-grain");
}

contact::PairProperties collision_pair(const CollideSetup& s) {
  if (s.target == Target::wall_grain)
    return contact::pair_properties(s.material, s.radius, s.material, s.wall_grain_radius, s.model.pair_options);
  return contact::pair_properties(s.material, s.radius,
                                  s.target == Target::sphere ? contact::Geometry::sphere_sphere
                                                             : contact::Geometry::sphere_flat,
                                  s.model.pair_options);
}

double predicted_critical_velocity(const CollideSetup& s) {
  const auto p = collision_pair(s);
  if (s.model.asperity == "pd08")
    return contact::v_crit_asperity(p.asperity_epsilon, p.mu, p.jkr, contact::StickingEnergy::hysteresis_cycle,
                                    p.options.hertz_prefactor);
  // LAMMPS rules (jkr/lammps-2021): formed at delta = 0, broken at -delta_p, so the loss per cycle is
  // lammps::lammps_cycle_energy (0.46201 Fc delta_c) instead of E_cycle.
  if (s.model.normal == "jkr/lammps-2021") return contact::v_crit_energy(lammps::lammps_cycle_energy(p.jkr), p.mu);
  return contact::v_crit_energy(p.E_cycle, p.mu);
}

CollisionResult simulate_collision(const CollideSetup& s, double v) {
  require_positive("impact velocity", v, "m/s");
  require_in_range("step phase", s.phase, 0.0, 1.0, "", true, false);
  const double r = s.radius;
  EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  opt.resolve_events = s.resolve_events;
  const bool sphere = s.target == Target::sphere, big = s.target == Target::wall_grain;
  if (sphere) require_in_range("--impact-parameter", s.impact_parameter, 0.0, 2.0 * r, "m", true, false);
  if (big) require_in_range("wall grain radius", s.wall_grain_radius, r, 1e-2, "m");
  require_in_range("--angle", s.angle, 0.0, 0.5 * std::numbers::pi, "rad", true, false);
  std::vector<Eigen::Vector3d> x = {Eigen::Vector3d(sphere ? -10 * r : 10 * r, 0, 0)};
  if (sphere) x.emplace_back(10 * r, 0, 0);
  auto agg = grains(x, r, s.material.name);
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
    if (t_onset < 0 && sys.events().onsets > 0) {
      t_onset = sys.time();
      n_impact = sys.contacts().front().n;
    }
    if (t_onset >= 0 && sys.events().ruptures > 0 && sys.contacts().empty()) {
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
    if (t_onset >= 0 && sys.time() - t_onset > s.stick_periods * pair.period) {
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

// ------------------------------------------------------------------------------------------- chain
Arrival parse_arrival(const std::string& s) {
  if (s == "threshold") return Arrival::threshold;
  if (s == "half-max") return Arrival::half_max;
  if (s == "velocity-peak") return Arrival::velocity_peak;
  throw InputError("--arrival", s, "threshold, half-max or velocity-peak");
}
std::string to_string(Arrival a) {
  switch (a) {
    case Arrival::threshold: return "threshold";
    case Arrival::half_max: return "half-max";
    case Arrival::velocity_peak: return "velocity-peak";
  }
  return "?";
}
double ChainResult::speed(Arrival a) const {
  return a == Arrival::threshold ? speed_threshold : a == Arrival::half_max ? speed_half_max : speed_velocity_peak;
}
double ChainResult::time(Arrival a) const {
  return a == Arrival::threshold ? t_threshold : a == Arrival::half_max ? t_half_max : t_velocity_peak;
}

void chain_arrivals(ChainResult& res, const std::vector<double>& t, const std::vector<double>& u,
                    const std::vector<double>& vel, double threshold_displacement) {
  if (t.size() < 3 || u.size() != t.size() || vel.size() != t.size())
    throw Error("chain: the record of the last grain has fewer than 3 samples");
  auto crossing = [&](const std::vector<double>& y, double level, std::size_t from) {
    for (std::size_t k = std::max<std::size_t>(from, 1); k < y.size(); ++k)
      if (y[k] >= level && y[k - 1] < level) return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
    return std::numeric_limits<double>::quiet_NaN();
  };
  res.t_threshold = crossing(u, threshold_displacement, 1);
  // First velocity peak: the first local maximum above 10 % of the largest velocity of the record. (The
  // dispersive tail and the reflection at the free end later give larger velocities than the first peak;
  // the precursor before the first peak grows monotonically.)
  const double vmax = *std::max_element(vel.begin(), vel.end());
  std::size_t kp = 0;
  for (std::size_t k = 1; k + 1 < vel.size(); ++k)
    if (vel[k] >= 0.1 * vmax && vel[k] >= vel[k - 1] && vel[k] > vel[k + 1]) {
      kp = k;
      break;
    }
  if (kp == 0) throw Error("chain: no velocity peak at the last grain within the run");
  {
    // Parabola through the three samples around the peak.
    const double y0 = vel[kp - 1], y1 = vel[kp], y2 = vel[kp + 1], h = t[kp] - t[kp - 1];
    const double den = y0 - 2.0 * y1 + y2;
    res.t_velocity_peak = t[kp] + (den != 0.0 ? 0.5 * h * (y0 - y2) / den : 0.0);
    const double vpeak = y1 - 0.125 * (y0 - y2) * (den != 0.0 ? (y0 - y2) / den : 0.0);
    res.t_half_max = crossing(vel, 0.5 * vpeak, 1);
  }
  res.speed_threshold = res.distance / res.t_threshold;
  res.speed_half_max = res.distance / res.t_half_max;
  res.speed_velocity_peak = res.distance / res.t_velocity_peak;
  if (!std::isfinite(res.speed_threshold))
    throw Error("chain: the last grain never moved beyond the threshold; lower --threshold");
}

ChainResult simulate_chain(const ChainSetup& s) {
  if (s.grains < 3 || s.grains > 100000) throw InputError("--grains", std::to_string(s.grains), "3 .. 100000");
  require_in_range("--amplitude", s.amplitude, 0.0, 5.0, "delta0");
  require_in_range("--threshold", s.threshold, 0.0, 1.0);
  const auto pair = contact::pair_properties(s.material, s.radius, contact::Geometry::sphere_sphere,
                                             s.model.pair_options);
  const double d0 = pair.jkr.delta0, r = s.radius, spacing = 2.0 * r - d0;
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k < s.grains; ++k) x.emplace_back(k * spacing, 0, 0);
  auto agg = grains(x, r, s.material.name);
  for (int k = 0; k + 1 < s.grains; ++k) agg.contacts.emplace_back(k, k + 1);
  agg.position[0].x() += s.amplitude * d0;  // displaced towards the chain (compression)
  EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  System sys(agg, {s.material}, opt);
  sys.refresh_forces();
  ChainResult res;
  res.distance = (s.grains - 1) * spacing;
  const double m = contact::sphere_mass(r, s.material.density);
  res.analytic = contact::chain_sound_speed(s.grains, r, d0, pair.jkr.k_n, m);
  res.analytic_infinite = contact::chain_sound_speed(0, r, d0, pair.jkr.k_n, m);
  const int last = s.grains - 1;
  const double x_last0 = sys.positions()[last].x();
  const double t_end = 2.5 * res.distance / res.analytic;
  std::vector<double> t{0.0}, u{0.0}, vel{0.0};
  while (sys.time() < t_end) {
    sys.step();
    t.push_back(sys.time());
    u.push_back(sys.positions()[last].x() - x_last0);
    vel.push_back(sys.velocities()[last].x());
  }
  chain_arrivals(res, t, u, vel, s.threshold * s.amplitude * d0);
  return res;
}

// ------------------------------------------------------------------------------------------- vibration
double VibrateResult::energy_left(double p) const {
  const double tt = p * period;
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k] >= tt) {
      const double f = (tt - t[k - 1]) / (t[k] - t[k - 1]);
      return (total[k - 1] + f * (total[k] - total[k - 1])) / E0;
    }
  return std::numeric_limits<double>::quiet_NaN();
}

VibrateResult simulate_vibration(const VibrateSetup& s) {
  require_in_range("--amplitude", s.amplitude, -1.5, 5.0, "delta0");
  require_in_range("--periods", s.periods, 0.0, 1e6);
  if (s.samples_per_period < 1 || s.samples_per_period > 1000)
    throw InputError("samples per period", std::to_string(s.samples_per_period), "1 .. 1000");
  const auto pair = contact::pair_properties(s.material, s.radius, contact::Geometry::sphere_sphere,
                                             s.model.pair_options);
  const double r = s.radius, d0 = pair.jkr.delta0;
  auto agg = grains({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.0 * r - d0 * (1.0 + s.amplitude), 0, 0)}, r,
                    s.material.name);
  agg.contacts.emplace_back(0, 1);
  EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  System sys(agg, {s.material}, opt);
  sys.refresh_forces();
  VibrateResult res;
  res.period = pair.period;
  const double U0 = pair.jkr.energy(d0);
  auto sample = [&] {
    const auto E = sys.energies();
    res.t.push_back(sys.time());
    res.kinetic.push_back(E.kinetic());
    res.potential.push_back(E.elastic() - U0);
    res.total.push_back(E.kinetic() + E.elastic() - U0);
    res.dissipated.push_back(E.dissipated.total());
  };
  sample();
  res.E0 = res.total[0];
  const double t_end = s.periods * res.period, dt_sample = res.period / s.samples_per_period;
  double next = dt_sample;
  while (sys.time() < t_end) {
    sys.step();
    if (sys.time() >= next) {
      sample();
      next += dt_sample;
    }
    if (!sys.contacts().size()) throw Error("vibrate: the contact broke; lower --amplitude");
  }
  for (std::size_t k = 0; k < res.t.size(); ++k)
    res.max_rel_drift = std::max(res.max_rel_drift, std::abs(res.total[k] + res.dissipated[k] - res.E0) / res.E0);
  return res;
}

}  // namespace dustcake::nbody
