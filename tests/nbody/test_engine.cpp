// N-body engine: energy conservation and bookkeeping, damping, chain wave, neighbour search, threads.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#endif

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/neighbors.hpp"
#include "dustcake/aggregate/builders.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using namespace dustcake::experiments;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;
Material silica() { return find_material("silica-pd08"); }

aggregate::Aggregate cubic_block(int n, double spacing, double r) {
  return aggregate::bonded_cubic_block(n, n, n, spacing, r, "silica-pd08");
}
}  // namespace

TEST_CASE("registry: every row creates its kind, unknown keywords name the alternatives") {
  for (const auto& e : registry()) {
    auto p = e.create(ModelConfig{});
    REQUIRE(p);
    CHECK(p->kind() == e.kind);
    CHECK(p->keyword() == e.keyword);
  }
  ModelConfig c;
  c[nbody::Kind::damping] = "bogus";
  CHECK_THROWS_AS(ContactModel{c}, InputError);
  try {
    ContactModel m{c};
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("pd08") != std::string::npos);
  }
}

TEST_CASE("vibrating pair: undamped energy conserved, pd08 damping removes 95 % in 100 periods") {
  VibrateSetup s;
  s.material = silica();
  s.radius = r0;
  s.amplitude = 0.5;
  s.periods = 100;
  SUBCASE("undamped: |E_vib - E0| / E0 bounded by the Verlet error (no drift)") {
    s.dt_fraction = 1.0 / 50;
    auto r = simulate_vibration(s);
    MESSAGE("max relative deviation at T/50: " << r.max_rel_drift);
    CHECK(r.max_rel_drift < 5e-3);
    s.dt_fraction = 1.0 / 100;
    auto r2 = simulate_vibration(s);
    // Second order: halving dt divides the deviation by ~4.
    CHECK(r2.max_rel_drift < 0.3 * r.max_rel_drift);
  }
  SUBCASE("pd08 damping (PD08 eq. 4.11): 5 % of the vibration energy left after 100 T (tolerance 1 %)") {
    s.model[nbody::Kind::damping] = "pd08";
    auto r = simulate_vibration(s);
    CHECK_REL(r.energy_left(100), 0.05, 0.01);
    // The damping work is booked: E_vib + dissipated stays E0.
    CHECK(r.max_rel_drift < 5e-3);
  }
}

TEST_CASE("collision that rolls, slides and breaks: every dissipated joule is booked") {
  CollideSetup s;
  s.material = silica();
  s.radius = r0;
  s.model = ModelConfig{};  // jkr + wada rolling/sliding/twisting, no damping, no asperity
  s.target = Target::flat;  // a flat does not spin, so the grain's rotation loads the rolling spring
  s.angle = 0.7;            // rad from the normal
  const auto res = simulate_collision(s, 1.0);
  const auto& D = res.final_energies.dissipated;
  MESSAGE("rolling " << D.rolling << " sliding " << D.sliding << " breaking " << D.breaking << " onset " << D.onset
                     << " balance error " << res.energy_balance_error);
  CHECK_FALSE(res.stuck);
  CHECK(D.rolling > 0);
  CHECK(D.sliding > 0);
  CHECK(D.breaking > 0);
  CHECK(D.event == 0.0);
  // Tolerance: the Verlet energy error of the deepest compression at dt = T/50 (~1e-3 of E_kin).
  CHECK(res.energy_balance_error < 2e-3);
}

TEST_CASE("collide: damping does not move v_crit when the asperities dissipate (PD08 claim)") {
  Material m = silica();
  const auto pf = contact::pair_properties(m, r0, contact::Geometry::sphere_flat);
  m.asperity_epsilon = contact::calibrate_asperity_epsilon(1.2, pf.mu, pf.jkr, contact::StickingEnergy::hysteresis_cycle,
                                                           contact::HertzPrefactor::hertz);
  CollideSetup s;
  s.material = m;
  s.radius = r0;
  s.target = Target::flat;
  s.model[nbody::Kind::asperity] = "pd08";
  const auto undamped = find_critical_velocity(s, 1.0, 1.5, 2e-4);
  s.model[nbody::Kind::damping] = "pd08";
  const auto damped = find_critical_velocity(s, 1.0, 1.5, 2e-4);
  CHECK_REL(undamped.v_crit, 1.2, 1e-3);  // the calibration is reproduced by the engine
  CHECK_REL(damped.v_crit, undamped.v_crit, 2e-3);
}

TEST_CASE("chain of 50 silica grains: sound speed within 3 % of eq. 4.29, faster at larger amplitude") {
  ChainSetup c;
  c.material = silica();
  c.radius = r0;
  c.amplitude = 0.1;
  const auto r = simulate_chain(c);
  CHECK_REL(r.analytic, 503.5, 1e-3);
  CHECK_REL(r.speed_velocity_peak, r.analytic, 0.03);
  c.amplitude = 2.0;
  const auto r2 = simulate_chain(c);
  CHECK(r2.speed_velocity_peak > r.speed_velocity_peak * 1.01);
}

TEST_CASE("neighbour search: cell list equals brute force on random configurations") {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 50 + 300 * trial;
    std::uniform_real_distribution<double> U(0.0, 1e-5 * std::cbrt(n / 50.0));
    std::uniform_real_distribution<double> R(0.3e-6, 0.9e-6);
    std::vector<Vector3d> x(n);
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
      x[i] = Vector3d(U(rng), U(rng), U(rng));
      r[i] = R(rng);
    }
    if (trial % 2 == 1) r[n / 3] = 2e-5;  // a PD08-style wall grain among the monomers
    const double skin = 0.1e-6;
    const auto bf = find_pairs_brute_force(x, r, skin);
    const auto cl = find_pairs_cell_list(x, r, skin);
    CHECK(bf.size() > 0);
    CHECK(cl == bf);
  }
}

TEST_CASE("engine: results independent of thread count and reproducible") {
  // A compressed cubic block with random velocities (large enough to engage the parallel loops).
  const auto p = contact::pair_properties(silica(), r0, contact::Geometry::sphere_sphere);
  auto agg = cubic_block(17, 2 * r0 - 1.3 * p.jkr.delta0, r0);
  EngineOptions opt;
  opt.model = ModelConfig{};
  opt.model[nbody::Kind::damping] = "pd08";
  auto run = [&](int threads) {
#ifdef DUSTCAKE_WITH_OPENMP
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    System sys(agg, opt);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> N(0.0, 0.05);
    for (int i = 0; i < static_cast<int>(sys.size()); ++i) {
      sys.set_velocity(i, Vector3d(N(rng), N(rng), N(rng)));
      sys.set_angular_velocity(i, Vector3d(N(rng), N(rng), N(rng)) / r0);
    }
    sys.run(30);
    return std::make_pair(sys.positions(), sys.energies().balance());
  };
#ifdef DUSTCAKE_WITH_OPENMP
  const int saved_threads = omp_get_max_threads();
#endif
  const auto a = run(1), b = run(2), c = run(2);
#ifdef DUSTCAKE_WITH_OPENMP
  omp_set_num_threads(saved_threads);
#endif
  CHECK(a.first == b.first);  // bitwise: forces are reduced serially in contact order
  CHECK(b.first == c.first);
  CHECK(a.second == b.second);
}

TEST_CASE("engine: time step from the contact period, warning and error for large user steps") {
  aggregate::Aggregate a;
  a.position = {Vector3d::Zero(), Vector3d(2 * r0, 0, 0)};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  EngineOptions o;
  o.model = ModelConfig::normal_only();
  System sys(a, o);
  sys.refresh_forces();
  const auto p = contact::pair_properties(silica(), r0, contact::Geometry::sphere_sphere);
  CHECK_REL(sys.period_min(), p.period, 1e-12);  // 1.0376e-8 s
  CHECK_REL(sys.dt(), p.period / 50, 1e-12);
  o.dt = p.period / 5;
  System big(a, o);
  big.refresh_forces();
  CHECK(big.warnings().size() == 1);
  o.dt = p.period / 2;
  System absurd(a, o);
  CHECK_THROWS_AS(absurd.refresh_forces(), InputError);
}

TEST_CASE("flat wall moving at a prescribed velocity records the force on it") {
  aggregate::Aggregate a;
  const auto pf = contact::pair_properties(silica(), r0, contact::Geometry::sphere_flat);
  a.position = {Vector3d(0, 0, r0 - pf.jkr.delta0)};
  a.radius = {r0};
  a.material = {0};
  a.materials = {"silica-pd08"};
  EngineOptions o;
  o.model = ModelConfig{};
  System sys(a, o);
  Wall w;
  w.normal = Vector3d::UnitZ();
  w.velocity = Vector3d(0, 0, 0.01);  // pushes the grain
  w.record = true;
  sys.add_wall(w);
  sys.refresh_forces();
  const double B0 = sys.energies().balance();
  sys.run(200);
  REQUIRE(sys.contacts().size() == 1);
  REQUIRE(sys.walls()[0].history.size() == 200);
  // Newton's third law: the recorded wall force is minus the force on the grain.
  CHECK((sys.walls()[0].force + sys.forces()[0]).norm() <= 1e-12 * sys.forces()[0].norm());
  // The grain follows the wall: its momentum comes from the wall's work (booked as external work).
  const auto E = sys.energies();
  CHECK(E.external_work > 0);
  MESSAGE("moving wall: |balance - B0| / W_ext = " << std::abs(E.balance() - B0) / E.external_work);
  CHECK(std::abs(E.balance() - B0) < 0.02 * E.external_work);
}

TEST_CASE("viscoelastic damping (Krijt et al. 2013): needs T_vis, dissipates and is booked") {
  VibrateSetup s;
  s.material = silica();
  s.radius = r0;
  s.periods = 50;
  s.model[nbody::Kind::damping] = "viscoelastic";
  CHECK_THROWS_AS(simulate_vibration(s), InputError);  // silica-pd08 has no viscoelastic_time
  s.material.viscoelastic_time = 5e-14;
  const auto r = simulate_vibration(s);
  // c = 2 T_vis E*/nu^2 a0 ~ 1e-9 kg/s vs mu/T ~ 1e-7 kg/s: a decay over tens of periods.
  CHECK(r.energy_left(50) < 0.9);
  CHECK(r.energy_left(50) > 0.01);
  CHECK(r.max_rel_drift < 5e-3);  // E_vib + dissipated = E0
}

TEST_CASE("external force: its work is booked exactly and the pair still conserves the balance") {
  const auto p = contact::pair_properties(silica(), r0, contact::Geometry::sphere_sphere);
  aggregate::Aggregate a;
  a.position = {Vector3d::Zero(), Vector3d(2 * r0 - p.jkr.delta0, 0, 0)};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}};
  EngineOptions o;
  o.model = ModelConfig{};
  System sys(a, o);
  // A pull of 0.3 Fc on grain 1 along +x and a small transverse push on grain 0: stays bonded, vibrates.
  sys.set_external_force(1, Vector3d(0.3 * p.jkr.Fc, 0, 0));
  sys.set_external_force(0, Vector3d(0, 1e-3 * p.jkr.Fc, 0));
  sys.refresh_forces();
  const double B0 = sys.energies().balance();
  sys.run(2000);
  const auto E = sys.energies();
  REQUIRE(sys.contacts().size() == 1);
  CHECK(E.external_work > 0);
  CHECK(std::abs(E.balance() - B0) < 5e-3 * E.external_work);
}

TEST_CASE("pd08 damping constant: physics.md table A (3.461e-6 g/s spheres, 6.167e-6 g/s on a flat)") {
  DampingPd08 d(0.95, 100.0);
  d.precompute(0, contact::pair_properties(silica(), r0, contact::Geometry::sphere_sphere));
  d.precompute(1, contact::pair_properties(silica(), r0, contact::Geometry::sphere_flat));
  CHECK_PRINTED(d.constant(0), 3.461e-9, 4);
  CHECK_PRINTED(d.constant(1), 6.167e-9, 4);
}
