#include "dustcake/experiments/vibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

double VibrateResult::energy_left(double p) const {
  const double tt = p * period;
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k] >= tt) {
      const double f = (tt - t[k - 1]) / (t[k] - t[k - 1]);
      return (total[k - 1] + f * (total[k] - total[k - 1])) / E0;
    }
  return std::numeric_limits<double>::quiet_NaN();
}

VibratePlan plan_vibration(const VibrateSetup& s) {
  require_in_range("--radius", s.radius, 0.0, 1e-2, "m");
  require_in_range("--amplitude", s.amplitude, -1.5, 5.0, "delta0");
  require_in_range("--periods", s.periods, 0.0, 1e6);
  if (s.samples_per_period < 1 || s.samples_per_period > 1000)
    throw InputError("samples per period", std::to_string(s.samples_per_period), "1 .. 1000");
  VibratePlan p;
  p.pair = contact::pair_properties(s.material, s.radius, contact::Geometry::sphere_sphere, s.model.pair_options);
  const double r = s.radius, d0 = p.pair.jkr.delta0;
  p.grains = equal_grains({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.0 * r - d0 * (1.0 + s.amplitude), 0, 0)}, r,
                          s.material.name);
  p.grains.contacts.emplace_back(0, 1);
  p.materials = {s.material};
  p.model = s.model;
  p.dt_fraction = s.dt_fraction;
  p.duration = s.periods * p.pair.period;
  p.sample_interval = p.pair.period / s.samples_per_period;
  return p;
}

VibrateResult finish_vibration(const VibratePlan& p, const PairRecord& rec) {
  const std::size_t n = rec.t.size();
  if (n < 1 || rec.overlap.size() != n || rec.speed.size() != n || (!rec.dissipated.empty() && rec.dissipated.size() != n))
    throw Error("vibrate: the record of the pair is empty or of inconsistent length");
  // Energies from the normal model's own U(delta) (the one the engine integrates) and the reduced mass.
  nbody::ContactModel model(p.model);
  const int pt = model.add_pair_type(p.pair);
  const auto& normal = model.normal();
  const double U0 = normal.energy(pt, p.pair.jkr.delta0), rupture = normal.rupture_overlap(pt);
  VibrateResult res;
  res.period = p.pair.period;
  const bool booked = !rec.dissipated.empty();
  auto sample = [&](std::size_t k) {
    if (rec.overlap[k] < rupture) throw Error("vibrate: the contact broke; lower --amplitude");
    const double K = 0.5 * p.pair.mu * rec.speed[k] * rec.speed[k];
    const double U = normal.energy(pt, rec.overlap[k]) - U0;
    res.t.push_back(rec.t[k]);
    res.kinetic.push_back(K);
    res.potential.push_back(U);
    res.total.push_back(K + U);
    res.dissipated.push_back(booked ? rec.dissipated[k] : std::numeric_limits<double>::quiet_NaN());
  };
  sample(0);
  res.E0 = res.total[0];
  double next = p.sample_interval;
  for (std::size_t k = 1; k < n; ++k) {
    if (rec.overlap[k] < rupture) throw Error("vibrate: the contact broke; lower --amplitude");
    if (rec.t[k] >= next) {
      sample(k);
      next += p.sample_interval;
    }
  }
  res.max_rel_drift = booked ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  if (booked)
    for (std::size_t k = 0; k < res.t.size(); ++k)
      res.max_rel_drift = std::max(res.max_rel_drift, std::abs(res.total[k] + res.dissipated[k] - res.E0) / res.E0);
  return res;
}

PairRecord simulate_pair(const VibratePlan& p) {
  const auto system = make_system(p.grains, p.materials, p.model, p.dt_fraction);
  nbody::System& sys = *system;
  PairRecord rec;
  const double rs = p.grains.radius[0] + p.grains.radius[1];
  auto record = [&] {
    const Eigen::Vector3d d = sys.positions()[1] - sys.positions()[0];
    rec.t.push_back(sys.time());
    rec.overlap.push_back(rs - d.norm());
    rec.speed.push_back((sys.velocities()[1] - sys.velocities()[0]).dot(d.normalized()));
    rec.dissipated.push_back(sys.energies().dissipated.total());
  };
  record();
  while (sys.time() < p.duration) {
    sys.step();
    record();
    if (sys.contacts().empty()) break;  // broken: finish_vibration says so
  }
  return rec;
}

VibrateResult simulate_vibration(const VibrateSetup& s) {
  EmbeddedEngine engine;
  return vibration(engine, s, "");
}

VibrateResult vibration(Engine& engine, const VibrateSetup& s, const std::string& run) {
  const VibratePlan p = plan_vibration(s);
  return finish_vibration(p, engine.vibrate(p, run));
}

}  // namespace dustcake::experiments
