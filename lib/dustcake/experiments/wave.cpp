#include "dustcake/experiments/wave.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

namespace {
constexpr std::array<Keyword<Response>, 2> kResponses{
    {{Response::displacement, "displacement"}, {Response::velocity, "velocity"}}};
}  // namespace

Response parse_response(const std::string& s) { return parse_keyword(kResponses, s, "--criterion"); }
std::string to_string(Response r) { return std::string(keyword_of(kResponses, r)); }

WaveSetup::WaveSetup() { nbody::apply_preset("default", model); }

WavePlan plan_wave(const aggregate::Aggregate& agg, const WaveSetup& s) {
  require_in_range("--force", s.force, 0.0, 1.0, "N", s.paired_control);  // 0 = the control itself
  require_in_range("--push-depth", s.push_depth, 0.0, 1e-3, "m", true);
  require_in_range("--threshold", s.threshold, 0.0, 1.0, s.criterion == Response::displacement ? "m" : "m/s", true);
  require_in_range("--duration", s.duration, 0.0, 1.0, "s", true);
  require_in_range("--far-fraction", s.far_fraction, 0.0, 1.0, "", false, true);
  require_in_range("--rolling-multiplier", s.rolling_multiplier, 0.0, 1e6, "");
  const double dn = s.direction.norm();
  if (!(dn > 0.0)) throw InputError("--direction", "(zero)", "a non-zero vector");
  WavePlan plan;
  const Eigen::Vector3d dir = s.direction / dn;
  plan.direction = dir;
  const std::size_t n = agg.size();
  if (n < 2) throw InputError("aggregate", std::to_string(n) + " grains", ">= 2 grains");
  // Periodic directions are allowed across the push (a laterally periodic slab); along it the wave needs a rear
  // face to push and a far end (open_slab() opens a periodic snapshot along one axis).
  for (int d = 0; d < 3; ++d)
    if (agg.periodic[static_cast<std::size_t>(d)] && dir[d] != 0.0)
      throw InputError("aggregate", std::string("periodic along ") + "xyz"[d] + ", a component of --direction",
                       "open along the push direction (push from one side; open_slab / measure_sound_speed open a "
                       "periodic snapshot along one axis)");
  double r0 = 0;
  for (double r : agg.radius) r0 += r;
  r0 /= static_cast<double>(n);
  const double depth = s.push_depth > 0 ? s.push_depth : r0;
  std::vector<int> ncont(n, 0);
  for (const auto& [i, j] : agg.contacts) {
    ++ncont[static_cast<std::size_t>(i)];
    ++ncont[static_cast<std::size_t>(j)];
  }
  double rear = 1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (ncont[i] > 0) rear = std::min(rear, agg.position[i].dot(dir));
  for (const auto& name : agg.materials) {
    Material m = find_material(name);
    m.rolling_multiplier *= s.rolling_multiplier;
    plan.materials.push_back(m);
  }
  WaveResult& res = plan.result;
  res.monomer_radius = r0;
  for (std::size_t i = 0; i < n; ++i)
    if (ncont[i] > 0 && agg.position[i].dot(dir) - rear <= depth) plan.pushed.push_back(static_cast<int>(i));
  res.pushed = static_cast<int>(plan.pushed.size());
  std::vector<char> is_pushed(n, 0);
  for (int i : plan.pushed) is_pushed[static_cast<std::size_t>(i)] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (ncont[i] == 0) {
      ++res.isolated;
      continue;
    }
    if (is_pushed[i]) continue;
    WaveGrain g;
    g.index = static_cast<int>(i);
    g.distance = agg.position[i].dot(dir) - rear;
    res.grains.push_back(g);
    res.length = std::max(res.length, g.distance);
  }
  if (res.grains.empty()) throw InputError("aggregate", "no grain beyond the pushed layer", "an aggregate thicker than --push-depth");
  res.threshold = s.threshold > 0 ? s.threshold : (s.criterion == Response::displacement ? 1e-10 : 1e-3);
  // Default: until every grain responded, at most L / (1 m/s) (slower signals are not sound).
  plan.t_max = s.duration > 0 ? s.duration : res.length / 1.0;
  plan.paired_control = s.paired_control;
  return plan;
}

WaveResult simulate_push(const aggregate::Aggregate& agg, const WavePlan& plan, const WaveSetup& s) {
  const Eigen::Vector3d dir = plan.direction;
  const std::size_t n = agg.size();
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  nbody::System sys(agg, plan.materials, opt);
  // The paired control: the same grains without the push, stepped alongside (the engine is deterministic, so
  // without a push the two copies stay bitwise equal and the difference is exactly zero).
  std::unique_ptr<nbody::System> ctrl;
  if (plan.paired_control) ctrl = std::make_unique<nbody::System>(agg, plan.materials, opt);
  WaveResult res = plan.result;
  for (int i : plan.pushed) sys.set_external_force(i, dir * (s.force / static_cast<double>(plan.pushed.size())));
  sys.refresh_forces();
  if (ctrl) ctrl->refresh_forces();
  const double t_max = plan.t_max;
  std::vector<double> x0(n);
  for (std::size_t i = 0; i < n; ++i) x0[i] = sys.positions()[i].dot(dir);
  std::vector<double> prev(res.grains.size(), 0.0);
  int waiting = static_cast<int>(res.grains.size());
  // The bin rule: per bin the grains still needed for its lower median.
  std::vector<int> need;
  int bins_waiting = 0;
  if (!plan.bin_of.empty()) {
    if (plan.bin_of.size() != res.grains.size()) throw DomainError("wave plan: bin_of does not match the watched grains");
    for (int b : plan.bin_of) {
      if (b < 0) throw DomainError("wave plan: negative depth bin");
      if (static_cast<std::size_t>(b) >= need.size()) need.resize(static_cast<std::size_t>(b) + 1, 0);
      ++need[static_cast<std::size_t>(b)];
    }
    for (int& k : need) {
      k = (k + 1) / 2;
      if (k > 0) ++bins_waiting;
    }
  }
  auto going = [&] {
    if (s.duration > 0) return true;
    return plan.bin_of.empty() ? waiting > 0 : bins_waiting > 0;
  };
  while (sys.time() < t_max && going()) {
    const double t_old = sys.time();
    sys.step();
    if (ctrl) ctrl->step();
    ++res.steps;
    const double t = sys.time();
    for (std::size_t k = 0; k < res.grains.size(); ++k) {
      auto& g = res.grains[k];
      if (g.time >= 0) continue;
      const auto i = static_cast<std::size_t>(g.index);
      double y = s.criterion == Response::displacement ? sys.positions()[i].dot(dir) - x0[i] : sys.velocities()[i].dot(dir);
      if (ctrl) y -= s.criterion == Response::displacement ? ctrl->positions()[i].dot(dir) - x0[i] : ctrl->velocities()[i].dot(dir);
      if (y >= res.threshold) {
        // Linear interpolation inside the step.
        const double f = (res.threshold - prev[k]) / (y - prev[k]);
        g.time = t_old + std::clamp(f, 0.0, 1.0) * (t - t_old);
        g.speed = g.distance / g.time;
        --waiting;
        if (!plan.bin_of.empty()) {
          int& left = need[static_cast<std::size_t>(plan.bin_of[k])];
          if (left > 0 && --left == 0) --bins_waiting;
        }
      }
      prev[k] = y;
    }
  }
  res.simulated_time = sys.time();
  res.dt = sys.dt();
  return res;
}

WaveResult simulate_wave(const aggregate::Aggregate& agg, const WaveSetup& s) {
  EmbeddedEngine engine;
  return wave(engine, agg, s, "");
}

WaveResult wave(Engine& engine, const aggregate::Aggregate& agg, const WaveSetup& s, const std::string& run) {
  const WavePlan plan = plan_wave(agg, s);
  WaveResult res = engine.push(agg, plan, s, run);
  finish_wave(res, s);
  return res;
}

void finish_wave(WaveResult& res, const WaveSetup& s) {
  const double r0 = res.monomer_radius;
  // Statistics.
  const double far = (1.0 - s.far_fraction) * res.length;
  double sum = 0, st = 0, stt = 0, sd = 0, std_ = 0;
  int nf = 0, nr = 0;
  res.far_max_time = 0;
  for (const auto& g : res.grains) {
    if (g.time < 0) continue;
    ++nr;
    st += g.time;
    stt += g.time * g.time;
    sd += g.distance;
    std_ += g.time * g.distance;
    if (g.distance >= far) {
      sum += g.speed;
      ++nf;
      res.far_max_time = std::max(res.far_max_time, g.time);
    }
  }
  res.responded = nr;
  res.far_mean_speed = nf ? sum / nf : 0.0;
  if (nr >= 2) {
    const double den = nr * stt - st * st;
    res.front_speed = den > 0 ? (nr * std_ - st * sd) / den : 0.0;
  }
  const double bin = s.bin > 0 ? s.bin : 2.0 * r0;
  const int nb = static_cast<int>(std::floor(res.length / bin)) + 1;
  res.profile.assign(static_cast<std::size_t>(nb), WaveBin{});
  for (int b = 0; b < nb; ++b) res.profile[static_cast<std::size_t>(b)].distance = (b + 0.5) * bin;
  for (const auto& g : res.grains) {
    if (g.time < 0) continue;
    auto& B = res.profile[static_cast<std::size_t>(std::min(nb - 1, static_cast<int>(g.distance / bin)))];
    B.mean_speed += g.speed;
    B.mean_time += g.time;
    ++B.grains;
  }
  for (auto& B : res.profile)
    if (B.grains) {
      B.mean_speed /= B.grains;
      B.mean_time /= B.grains;
    }
}

aggregate::Aggregate open_slab(const aggregate::Aggregate& a, int axis) {
  if (axis < 0 || axis > 2) throw InputError("slab axis", std::to_string(axis), "0, 1 or 2 (x, y, z)");
  const auto ax = static_cast<std::size_t>(axis);
  if (!a.periodic[ax]) throw InputError("aggregate", std::string("open along ") + "xyz"[axis], "periodic along the slab axis");
  aggregate::Aggregate b = a;
  const double L = a.box_hi[axis] - a.box_lo[axis];
  b.periodic[ax] = false;
  b.contacts.clear();
  b.contact_n1.clear();
  b.contact_n2.clear();
  b.contact_twist.clear();
  const bool ptr = a.contact_n1.size() == a.contacts.size() && a.contact_n2.size() == a.contacts.size();
  const bool tw = a.contact_twist.size() == a.contacts.size();
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto [i, j] = a.contacts[k];
    const double dz = a.position[static_cast<std::size_t>(j)][axis] - a.position[static_cast<std::size_t>(i)][axis];
    if (std::abs(dz) > 0.5 * L) continue;  // the minimum image crosses the boundary: cut
    b.contacts.push_back(a.contacts[k]);
    if (ptr) {
      b.contact_n1.push_back(a.contact_n1[k]);
      b.contact_n2.push_back(a.contact_n2[k]);
    }
    if (tw) b.contact_twist.push_back(a.contact_twist[k]);
  }
  b.set_provenance("opened_along", std::string(1, "xyz"[axis]));
  return b;
}

WaveResult measure_sound_speed(const aggregate::Aggregate& periodic_snapshot, double force, const WaveSetup& base) {
  EmbeddedEngine engine;
  return measure_sound_speed(engine, periodic_snapshot, force, base, "");
}

WaveResult measure_sound_speed(Engine& engine, const aggregate::Aggregate& periodic_snapshot, double force,
                               const WaveSetup& base, const std::string& run) {
  WaveSetup s = base;
  s.force = force;
  s.direction = Eigen::Vector3d::UnitZ();
  return wave(engine, open_slab(periodic_snapshot, 2), s, run);
}

// ----------------------------------------------------------------------------------- the controlled pulse speed
PulseSetup::PulseSetup() { wave.paired_control = true; }

namespace {
double mean_radius(const aggregate::Aggregate& a) {
  double r0 = 0;
  for (double r : a.radius) r0 += r;
  return r0 / static_cast<double>(a.size());
}
}  // namespace

PulseResult finish_pulse(WaveResult w, const PulseSetup& s, double bin) {
  PulseResult r;
  r.force = s.wave.force;
  int nb = 0;
  for (const auto& g : w.grains) nb = std::max(nb, static_cast<int>(g.distance / bin) + 1);
  std::vector<std::vector<double>> times(static_cast<std::size_t>(nb));
  r.bins.assign(static_cast<std::size_t>(nb), PulseBin{});
  for (const auto& g : w.grains) {
    const auto b = static_cast<std::size_t>(g.distance / bin);
    r.bins[b].distance += g.distance;
    ++r.bins[b].grains;
    if (g.time >= 0) {
      ++r.bins[b].arrived;
      times[b].push_back(g.time);
    }
  }
  std::vector<double> d, t;
  for (std::size_t b = 0; b < r.bins.size(); ++b) {
    auto& B = r.bins[b];
    if (B.grains == 0) continue;
    B.distance /= B.grains;
    const auto k = static_cast<std::size_t>((B.grains + 1) / 2);  // the lower median of all the bin's grains
    if (times[b].size() < k) continue;
    std::sort(times[b].begin(), times[b].end());
    B.time = times[b][k - 1];
    // The last bin is the far free face: the reflection doubles the displacement there, so it crosses the threshold
    // early; it is reported but not fitted.
    B.fitted = b + 1 < r.bins.size();
    if (!B.fitted) continue;
    d.push_back(B.distance);
    t.push_back(B.time);
  }
  r.bins_arrived = static_cast<int>(d.size());
  finish_wave(w, s.wave);
  r.wave = std::move(w);
  if (r.bins_arrived < std::max(2, s.min_bins)) {
    r.note = "the pushed signal reached the median of only " + std::to_string(r.bins_arrived) + " of " +
             std::to_string(r.bins.size()) + " depth bins (needs " + std::to_string(std::max(2, s.min_bins)) + ")";
    return r;
  }
  // t = d / c + b, robustly: a bin reached late through a poorly connected corner (a slow path by rolling, e.g.
  // near the cut far face) must not set the speed. Theil-Sen (median of the pairwise slopes, median intercept),
  // then the bins within 3 robust sigma (1.4826 MAD of the residuals) of it are fitted by least squares, which
  // gives the speed and its regression error; the others are reported as outliers.
  std::vector<double> slopes;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j)
      if (d[j] != d[i]) slopes.push_back((t[j] - t[i]) / (d[j] - d[i]));
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  const double ts = median(slopes);
  std::vector<double> res;
  for (std::size_t i = 0; i < d.size(); ++i) res.push_back(t[i] - ts * d[i]);
  const double b_ts = median(res);
  std::vector<double> dev;
  for (double x : res) dev.push_back(std::abs(x - b_ts));
  const double cut = 3.0 * 1.4826 * median(dev);
  std::vector<double> di, ti;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (!(cut > 0) || std::abs(res[i] - b_ts) <= cut) {
      di.push_back(d[i]);
      ti.push_back(t[i]);
    }
  r.outliers = static_cast<int>(d.size() - di.size());
  {
    std::size_t k = 0;  // mark the outlier bins as not fitted
    for (auto& B : r.bins) {
      if (!B.fitted) continue;
      if (cut > 0 && std::abs(res[k] - b_ts) > cut) B.fitted = false;
      ++k;
    }
  }
  if (static_cast<int>(di.size()) < std::max(2, s.min_bins)) {
    r.note = "fewer than " + std::to_string(std::max(2, s.min_bins)) + " depth bins on one time-of-flight line";
    return r;
  }
  const LineFit f = fit_line(di, ti);
  r.intercept = f.intercept;
  if (!(f.slope > 2.0 * f.slope_sigma) || !(f.slope > 0)) {
    r.note = "no time of flight: arrival time does not grow with depth (slope " + format_number(f.slope) + " +- " +
             format_number(f.slope_sigma) + " s/m)";
    return r;
  }
  r.speed = 1.0 / f.slope;
  r.speed_sigma = f.slope_sigma / (f.slope * f.slope);
  r.measured = true;
  return r;
}

PulseResult measure_pulse(Engine& engine, const aggregate::Aggregate& snap, const PulseSetup& s, const std::string& run) {
  if (!engine.features().paired_control)
    throw InputError("--engine", engine.name(), "the embedded engine for the paired zero-push control of the pulse speed");
  WaveSetup ws = s.wave;
  ws.paired_control = true;
  ws.direction = Eigen::Vector3d::UnitZ();
  const aggregate::Aggregate slab = open_slab(snap, 2);
  WavePlan plan = plan_wave(slab, ws);
  const double bin = s.bin > 0 ? s.bin : 2.0 * mean_radius(slab);
  require_in_range("pulse bin", bin, 0.0, 1e-3, "m");
  for (const auto& g : plan.result.grains) plan.bin_of.push_back(static_cast<int>(g.distance / bin));
  WaveResult w = engine.push(slab, plan, ws, run);
  PulseSetup s2 = s;
  s2.wave = ws;
  return finish_pulse(std::move(w), s2, bin);
}

PulseResult measure_pulse(const aggregate::Aggregate& snap, const PulseSetup& s) {
  EmbeddedEngine engine;
  return measure_pulse(engine, snap, s, "");
}

}  // namespace dustcake::experiments
