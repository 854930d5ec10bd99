// fix wall/dustcake (the engine's flat walls) with pair_style dustcake against the embedded engine: the
// critical sticking velocity onto a flat with asperities (silica-pd08's calibration point, 1.2 m/s for
// 0.6 um), and a spinning grain hitting a moving wall obliquely (sliding spring anchored on the wall, the
// wall force) step by step.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/contact/pair.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using Eigen::Vector3d;

namespace {
constexpr double r0 = 0.6e-6;

double auto_dt(test::PkgSetup s) {
  s.dt = 0;
  return test::make_engine(s).dt();
}

void check_equal(const test::TraceDiff& d, double tol) {
  CHECK(d.x <= tol);
  CHECK(d.v <= tol);
  CHECK(d.w <= tol);
  CHECK(d.F <= tol);
  CHECK(d.T <= tol);
  CHECK(d.wall_force <= tol);
  for (int c = 0; c < 12; ++c) CHECK(d.tally[c] <= tol);
  for (int c = 12; c < 16; ++c) CHECK(d.tally[c] == 0.0);
  CHECK(d.contact_count_mismatch == 0);
}
}  // namespace

TEST_CASE("pair dustcake + fix wall/dustcake vs engine: v_crit onto a flat wall with asperities") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  experiments::CollideSetup cs;
  cs.material = find_material("silica-pd08");
  cs.radius = r0;
  cs.target = experiments::Target::flat;
  cs.model = nbody::ModelConfig{};
  cs.model[nbody::Kind::asperity] = "pd08";
  const double v_pred = experiments::predicted_critical_velocity(cs);
  std::vector<std::pair<double, bool>> tried;
  const auto vE = experiments::find_critical_velocity(
      [&](double v) {
        const bool st = experiments::simulate_collision(cs, v).stuck;
        tried.emplace_back(v, st);
        return st;
      },
      0.7 * v_pred, 1.4 * v_pred, 2e-8);
  // every tried velocity at once: one grain per velocity in front of the wall x = 0, 30 r apart along y
  test::PkgSetup s;
  s.name = "vcrit-flat";
  s.model = cs.model;
  s.walls.resize(1);
  s.skin = 0.2 * r0;
  s.grains.resize(1);
  s.grains[0].x = Vector3d(10 * r0, 0, 0);
  s.dt = auto_dt(s);
  const auto pair = experiments::collision_pair(cs);
  s.steps = 10 + static_cast<long>((cs.stick_periods + 5.0) * pair.period / s.dt) + 1000;
  s.grains.clear();
  for (std::size_t k = 0; k < tried.size(); ++k) {
    const double vn = tried[k].first * std::cos(cs.angle);
    test::PkgGrain g;
    g.x = Vector3d(r0 + vn * s.dt * (2.0 + cs.phase), 30.0 * r0 * static_cast<double>(k), 0);
    g.v = Vector3d(-vn, tried[k].first * std::sin(cs.angle), 0);
    s.grains.push_back(g);
  }
  const auto L = test::run_pkg_lmp(s, lmp);
  auto stuck = [&](std::size_t i) {
    double t = 0, t_onset = -1;
    for (std::size_t k = 1; k < L.atoms.size(); ++k) {
      t += s.dt;
      const auto& a = L.atoms[k][i];
      if (t_onset < 0 && a[16] > 0) t_onset = t;
      if (t_onset >= 0 && a[17] > 0 && a[15] == 0) return false;
      if (t_onset >= 0 && t - t_onset > cs.stick_periods * pair.period) return true;
    }
    FAIL("no verdict for grain " << i);
    return false;
  };
  int disagree = 0;
  std::vector<std::pair<double, bool>> lv;
  for (std::size_t k = 0; k < tried.size(); ++k) {
    lv.emplace_back(tried[k].first, stuck(k));
    if (lv.back().second != tried[k].second) ++disagree;
  }
  CHECK(disagree == 0);
  const auto vL = experiments::find_critical_velocity(
      [&](double v) {
        for (const auto& [vv, st] : lv)
          if (vv == v) return st;
        FAIL("the bisection over the LAMMPS verdicts left the engine's path at v = " << v);
        return false;
      },
      0.7 * v_pred, 1.4 * v_pred, 2e-8);
  MESSAGE("onto a flat with asperities: v_crit engine " << vE.v_crit << " m/s, LAMMPS " << vL.v_crit << " m/s ("
                                                         << tried.size() << " collisions), closed form " << v_pred
                                                         << " m/s");
  CHECK(std::abs(vL.v_crit - vE.v_crit) <= 1e-10 * vE.v_crit);
  CHECK(vL.v_stick == vE.v_stick);
  CHECK(vL.v_bounce == vE.v_bounce);
  CHECK_REL(vE.v_crit, 1.2, 2e-3);  // the calibration of silica-pd08's asperity_epsilon
}

TEST_CASE("pair dustcake + fix wall/dustcake vs engine: a spinning grain hits a moving wall obliquely") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_flat);
  test::PkgSetup s;
  s.name = "wall-oblique";
  s.model[nbody::Kind::damping] = "pd08";
  s.model[nbody::Kind::asperity] = "pd08";
  s.skin = 0.12 * r0;
  s.walls.resize(1);
  s.walls[0].normal = Vector3d(1, 0.2, 0).normalized();
  s.walls[0].velocity = Vector3d(0.05, 0.3, -0.1);  // translating, also along its own plane
  s.grains.resize(1);
  s.grains[0].x = s.walls[0].normal * (r0 + 0.02 * r0);
  s.dt = auto_dt(s);
  s.grains[0].v = Vector3d(-1.6, 1.2, 0.4);  // bounces (normal speed above v_crit) after sliding
  s.grains[0].w = Vector3d(3e5, -2e5, 1e5);
  s.steps = 2500;
  const auto E = test::run_engine_trace(s);
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto d = test::compare(L, E, p.jkr.delta0);
  MESSAGE("oblique on a moving wall: " << d.steps_compared << " steps; max |LAMMPS - engine|: x " << d.x
                                       << " delta0, v " << d.v << ", omega " << d.w << ", F " << d.F << ", T " << d.T
                                       << ", wall force " << d.wall_force << "; onsets " << L.tallies.back()[12]
                                       << ", ruptures " << L.tallies.back()[13] << ", sliding dissipation "
                                       << L.tallies.back()[7] << " J");
  check_equal(d, 1e-10);
  CHECK(L.tallies.back()[12] == 1);
  CHECK(L.tallies.back()[13] == 1);
  CHECK(L.tallies.back()[7] > 0.0);  // slid on the wall
}
