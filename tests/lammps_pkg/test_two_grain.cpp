// pair_style dustcake (LAMMPS with the DUSTCAKE package, build/lammps/lmp) against the embedded engine on two
// grains, step by step at the same time step: the JKR force curve with snap-in and rupture at -delta_c,
// breaking a free pair, the critical sticking velocity with and without asperities, E_roll per quarter turn,
// the sliding and twisting thresholds, an oblique collision with spin that exercises every sub-model.
// Agreement required: 1e-10 of each quantity's scale (docs/lammps.md, "The DUSTCAKE package": the two codes
// run the same sub-model calls in the same order; what is left is the round-off of nve/sphere's
// dt/(2m) F against the engine's (dt/2)(1/m) F, a few ulp per step).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using Eigen::Vector3d;

namespace {
constexpr double r0 = 0.6e-6;
constexpr double kTol = 1e-10;

contact::PairProperties silica_pair() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
}

// dt of the engine for two equal grains (T_min / 50).
double engine_dt(const nbody::ModelConfig& m) {
  test::PkgSetup s;
  s.model = m;
  s.grains = {test::PkgGrain{}, test::PkgGrain{}};
  s.grains[1].x = Vector3d(10 * r0, 0, 0);
  aggregate::Aggregate agg;
  agg.position = {s.grains[0].x, s.grains[1].x};
  agg.radius = {r0, r0};
  agg.material = {0, 0};
  agg.materials = {"silica-pd08"};
  nbody::EngineOptions o;
  o.model = m;
  nbody::System sys(agg, {s.material}, o);
  sys.refresh_forces();
  return sys.dt();
}

void report(const test::TraceDiff& d, const std::string& what) {
  MESSAGE(what << ": " << d.steps_compared << " steps; max |LAMMPS - engine|: x " << d.x << " delta0, v " << d.v
               << ", omega " << d.w << ", F " << d.F << ", T " << d.T << " (of each maximum); dissipation: rolling "
               << d.tally[6] << " sliding " << d.tally[7] << " twisting " << d.tally[8] << " breaking " << d.tally[5]
               << " onset " << d.tally[4] << "; counts " << d.tally[12] << " " << d.tally[13] << " " << d.tally[15]);
}

void check_equal(const test::TraceDiff& d) {
  CHECK(d.x <= kTol);
  CHECK(d.v <= kTol);
  CHECK(d.w <= kTol);
  CHECK(d.F <= kTol);
  CHECK(d.T <= kTol);
  for (int c = 0; c < 12; ++c) CHECK(d.tally[c] <= kTol);
  for (int c = 12; c < 16; ++c) CHECK(d.tally[c] == 0.0);  // event counts and the contact count: identical
  CHECK(d.contact_count_mismatch == 0);                     // and every grain's number of contacts
}
}  // namespace

TEST_CASE("pair dustcake vs engine: the JKR force curve, snap-in at delta = 0 and rupture at -delta_c") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  const auto& j = p.jkr;
  // Two prescribed (wall-grain-like) grains: no dynamics, the force on each is the contact force at the
  // prescribed overlap. Approach from a gap of delta_c to 3 delta0, then (a second run) retract from 3 delta0
  // through rupture.
  const nbody::ModelConfig model = nbody::ModelConfig::normal_only();
  const double dt = engine_dt(model);
  SUBCASE("approach: F = 0 until touching, then the stable branch from -(8/9) Fc") {
    test::PkgSetup s;
    s.name = "curve-in";
    s.model = model;
    s.dt = dt;
    s.skin = 0.12 * r0;
    s.steps = 400;
    const double u = (j.delta_c + 3 * j.delta0) / (s.steps * dt);
    s.grains.resize(2);
    s.grains[0].prescribed = s.grains[1].prescribed = true;
    s.grains[1].x = Vector3d(2 * r0 + j.delta_c, 0, 0);
    s.grains[1].v = Vector3d(-u, 0, 0);
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto E = test::run_engine_trace(s);
    const auto d = test::compare(L, E, j.delta0);
    report(d, "approach");
    check_equal(d);
    // the curve itself (both engines): F on grain 2 along +x = F(delta) of contact::Jkr where in contact
    int onset_step = -1;
    for (std::size_t k = 0; k < L.atoms.size(); ++k) {
      const double delta = 2 * r0 - (L.atoms[k][1][0] - L.atoms[k][0][0]);
      const double F2 = L.atoms[k][1][9];
      if (L.tallies[k][15] == 0) {
        CHECK(F2 == 0.0);
        CHECK(delta < 0.0);
      } else {
        if (onset_step < 0) onset_step = static_cast<int>(k);
        CHECK(std::abs(F2 - j.force(delta)) <= 1e-12 * j.Fc);
      }
    }
    REQUIRE(onset_step > 0);
    const double delta_on = 2 * r0 - (L.atoms[onset_step][1][0] - L.atoms[onset_step][0][0]);
    CHECK(delta_on >= 0.0);
    CHECK(delta_on < u * dt * 1.000001);  // the first step at delta >= 0
  }
  SUBCASE("retraction: through zero load and F = -Fc to rupture at -delta_c (F = -(5/9) Fc there)") {
    test::PkgSetup s;
    s.name = "curve-out";
    s.model = model;
    s.dt = dt;
    s.skin = 0.12 * r0;
    s.steps = 600;
    const double u = (3 * j.delta0 + 1.5 * j.delta_c) / (s.steps * dt);
    s.grains.resize(2);
    s.grains[0].prescribed = s.grains[1].prescribed = true;
    s.grains[1].x = Vector3d(2 * r0 - 3 * j.delta0, 0, 0);
    s.grains[1].v = Vector3d(u, 0, 0);
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto E = test::run_engine_trace(s);
    const auto d = test::compare(L, E, j.delta0);
    report(d, "retraction");
    check_equal(d);
    int break_step = -1;
    double F_min = 0;
    for (std::size_t k = 0; k < L.atoms.size(); ++k) {
      if (L.tallies[k][15] == 1) F_min = std::min(F_min, L.atoms[k][1][9]);
      if (break_step < 0 && L.tallies[k][13] == 1) break_step = static_cast<int>(k);
    }
    REQUIRE(break_step > 0);
    const double delta_break = 2 * r0 - (L.atoms[break_step][1][0] - L.atoms[break_step][0][0]);
    const double delta_before = 2 * r0 - (L.atoms[break_step - 1][1][0] - L.atoms[break_step - 1][0][0]);
    MESSAGE("rupture between delta = " << delta_before / j.delta_c << " and " << delta_break / j.delta_c
                                       << " delta_c; min force " << F_min / j.Fc << " Fc");
    CHECK(delta_before >= -j.delta_c);  // still in contact at the step before
    CHECK(delta_break < -j.delta_c);    // broken at the first step beyond -delta_c
    const double F_last = L.atoms[break_step - 1][1][9];  // on the branch just above -(5/9) Fc
    CHECK(F_last < -5.0 / 9.0 * j.Fc);
    CHECK(F_last > -0.7 * j.Fc);
    CHECK(std::abs(F_min + j.Fc) <= 1e-4 * j.Fc);  // passes F = -Fc (sampled every step)
    CHECK_REL(L.tallies.back()[5], j.energy(-j.delta_c), 1e-14);  // U(-delta_c) booked as breaking
  }
}

TEST_CASE("pair dustcake vs engine: a resting free pair pulled apart breaks with E_break removed") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  const auto& j = p.jkr;
  const nbody::ModelConfig model;  // default: JKR + Wada rolling/sliding/twisting, no damping, no asperities
  test::PkgSetup s;
  s.name = "break";
  s.model = model;
  s.dt = engine_dt(model);
  s.skin = 0.12 * r0;
  s.steps = 300;
  const double v_break = std::sqrt(2 * p.E_break / p.mu);  // relative speed that just breaks a resting contact
  const double u = 1.3 * v_break;
  s.grains.resize(2);
  s.grains[1].x = Vector3d(2 * r0 - j.delta0, 0, 0);
  s.grains[0].v = Vector3d(-0.5 * u, 0, 0);
  s.grains[1].v = Vector3d(0.5 * u, 0, 0);
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto E = test::run_engine_trace(s);
  const auto d = test::compare(L, E, j.delta0);
  report(d, "free pair pulled apart");
  check_equal(d);
  REQUIRE(L.tallies.back()[13] == 1);  // broke
  const double u_out = L.atoms.back()[1][3] - L.atoms.back()[0][3];
  const double expect = std::sqrt(u * u - v_break * v_break);  // 1/2 mu u_out^2 = 1/2 mu u^2 - E_break
  MESSAGE("separating at " << u_out << " m/s; energy balance gives " << expect << " m/s");
  CHECK(std::abs(u_out - expect) <= 2e-3 * expect);  // Verlet error at T/50 (the events are resolved exactly)
}

namespace {
// The head-on collision of experiments::simulate_collision as a LAMMPS set-up: same dt, same start (surfaces touch
// at (2 + phase) dt), same step budget.
test::PkgSetup collision_setup(const experiments::CollideSetup& cs, double v) {
  const auto pair = experiments::collision_pair(cs);
  const double r = cs.radius;
  const double dt = engine_dt(cs.model);
  const double approach = v * dt * (2.0 + cs.phase);
  const double sx = std::sqrt(4.0 * r * r - 0.0) + approach;
  test::PkgSetup s;
  s.name = "vcrit";
  s.model = cs.model;
  s.material = cs.material;
  s.dt = dt;
  s.skin = 0.2 * r;
  s.steps = 10 + static_cast<long>((cs.stick_periods + 5.0) * pair.period / dt) + 1000;
  s.grains.resize(2);
  s.grains[0].r = s.grains[1].r = r;
  s.grains[0].x = Vector3d(-0.5 * sx, -0.5 * 0.0, 0);
  s.grains[1].x = Vector3d(0.5 * sx, 0.5 * 0.0, 0);
  s.grains[0].v = Vector3d(0.5 * v, 0, 0);
  s.grains[1].v = Vector3d(-0.5 * v, 0, 0);
  return s;
}

// The engine's stick/bounce rule (experiments::simulate_collision) applied to grain `i` of a LAMMPS trace (its
// per-atom contact counts): stuck when still in contact stick_periods normal periods after the onset,
// bounced when its contact broke and none is left.
bool lmp_stuck(const test::PkgTrace& L, std::size_t i, const experiments::CollideSetup& cs, double dt) {
  const auto pair = experiments::collision_pair(cs);
  double t = 0, t_onset = -1;
  for (std::size_t k = 1; k < L.atoms.size(); ++k) {
    t += dt;
    const auto& a = L.atoms[k][i];
    if (t_onset < 0 && a[16] > 0) t_onset = t;
    if (t_onset >= 0 && a[17] > 0 && a[15] == 0) return false;
    if (t_onset >= 0 && t - t_onset > cs.stick_periods * pair.period) return true;
  }
  FAIL("LAMMPS collision of grain " << i << ": no verdict within the step budget");
  return false;
}
}  // namespace

TEST_CASE("pair dustcake vs engine: the critical sticking velocity, with and without asperities") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  for (const bool asperities : {false, true}) {
    CAPTURE(asperities);
    experiments::CollideSetup cs;
    cs.material = find_material("silica-pd08");
    cs.radius = r0;
    cs.model = nbody::ModelConfig{};  // default model
    if (asperities) cs.model[nbody::Kind::asperity] = "pd08";
    const double v_pred = experiments::predicted_critical_velocity(cs);
    // The bisection experiments::find_critical_velocity over the engine's verdicts, recording every velocity it
    // tried; LAMMPS runs all of them (one lmp process). If every verdict agrees, the same bisection over
    // LAMMPS's verdicts takes the same path, so it is replayed from the LAMMPS verdicts and must end in the
    // same bracket: v_crit equal (1e-10 required; identical brackets give 0).
    std::vector<std::pair<double, bool>> tried;
    const auto vE = experiments::find_critical_velocity(
        [&](double v) {
          const bool st = experiments::simulate_collision(cs, v).stuck;
          tried.emplace_back(v, st);
          return st;
        },
        0.7 * v_pred, 1.4 * v_pred, 2e-8);
    // all the collisions at once, pair k shifted by 30 r along y (independent: the same doubles per pair)
    test::PkgSetup all = collision_setup(cs, tried.front().first);
    all.grains.clear();
    for (std::size_t k = 0; k < tried.size(); ++k) {
      const auto one = collision_setup(cs, tried[k].first);
      for (auto g : one.grains) {
        g.x.y() += 30.0 * r0 * static_cast<double>(k);
        all.grains.push_back(g);
      }
    }
    const auto L = test::run_pkg_lmp(all, lmp);
    std::vector<std::pair<double, bool>> lmp_verdicts;
    int disagree = 0;
    for (std::size_t k = 0; k < tried.size(); ++k) {
      const bool st = lmp_stuck(L, 2 * k, cs, all.dt);
      lmp_verdicts.emplace_back(tried[k].first, st);
      if (st != tried[k].second) ++disagree;
    }
    CHECK(disagree == 0);
    const auto vL = experiments::find_critical_velocity(
        [&](double v) {
          for (const auto& [vv, st] : lmp_verdicts)
            if (vv == v) return st;
          FAIL("the bisection over the LAMMPS verdicts left the engine's path at v = " << v);
          return false;
        },
        0.7 * v_pred, 1.4 * v_pred, 2e-8);
    MESSAGE(std::string(asperities ? "with" : "without") << " asperities: v_crit engine " << vE.v_crit << " m/s, LAMMPS "
                                              << vL.v_crit << " m/s (" << tried.size()
                                              << " collisions each), closed form " << v_pred << " m/s");
    CHECK(std::abs(vL.v_crit - vE.v_crit) <= kTol * vE.v_crit);
    CHECK(vL.v_stick == vE.v_stick);
    CHECK(vL.v_bounce == vE.v_bounce);
    CHECK_REL(vE.v_crit, v_pred, 2e-3);  // the engine's own accuracy at T/50 (tests/nbody/test_collide.cpp)
  }
}

TEST_CASE("pair dustcake vs engine: a grain driven round a fixed neighbour dissipates E_roll per quarter turn") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  // The protocol of tests/nbody/test_tangential.cpp: grain 1 fixed (prescribed), grain 2 pushed along +y by
  // 3 M_crit / r0; it rolls round grain 1 without slipping.
  const nbody::ModelConfig model;
  test::PkgSetup s;
  s.name = "eroll";
  s.model = model;
  s.dt = engine_dt(model);
  s.skin = 0.12 * r0;
  s.grains.resize(2);
  s.grains[0].prescribed = true;
  s.grains[1].x = Vector3d(2 * r0 - p.jkr.delta0, 0, 0);
  const double M_crit = p.k_r * p.jkr.R * p.xi_roll;
  s.grains[1].fext = Vector3d(0, 3 * M_crit / r0, 0);
  // steps to pass theta = 0.1 + pi/4 (from the engine)
  long steps = 0;
  {
    auto sys = test::make_engine(s);
    while (std::atan2(sys.positions()[1].y(), sys.positions()[1].x()) < 0.2 + std::numbers::pi / 4) {
      sys.step();
      REQUIRE(++steps < 200000);
    }
  }
  s.steps = steps;
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto E = test::run_engine_trace(s);
  const auto d = test::compare(L, E, p.jkr.delta0);
  report(d, "rolling round a fixed grain");
  check_equal(d);
  auto quarter = [&](const test::PkgTrace& t) {
    double D_a = -1, D_b = -1;
    const double th_a = 0.1, th_b = th_a + std::numbers::pi / 4;
    for (std::size_t k = 0; k < t.atoms.size(); ++k) {
      const double th = std::atan2(t.atoms[k][1][1], t.atoms[k][1][0]);
      if (D_a < 0 && th >= th_a) D_a = t.tallies[k][6];
      if (D_b < 0 && th >= th_b) D_b = t.tallies[k][6];
    }
    REQUIRE(D_b > 0);
    return D_b - D_a;
  };
  const double eL = quarter(L), eE = quarter(E);
  MESSAGE("rolling dissipation per quarter turn: LAMMPS " << eL << " J, engine " << eE << " J, E_roll " << p.E_roll
                                                          << " J");
  CHECK(std::abs(eL - eE) <= kTol * eE);
  CHECK_REL(eL, p.E_roll, 1e-3);
  CHECK(L.tallies.back()[7] == 0.0);  // no slip
}

TEST_CASE("pair dustcake vs engine: the sliding and twisting thresholds") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  const nbody::ModelConfig model;
  const double dt = engine_dt(model);
  SUBCASE("sliding: a grain dragged tangentially over a fixed one; |F_t| capped at k_s xi_s,crit") {
    // Both grains prescribed, grain 2 moves along +y: the contact point moves rigidly (no rolling), the
    // sliding spring stretches at the drag speed until the pointer update caps it.
    test::PkgSetup s;
    s.name = "slide";
    s.model = model;
    s.dt = dt;
    s.skin = 0.12 * r0;
    s.steps = 400;
    const double u = 3 * p.xi_slide / (200 * dt);  // the cap is reached after ~ 70 steps
    s.grains.resize(2);
    s.grains[0].prescribed = s.grains[1].prescribed = true;
    s.grains[1].x = Vector3d(2 * r0 - p.jkr.delta0, 0, 0);
    s.grains[1].v = Vector3d(0, u, 0);
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto E = test::run_engine_trace(s);
    const auto d = test::compare(L, E, p.jkr.delta0);
    report(d, "sliding drag");
    check_equal(d);
    // F_1 = -k_s (s.n/d) zeta: the cap k_s xi_s,crit times the lever s.n/d = 2 r0/(2 r0 - delta0) of
    // equal grains at rest pointers (Wada's exact gradient, models.hpp)
    const double F_cap = p.k_s * p.xi_slide * (2 * r0 / (2 * r0 - p.jkr.delta0));
    double F_t_max = 0;
    for (const auto& fr : L.atoms) {
      const Vector3d x1(fr[0][0], fr[0][1], fr[0][2]), x2(fr[1][0], fr[1][1], fr[1][2]);
      const Vector3d n = (x2 - x1).normalized(), F(fr[1][9], fr[1][10], fr[1][11]);
      F_t_max = std::max(F_t_max, (F - F.dot(n) * n).norm());
    }
    MESSAGE("max tangential force " << F_t_max << " N, k_s xi_s,crit = " << F_cap << " N");
    CHECK(L.tallies.back()[7] > 0.0);  // slipped
    CHECK(F_t_max <= F_cap * (1 + 1e-6));
    CHECK(F_t_max >= F_cap * (1 - 1e-4));  // the normal tilts as grain 2 moves
  }
  SUBCASE("twisting: a grain spun about the contact normal; |M| capped at k_t phi_crit") {
    test::PkgSetup s;
    s.name = "twist";
    s.model = model;
    s.dt = dt;
    s.skin = 0.12 * r0;
    s.steps = 600;
    s.grains.resize(2);
    s.grains[0].prescribed = true;
    s.grains[1].x = Vector3d(2 * r0 - p.jkr.delta0, 0, 0);
    // spin that twists past phi_crit in ~ 50 steps
    s.grains[1].w = Vector3d(p.phi_twist / (50 * dt), 0, 0);
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto E = test::run_engine_trace(s);
    const auto d = test::compare(L, E, p.jkr.delta0);
    report(d, "twisting spin");
    check_equal(d);
    const double M_cap = p.k_t * p.phi_twist;
    double M_max = 0;
    for (const auto& fr : L.atoms) M_max = std::max(M_max, std::abs(fr[1][12]));
    MESSAGE("max twisting torque " << M_max << " N m, k_t phi_crit = " << M_cap << " N m");
    CHECK(L.tallies.back()[8] > 0.0);  // slipped
    CHECK(std::abs(M_max - M_cap) <= 1e-12 * M_cap);
  }
}

TEST_CASE("pair dustcake vs engine: an oblique collision with spin, all sub-models, PD08 damping and asperities") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  nbody::ModelConfig model;
  model[nbody::Kind::damping] = "pd08";
  model[nbody::Kind::asperity] = "pd08";
  test::PkgSetup s;
  s.name = "oblique";
  s.model = model;
  s.dt = engine_dt(model);
  s.skin = 0.12 * r0;
  s.steps = 1500;
  s.grains.resize(2);
  const double v = 1.1;  // m/s: sticks onto... or bounces, with rolling, sliding and twisting all loaded
  s.grains[0].x = Vector3d(-r0 - 2 * v * s.dt, -0.3 * r0, 0);
  s.grains[1].x = Vector3d(r0 + 2 * v * s.dt, 0.3 * r0, 0.05 * r0);
  s.grains[0].v = Vector3d(v, 0.1 * v, 0);
  s.grains[1].v = Vector3d(-v, -0.1 * v, 0.02 * v);
  s.grains[0].w = Vector3d(2e5, -1e5, 3e5);
  s.grains[1].w = Vector3d(-1e5, 4e5, -2e5);
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto E = test::run_engine_trace(s);
  const auto d = test::compare(L, E, p.jkr.delta0);
  report(d, "oblique collision");
  check_equal(d);
  MESSAGE("events: onsets " << L.tallies.back()[12] << ", ruptures " << L.tallies.back()[13] << "; dissipated asperity "
                            << L.tallies.back()[9] << " J, rolling " << L.tallies.back()[6] << " J, sliding "
                            << L.tallies.back()[7] << " J, twisting " << L.tallies.back()[8] << " J, damping "
                            << L.tallies.back()[10] << " J");
  CHECK(L.tallies.back()[12] >= 1);
  CHECK(L.tallies.back()[9] > 0);  // the asperity energy was taken at formation
}

TEST_CASE("pair dustcake vs engine: any registry model runs the same (the lammps-2021 set, load-dependent caps)") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // pair dustcake takes every registry keyword; the lammps-2021 sub-models (LAMMPS 2021's rules inside
  // dustcake's engine) use the elastic normal force of the contact (load-dependent caps) and their own
  // history vectors, i.e. the parts of the generic interface the default model does not exercise.
  const auto p = silica_pair();
  nbody::ModelConfig model;
  nbody::apply_preset("lammps-2021", model);
  test::PkgSetup s;
  s.name = "lammps2021";
  s.model = model;
  s.dt = engine_dt(model);
  s.skin = 0.12 * r0;
  s.steps = 1500;
  s.grains.resize(2);
  const double v = 0.3;
  s.grains[0].x = Vector3d(-r0 - 2 * v * s.dt, -0.3 * r0, 0);
  s.grains[1].x = Vector3d(r0 + 2 * v * s.dt, 0.3 * r0, 0.05 * r0);
  s.grains[0].v = Vector3d(v, 0.1 * v, 0);
  s.grains[1].v = Vector3d(-v, -0.1 * v, 0.02 * v);
  s.grains[0].w = Vector3d(2e5, -1e5, 3e5);
  s.grains[1].w = Vector3d(-1e5, 4e5, -2e5);
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto E = test::run_engine_trace(s);
  const auto d = test::compare(L, E, p.jkr.delta0);
  report(d, "lammps-2021 set, oblique collision");
  check_equal(d);
  CHECK(L.tallies.back()[12] == 1);
}
