#include "dustcake/experiments/chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

namespace {
constexpr std::array<Keyword<Arrival>, 3> kArrivals{
    {{Arrival::threshold, "threshold"}, {Arrival::half_max, "half-max"}, {Arrival::velocity_peak, "velocity-peak"}}};
}  // namespace

Arrival parse_arrival(const std::string& s) { return parse_keyword(kArrivals, s, "--arrival"); }
std::string to_string(Arrival a) { return std::string(keyword_of(kArrivals, a)); }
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

ChainPlan plan_chain(const ChainSetup& s) {
  if (s.grains < 3 || s.grains > 100000) throw InputError("--grains", std::to_string(s.grains), "3 .. 100000");
  require_in_range("--radius", s.radius, 0.0, 1e-2, "m");
  require_in_range("--amplitude", s.amplitude, 0.0, 5.0, "delta0");
  require_in_range("--threshold", s.threshold, 0.0, 1.0);
  const auto pair = contact::pair_properties(s.material, s.radius, contact::Geometry::sphere_sphere,
                                             s.model.pair_options);
  const double d0 = pair.jkr.delta0, r = s.radius, spacing = 2.0 * r - d0;
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k < s.grains; ++k) x.emplace_back(k * spacing, 0, 0);
  ChainPlan plan;
  ReleasePlan& rp = plan.release;
  rp.grains = equal_grains(x, r, s.material.name);
  for (int k = 0; k + 1 < s.grains; ++k) rp.grains.contacts.emplace_back(k, k + 1);
  rp.grains.position[0].x() += s.amplitude * d0;  // displaced towards the chain (compression)
  rp.materials = {s.material};
  rp.model = s.model;
  rp.dt_fraction = s.dt_fraction;
  rp.record = s.grains - 1;
  ChainResult& res = plan.result;
  res.distance = (s.grains - 1) * spacing;
  const double m = contact::sphere_mass(r, s.material.density);
  res.analytic = contact::chain_sound_speed(s.grains, r, d0, pair.jkr.k_n, m);
  res.analytic_infinite = contact::chain_sound_speed(0, r, d0, pair.jkr.k_n, m);
  rp.duration = 2.5 * res.distance / res.analytic;
  plan.threshold_displacement = s.threshold * s.amplitude * d0;
  return plan;
}

ChainResult finish_chain(const ChainPlan& plan, const ReleaseRecord& rec) {
  ChainResult res = plan.result;
  chain_arrivals(res, rec.t, rec.u, rec.vel, plan.threshold_displacement);
  return res;
}

ReleaseRecord simulate_release(const ReleasePlan& p) {
  const auto system = make_system(p.grains, p.materials, p.model, p.dt_fraction);
  nbody::System& sys = *system;
  const auto k = static_cast<std::size_t>(p.record);
  const double x0 = sys.positions()[k].x();
  ReleaseRecord rec;
  rec.t = {0.0};
  rec.u = {0.0};
  rec.vel = {0.0};
  while (sys.time() < p.duration) {
    sys.step();
    rec.t.push_back(sys.time());
    rec.u.push_back(sys.positions()[k].x() - x0);
    rec.vel.push_back(sys.velocities()[k].x());
  }
  return rec;
}

ChainResult simulate_chain(const ChainSetup& s) {
  EmbeddedEngine engine;
  return chain(engine, s, "");
}

ChainResult chain(Engine& engine, const ChainSetup& s, const std::string& run) {
  const ChainPlan plan = plan_chain(s);
  return finish_chain(plan, engine.release(plan.release, run));
}

}  // namespace dustcake::experiments
