#include "dustcake/experiments/relax.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_set>

#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

RelaxationSetup::RelaxationSetup() { nbody::apply_preset("default", model); }

void RelaxationSetup::validate() const {
  if (amplitudes.empty()) throw InputError("relaxation amplitudes", "none", "at least one strain in (0, 0.05]");
  for (double a : amplitudes) require_in_range("relaxation amplitude", a, 0.0, 0.05, "", false, true);
  if (!bulk && !shear) throw InputError("relaxation modes", "none", "bulk and/or shear");
  if (axis < 0 || axis > 2) throw InputError("relaxation axis", std::to_string(axis), "0, 1 or 2 (x, y, z)");
  require_in_range("relaxation rise time", rise_time, 0.0, 1.0, "s", false, true);
  require_in_range("relaxation hold time", hold_time, 0.0, 1.0, "s", false, true);
  require_in_range("relaxation period", period, 0.0, 1.0, "s", true, true);
  if (period > 0 && hold_time < 2 * period)
    throw InputError("relaxation hold time", format_number(hold_time) + " s",
                     ">= 2 periods (" + format_number(2 * period) + " s): the first period is left out of the moduli");
  require_in_range("relaxation settle time", settle_time, 0.0, 1.0, "s", true, true);
  if (samples_per_decade < 1 || samples_per_decade > 1000)
    throw InputError("relaxation samples per decade", std::to_string(samples_per_decade), "1 to 1000");
}

std::vector<long> relaxation_grid(long total, long ramp, int per_decade) {
  if (total < 1) throw InputError("relaxation run", std::to_string(total) + " steps", ">= 1 step");
  std::vector<long> g;
  for (int k = 0;; ++k) {
    const long b = std::lround(std::pow(10.0, static_cast<double>(k) / per_decade));
    if (b >= total) break;
    if (g.empty() || b > g.back()) g.push_back(b);
  }
  if (ramp > 0 && ramp < total) g.push_back(ramp);
  g.push_back(total);
  std::sort(g.begin(), g.end());
  g.erase(std::unique(g.begin(), g.end()), g.end());
  return g;
}

namespace {
nbody::Dissipation minus(const nbody::Dissipation& a, const nbody::Dissipation& b) {
  nbody::Dissipation d;
  d.rolling = a.rolling - b.rolling;
  d.sliding = a.sliding - b.sliding;
  d.twisting = a.twisting - b.twisting;
  d.asperity = a.asperity - b.asperity;
  d.damping = a.damping - b.damping;
  d.onset = a.onset - b.onset;
  d.breaking = a.breaking - b.breaking;
  d.event = a.event - b.event;
  return d;
}

nbody::Dissipation mean(const nbody::Dissipation& a, const nbody::Dissipation& b) {
  nbody::Dissipation d;
  d.rolling = 0.5 * (a.rolling + b.rolling);
  d.sliding = 0.5 * (a.sliding + b.sliding);
  d.twisting = 0.5 * (a.twisting + b.twisting);
  d.asperity = 0.5 * (a.asperity + b.asperity);
  d.damping = 0.5 * (a.damping + b.damping);
  d.onset = 0.5 * (a.onset + b.onset);
  d.breaking = 0.5 * (a.breaking + b.breaking);
  d.event = 0.5 * (a.event + b.event);
  return d;
}

/// The tensile response of the weights n (deform.hpp: -n.sigma / sum |n|).
double response(const Eigen::Vector3d& n, const Eigen::Vector3d& sigma) { return -n.dot(sigma) / n.cwiseAbs().sum(); }

/// The strain measure x of a mode at linear strain e: bulk 3 ln(1 + e) (K = R / x), shear 2 e (G = R / x).
double measure(DeformMode mode, double e) { return mode == DeformMode::isotropic ? 3.0 * std::log1p(e) : 2.0 * e; }
}  // namespace

RelaxationRun relaxation_run(nbody::System& sys, const Eigen::Vector3d& weights,
                             const std::function<double(double)>& history, const std::vector<long>& grid, bool slips,
                             double period, double t_from) {
  RelaxationRun r;
  r.weights = weights;
  const double dt = sys.dt();
  const Eigen::Vector3d Lk0 = sys.periodic_box().length();
  const nbody::Dissipation d0 = sys.energies().dissipated;
  const nbody::EventCounts ev0 = sys.events();
  const auto n = static_cast<long long>(sys.size());
  std::unordered_set<long long> rolled, slid, twisted;
  const double w = period > 0 ? 2.0 * std::numbers::pi / period : 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_e = 0;
  long in_sample = 0;
  // The stress of a step is that of the forces at the strain the step started from (step_scaled rescales the box
  // after the force pass): the sample's strain is the mean of those strains.
  double e_before = 0;
  std::size_t next = 0;
  const long total = grid.empty() ? 0 : grid.back();
  for (long step = 1; step <= total; ++step) {
    const double t = static_cast<double>(step) * dt;
    const double e = history(t);
    Eigen::Vector3d f;
    const Eigen::Vector3d L = sys.periodic_box().length();
    for (int a = 0; a < 3; ++a) f[a] = Lk0[a] * (1.0 + weights[a] * e) / L[a];
    sys.step_scaled(f);
    const Eigen::Vector3d sigma = sys.virial_pressure_and_stress().second;
    sum += sigma;
    sum_e += e_before;
    ++in_sample;
    const double t_before = t - dt;
    if (w > 0 && t_before > t_from - 0.5 * dt) {
      const double sn = std::sin(w * t_before), cs = std::cos(w * t_before);
      r.sin_integral += sigma * (sn * dt);
      r.cos_integral += sigma * (cs * dt);
      r.sin2_integral += sn * sn * dt;
      r.cos2_integral += cs * cs * dt;
      r.window += dt;
    }
    e_before = e;
    if (slips) {
      for (const auto& c : sys.contacts()) {
        if (c.wall()) continue;
        const long long key = static_cast<long long>(std::min(c.i, c.j)) * n + std::max(c.i, c.j);
        if (c.d_roll != 0.0) rolled.insert(key);
        if (c.d_slide != 0.0) slid.insert(key);
        if (c.d_twist != 0.0) twisted.insert(key);
      }
    }
    if (step != grid[next]) continue;
    RelaxationSample x;
    x.time = t;
    x.strain = sum_e / static_cast<double>(in_sample);
    x.stress = sum / static_cast<double>(in_sample);
    x.dissipated = minus(sys.energies().dissipated, d0);
    x.slipped_rolling = static_cast<long>(rolled.size());
    x.slipped_sliding = static_cast<long>(slid.size());
    x.slipped_twisting = static_cast<long>(twisted.size());
    x.contacts = grain_contacts(sys);
    x.onsets = sys.events().onsets - ev0.onsets;
    x.ruptures = sys.events().ruptures - ev0.ruptures;
    r.samples.push_back(x);
    sum.setZero();
    sum_e = 0;
    in_sample = 0;
    ++next;
  }
  r.steps = total;
  return r;
}

RelaxationResult relaxation(const aggregate::Aggregate& snap, const RelaxationSetup& s) {
  s.validate();
  require_periodic_snapshot(snap);
  std::vector<Material> mats;
  for (const auto& name : snap.materials) mats.push_back(find_material(name));
  RelaxationResult R;
  R.setup = s;
  R.grains = static_cast<long>(snap.size());
  auto base = make_system(snap, mats, s.model, s.dt_fraction);
  const double dt = base->dt();
  R.dt = dt;
  const double vol = grain_volume(snap.radius);
  {
    const double P0 = base->virial_pressure();
    const long settle = std::lround(s.settle_time / dt);
    base->run(settle);
    R.steps += settle;
    R.settle_drift = base->virial_pressure() - P0;
  }
  const nbody::SystemState start = base->save_state();
  R.volume = base->periodic_box().volume();
  R.filling_factor = vol / R.volume;
  R.pressure = base->virial_pressure();
  R.coordination = 2.0 * static_cast<double>(grain_contacts(*base)) / static_cast<double>(base->size());
  {
    const int a = s.axis, b = (s.axis + 1) % 3;
    double sk = 0, sg = 0;
    for (const auto& c : base->contacts()) {
      if (c.wall()) continue;
      const auto& jkr = base->pair_of(c).jkr;
      const double k = jkr.stiffness(c.delta);
      const double l = base->radii()[c.i] + base->radii()[c.j] - c.delta;
      const double q = c.n[a] * c.n[a] - c.n[b] * c.n[b];
      sk += k * l * l;
      sg += k * l * l * q * q;
    }
    R.affine_bulk = sk / (9.0 * R.volume);
    R.affine_shear = sg / (4.0 * R.volume);
  }
  base.reset();

  const bool osc = s.period > 0;
  const double run_time = osc ? std::floor(s.hold_time / s.period * (1 + 1e-9)) * s.period : s.rise_time + s.hold_time;
  const long total = std::max(1L, std::lround(run_time / dt));
  const long ramp = osc ? 0 : std::max(1L, std::lround(s.rise_time / dt));
  const std::vector<long> grid = relaxation_grid(total, ramp, s.samples_per_decade);
  const double t_ramp = static_cast<double>(ramp) * dt;
  auto one = [&](const std::string& name, const Eigen::Vector3d& weights, double amp) {
    auto sys = make_system(snap, mats, s.model, s.dt_fraction);
    sys->restore_state(start);
    const std::function<double(double)> h = osc ? std::function<double(double)>([&](double t) {
      return amp * std::sin(2.0 * std::numbers::pi * t / s.period);
    })
                                                : std::function<double(double)>([&](double t) {
                                                    return amp * std::min(t / t_ramp, 1.0);
                                                  });
    RelaxationRun r = relaxation_run(*sys, weights, h, grid, s.slips, s.period, osc ? s.period : 0.0);
    r.name = name;
    r.amplitude = amp;
    R.steps += r.steps;
    return r;
  };
  Eigen::Vector3d shear_w = Eigen::Vector3d::Zero();
  shear_w[s.axis] = 1.0;
  shear_w[(s.axis + 1) % 3] = -1.0;
  std::vector<std::pair<DeformMode, Eigen::Vector3d>> modes;
  if (s.bulk) modes.emplace_back(DeformMode::isotropic, Eigen::Vector3d::Ones());
  if (s.shear) modes.emplace_back(DeformMode::pure_shear, shear_w);
  R.control = one("control", Eigen::Vector3d::Ones(), 0.0);
  for (const auto& [mode, wts] : modes) {
    const std::string tag = mode == DeformMode::isotropic ? "bulk" : "shear";
    for (double a : s.amplitudes) {
      RelaxationRun p = one(tag + "+", wts, a), m = one(tag + "-", wts, -a);
      RelaxationCurve c;
      c.mode = mode;
      c.amplitude = a;
      const double x = measure(mode, a);
      const std::size_t nsamp = std::min({p.samples.size(), m.samples.size(), R.control.samples.size()});
      constexpr std::size_t none = static_cast<std::size_t>(-1);
      std::size_t first_hold = none;
      for (std::size_t k = 0; k < nsamp; ++k) {
        const auto &P = p.samples[k], &M = m.samples[k], &C = R.control.samples[k];
        const double S0 = response(wts, C.stress);
        const double Sp = response(wts, P.stress) - S0, Sm = response(wts, M.stress) - S0;
        // During the ramp the strain measure of the sample's mean strain; held, the step's.
        const double xp = measure(mode, P.strain), xm = measure(mode, M.strain);
        if (xp == xm) continue;  // the first step's forces: no strain yet
        c.time.push_back(P.time);
        c.modulus.push_back((xp - xm) != 0 ? (Sp - Sm) / (xp - xm) : 0.0);
        c.plus.push_back(xp != 0 ? Sp / xp : 0.0);
        c.excess.push_back(minus(mean(P.dissipated, M.dissipated), C.dissipated));
        c.slips_rolling.push_back(0.5 * static_cast<double>(P.slipped_rolling + M.slipped_rolling) -
                                  static_cast<double>(C.slipped_rolling));
        c.slips_sliding.push_back(0.5 * static_cast<double>(P.slipped_sliding + M.slipped_sliding) -
                                  static_cast<double>(C.slipped_sliding));
        c.slips_twisting.push_back(0.5 * static_cast<double>(P.slipped_twisting + M.slipped_twisting) -
                                   static_cast<double>(C.slipped_twisting));
        if (!osc && first_hold == none && P.time > t_ramp + 0.5 * dt) first_hold = c.time.size() - 1;
      }
      if (osc) {
        const double sin_p = response(wts, p.sin_integral), sin_m = response(wts, m.sin_integral);
        const double cos_p = response(wts, p.cos_integral), cos_m = response(wts, m.cos_integral);
        // R = x (M' sin + M'' cos): the projections on the sampled sin and cos (whole periods: int sin^2 = W / 2).
        c.storage = 0.5 * (sin_p - sin_m) / (x * p.sin2_integral);
        c.loss = 0.5 * (cos_p - cos_m) / (x * p.cos2_integral);
      } else if (first_hold != none) {
        c.instant = c.modulus[first_hold];
        c.final = c.modulus.back();
        const double mid = 0.5 * (c.instant + c.final);
        // A half-way time only where the modulus changed by more than 1 % (else round-off crossings).
        const bool relaxed = std::abs(c.instant - c.final) > 0.01 * std::max(std::abs(c.instant), std::abs(c.final));
        for (std::size_t k = first_hold; relaxed && k < c.modulus.size(); ++k)
          if ((c.instant > c.final && c.modulus[k] < mid) || (c.instant < c.final && c.modulus[k] > mid)) {
            c.half_time = c.time[k] - t_ramp;
            break;
          }
        c.released = 0.5 * (c.instant - c.final) * x * x * R.volume;
      }
      R.curves.push_back(std::move(c));
      R.runs.push_back(std::move(p));
      R.runs.push_back(std::move(m));
    }
  }
  return R;
}

}  // namespace dustcake::experiments
