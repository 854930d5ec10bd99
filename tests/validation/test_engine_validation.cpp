// Long validation runs of the N-body engine (`ctest -L validation`, or ./build/tests/dustcake_validation
// -tc='engine*'). The figures they print are the ones in docs/validation.md.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using namespace dustcake::experiments;

namespace {
const double r0 = 0.6e-6;
Material calibrated_silica() {
  Material m = find_material("silica-pd08");
  const auto pf = contact::pair_properties(m, r0, contact::Geometry::sphere_flat);
  m.asperity_epsilon = contact::calibrate_asperity_epsilon(1.2, pf.mu, pf.jkr, contact::StickingEnergy::hysteresis_cycle,
                                                           contact::HertzPrefactor::hertz);
  return m;
}
}  // namespace

TEST_CASE("engine validation: undamped vibrating pair conserves energy over 1e4 periods") {
  VibrateSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  s.amplitude = 0.5;
  s.periods = 1e4;
  s.samples_per_period = 4;
  const auto r = simulate_vibration(s);
  // Deviation in the first and in the last 100 periods: bounded and not growing (no secular drift).
  double first = 0, last = 0;
  const std::size_t n = r.t.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double dev = std::abs(r.total[k] - r.E0) / r.E0;
    if (r.t[k] <= 100 * r.period) first = std::max(first, dev);
    if (r.t[k] >= (s.periods - 100) * r.period) last = std::max(last, dev);
  }
  MESSAGE("1e4 periods at dt = T/50: max |E - E0|/E0 = " << r.max_rel_drift << " (first 100 T: " << first
                                                         << ", last 100 T: " << last << ")");
  CHECK(r.max_rel_drift < 5e-3);
  CHECK(last < 1.2 * first);
}

TEST_CASE("engine validation: v_crit converges with dt and does not depend on the step phase") {
  std::ostringstream table;
  table << "target  events      dt      v_crit min..max over 5 phases [m/s]   max |err| vs closed form\n";
  for (auto target : {Target::sphere, Target::flat}) {
    CollideSetup s;
    s.material = find_material("silica-pd08");
    s.radius = r0;
    s.target = target;
    const double ref = predicted_critical_velocity(s);
    for (bool resolve : {true, false}) {
      s.resolve_events = resolve;
      for (double f : {20.0, 50.0, 100.0, 200.0, 1000.0}) {
        s.dt_fraction = 1.0 / f;
        double lo = 1e9, hi = 0;
        for (double ph : {0.05, 0.3, 0.55, 0.8, 0.95}) {
          s.phase = ph;
          const double v = find_critical_velocity(s, 0.1, 0.2, 1e-4).v_crit;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        const double err = std::max(std::abs(lo / ref - 1), std::abs(hi / ref - 1));
        char line[200];
        std::snprintf(line, sizeof line, "%-7s %-11s T/%-5g %.5f .. %.5f                      %.2e\n",
                      target == Target::sphere ? "sphere" : "flat", resolve ? "resolved" : "unresolved", f, lo, hi,
                      err);
        table << line;
        if (resolve && f >= 50) CHECK(err < 1e-3);
        if (resolve && f == 20) CHECK(err < 1e-2);
        if (!resolve && f == 50) CHECK(err > 2e-2);  // the unresolved scheme needs ~T/1000
      }
    }
  }
  MESSAGE(table.str());
}

TEST_CASE("engine validation: calibrated asperities give 1.2 m/s at 0.6 um and predict 0.25 um, damping") {
  CollideSetup s;
  s.material = calibrated_silica();
  s.target = Target::flat;
  s.model[nbody::Kind::asperity] = "pd08";
  std::ostringstream out;
  for (double r : {0.6e-6, 0.25e-6}) {
    s.radius = r;
    for (const char* d : {"none", "pd08"}) {
      s.model[nbody::Kind::damping] = d;
      const auto vc = find_critical_velocity(s, 0.8, 3.0, 1e-4);
      const double pred = predicted_critical_velocity(s);
      out << "r0 = " << r << " m, damping " << d << ": v_crit = " << vc.v_crit << " m/s (closed form " << pred << ")\n";
      CHECK_REL(vc.v_crit, pred, std::string(d) == "none" ? 1e-3 : 2e-3);
    }
  }
  CHECK_REL(predicted_critical_velocity(s), 2.489, 2e-4);  // physics.md: 2.489 m/s at 0.25 um
  // Without asperities the weak damping does shift v_crit (it acts on the whole rebound energy).
  s.radius = r0;
  s.model[nbody::Kind::asperity] = "none";
  s.model[nbody::Kind::damping] = "pd08";
  const auto vd = find_critical_velocity(s, 0.1, 0.3, 1e-4);
  out << "no asperities, pd08 damping: v_crit = " << vd.v_crit << " m/s vs " << predicted_critical_velocity(s)
      << " undamped closed form\n";
  CHECK(vd.v_crit > 1.01 * predicted_critical_velocity(s));
  MESSAGE(out.str());
}

TEST_CASE("engine validation: chain arrival criteria and amplitude trend") {
  ChainSetup c;
  c.material = find_material("silica-pd08");
  c.radius = r0;
  std::ostringstream out;
  double prev = 0;
  for (double A : {0.1, 0.5, 1.0, 2.0, 4.0}) {
    c.amplitude = A;
    const auto r = simulate_chain(c);
    out << "A = " << A << " delta0: velocity-peak " << r.t_velocity_peak << " s " << r.speed_velocity_peak
        << " m/s; half-max " << r.speed_half_max << " m/s; threshold(1%) " << r.speed_threshold << " m/s\n";
    CHECK(r.speed_velocity_peak >= prev * 0.999);
    prev = r.speed_velocity_peak;
    if (A <= 0.5) CHECK_REL(r.t_velocity_peak, 1.16e-7, 0.01);  // PD08's simulated travel time
  }
  MESSAGE(out.str());
}
