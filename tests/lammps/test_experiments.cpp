// The embedded engine's experiments run on the real lmp with the same protocol (lammps/experiments.hpp,
// `--engine lammps`), side by side with the engine's `lammps-2021` preset; docs/validation.md "Embedded engine
// vs LAMMPS". Skipped with a message only when lmp is absent (CI installs it).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"
#include "lammps/lammps_probe.hpp"
#include "support/approx.hpp"

using namespace dustcake;

namespace {
constexpr double r0 = 0.6e-6;

nbody::ModelConfig lammps_preset(const std::string& damping) {
  nbody::ModelConfig m;
  nbody::apply_preset("lammps-2021", m);
  m[nbody::Kind::damping] = damping;
  return m;
}

// The embedded engine's timestep for two such grains (System::compute_time_step: normal and tangential periods).
double engine_dt(const nbody::ModelConfig& model, double dt_fraction) {
  aggregate::Aggregate a;
  a.position = {{0, 0, 0}, {20 * r0, 0, 0}};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  nbody::EngineOptions o;
  o.model = model;
  o.dt_fraction = dt_fraction;
  nbody::System sys(a, o);
  sys.refresh_forces();
  return sys.dt();
}

struct Dir {
  std::string path;
  explicit Dir(const std::string& name) : path(test::probe_dir(name)) {}
  ~Dir() {
    if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(path);
  }
};
}  // namespace

TEST_CASE("lammps experiments: compute pressure is the pair virial sum r_ij.F_ij of pair granular (tangential too)") {
  DUSTCAKE_REQUIRE_LMP();
  // A compressed JKR pair in a periodic box, one grain sliding past the other: LAMMPS's `compute pressure NULL
  // virial` against sum r_ij . F_ij / (3V) from the per-atom forces (right in tension too, unlike pair/local,
  // trap 3). Both are sums of the same doubles: agreement to round-off.
  const Material m = find_material("silica-pd08");
  const auto c = lammps::map_pair(m, r0, m, r0);
  const double L = 4e-6;
  std::string s = "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\ncomm_modify vel yes\n"
                  "region box block 0 " + lammps::fmt(L) + " 0 " + lammps::fmt(L) + " 0 " + lammps::fmt(L) +
                  " units box\ncreate_box 1 box\n" + test::probe_atom(1, 1e-6, 1e-6, 1e-6) +
                  test::probe_atom(1, 1e-6 + 1.19e-6, 1.1e-6, 1e-6) +
                  "set atom * diameter " + lammps::fmt(2 * r0) + " density " + lammps::fmt(m.density) +
                  "\npair_style granular\npair_coeff * * " + c.coefficient_args() +
                  "\nneighbor 6e-8 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\ntimestep 1e-11\n"
                  "group g2 id 2\nvelocity g2 set 0 0.3 0 units box\ncompute p all pressure NULL virial\n"
                  "variable rf equal (x[2]-x[1])*fx[2]+(y[2]-y[1])*fy[2]+(z[2]-z[1])*fz[2]\n"
                  "variable pv equal v_rf/(3*vol)\nvariable ft equal abs(fy[2])\n"
                  "fix out all print 1 \"$(step) $(c_p:%.17g) $(v_pv:%.17g) $(v_ft:%.17g)\" file probe.out screen no "
                  "title \"# step p pv ft\"\nrun 20\n";
  const auto t = test::run_probe("virial", s);
  REQUIRE(t.rows.size() >= 20);
  for (const auto& row : t.rows) {
    CHECK(row[1] > 0);   // compressed: positive pressure
    CHECK(row[3] > 0);   // a tangential force acts (the sliding spring is loaded)
    CHECK_REL(row[1], row[2], 1e-9);
  }
}

TEST_CASE("lammps experiments: the 50-grain chain, same protocol in both engines, same sound speed") {
  DUSTCAKE_REQUIRE_LMP();
  // `wave chain --grains 50 --model lammps-2021 --damping none` in both engines: the first grain displaced by
  // 0.1 delta0, released from rest, the last grain recorded every step, timed by experiments::chain_arrivals.
  experiments::ChainSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  s.grains = 50;
  s.model = lammps_preset("none");
  const auto e = experiments::simulate_chain(s);
  Dir dir("chain50");
  const auto l = lammps::run_chain(s, {}, dir.path);
  // Tolerance: both integrate the same JKR chain (delta > 0 throughout: the lammps-2021 and LAMMPS curves are
  // identical there) with velocity Verlet at the same dt (the engine's: T_min/50, T_min the tangential period
  // 2 pi sqrt(mu/(3.5 k_s)) here; the deck takes the engine's dt), so the records differ by round-off only; the
  // arrival is located on the same step grid. One step in the arrival time bounds what a different
  // interpolation or a rounding-level shift of a sample across the peak can do: rtol = dt / t_arrival.
  const double dt = engine_dt(s.model, s.dt_fraction);
  const double rtol = dt / e.t_velocity_peak;
  MESSAGE("chain 50: engine " << e.speed_velocity_peak << " lmp " << l.speed_velocity_peak << " m/s, dt " << dt
          << " s, t_arrival " << e.t_velocity_peak << " s, analytic n=50 " << e.analytic);
  INFO("engine " << e.speed_velocity_peak << " m/s, lmp " << l.speed_velocity_peak << " m/s, rtol " << rtol);
  CHECK(l.distance == e.distance);
  CHECK_REL(l.speed_velocity_peak, e.speed_velocity_peak, rtol);
  CHECK_REL(l.t_threshold, e.t_threshold, dt / e.t_threshold);
  CHECK_REL(l.t_half_max, e.t_half_max, dt / e.t_half_max);
  // And both near PD08 eq. 4.29 for n = 50 (the velocity-peak arrival is within 5 % of it, validation.md).
  CHECK_REL(l.speed_velocity_peak, e.analytic, 0.05);
}

TEST_CASE("lammps experiments: pushing a bonded block, the same grains respond at the same times") {
  DUSTCAKE_REQUIRE_LMP();
  const Material m = find_material("silica-pd08");
  const double d = aggregate::contact_distance(m, r0, r0);
  const auto agg = aggregate::bonded_cubic_block(3, 3, 10, d, r0, "silica-pd08");
  experiments::WaveSetup s;
  s.force = 5e-8;
  s.model = lammps_preset("pd08");
  const auto e = experiments::simulate_wave(agg, s);
  Dir dir("block_wave");
  const auto l = lammps::run_wave(agg, s, {}, dir.path, true);
  REQUIRE(l.grains.size() == e.grains.size());
  CHECK(l.pushed == e.pushed);
  CHECK(l.responded == e.responded);
  CHECK(e.responded == static_cast<int>(e.grains.size()));
  // Same protocol, same contact law, same dt: a response time can move by at most about one step (a sample
  // falling on the other side of the threshold, and the in-step interpolation of a curved displacement).
  const double dt = e.dt;
  CHECK_REL(l.dt, e.dt, 1e-12);
  double worst = 0;
  for (std::size_t k = 0; k < e.grains.size(); ++k) {
    REQUIRE(l.grains[k].index == e.grains[k].index);
    worst = std::max(worst, std::abs(l.grains[k].time - e.grains[k].time));
  }
  MESSAGE("block wave: largest response-time difference " << worst / dt << " steps; far-end speed engine "
          << e.far_mean_speed << " lmp " << l.far_mean_speed << " m/s");
  INFO("largest response-time difference " << worst / dt << " steps; far-end speed engine " << e.far_mean_speed
                                           << " lmp " << l.far_mean_speed);
  CHECK(worst <= dt);
  CHECK_REL(l.far_mean_speed, e.far_mean_speed, dt / e.far_max_time);
}

TEST_CASE("lammps experiments: isotropic compression of a periodic simple-cubic lattice, P = F_JKR(delta)/d^2") {
  DUSTCAKE_REQUIRE_LMP();
  // A 5x5x5 simple-cubic block at the equilibrium distance d0 = 2 r0 - delta0, periodic with edge 5 d0 (> 8 r0,
  // the runs' minimum edge): every
  // grain has 6 contacts and the box shrinks affinely, so the lattice stays perfect (no net force on any grain)
  // and the virial pressure is exactly 3 N d F(delta) / (3 N d^3) = F_JKR(2 r0 - d) / d^2 with
  // d(t) = d0 (1 - v t / L0). Both engines must give that at every sample (mean over the sample's steps).
  const Material m = find_material("silica-pd08");
  const auto pair = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  const double d0 = aggregate::contact_distance(m, r0, r0);
  const int n = 5;
  auto agg = aggregate::bonded_cubic_block(n, n, n, d0, r0, "silica-pd08");
  Eigen::Vector3d lo = agg.position[0], hi = agg.position[0];
  for (const auto& x : agg.position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  agg.periodic = {true, true, true};
  agg.box_lo = lo - Eigen::Vector3d::Constant(0.5 * d0);
  agg.box_hi = agg.box_lo + Eigen::Vector3d::Constant(n * d0);
  experiments::IsotropicSetup s;
  s.model = lammps_preset("pd08");
  s.edge_speed = 1.0;
  s.sample_steps = 20;
  s.max_filling_factor = 0.56;  // phi0 = pi/6 (2 r0/d0)^3 ~ 0.5236: compress by ~2 % in edge
  s.max_pressure = 1e11;
  const auto e = experiments::run_isotropic(agg, s, false);
  Dir dir("lattice_iso");
  const auto l = lammps::run_isotropic(agg, s, {}, dir.path);
  REQUIRE(e.samples.size() >= 5);
  REQUIRE(l.samples.size() >= 5);
  const double L0 = n * d0, dt = e.dt;
  CHECK_REL(l.dt, e.dt, 1e-12);
  // Per step k: the forces come from the positions of the previous step's box, d_{k-1} (both engines shrink
  // the box at the end of the step); the engine takes r_ij and V after the shrink, P = F(2 r0 - d_{k-1}) / d_k^2,
  // LAMMPS tallies r_ij inside the force loop and takes V after fix deform: P = F(2 r0 - d_{k-1}) d_{k-1} / d_k^3.
  // The two differ by d_{k-1}/d_k - 1 ~ v dt / L0 ~ 1.5e-5.
  auto analytic = [&](double t_end, bool lmp) {  // mean over the sample's steps ending at t_end
    double sum = 0;
    for (long k = 0; k < s.sample_steps; ++k) {
      const double t = t_end - static_cast<double>(k) * dt;
      const double d = d0 * (1.0 - s.edge_speed * t / L0), dm = d0 * (1.0 - s.edge_speed * (t - dt) / L0);
      sum += pair.jkr.force(2.0 * r0 - dm) * (lmp ? dm / (d * d * d) : 1.0 / (d * d));
    }
    return sum / static_cast<double>(s.sample_steps);
  };
  const std::size_t ns = std::min(e.samples.size(), l.samples.size());
  CHECK(ns == e.samples.size());
  CHECK(ns == l.samples.size());
  for (std::size_t k = 0; k < ns; ++k) {
    const auto& a = e.samples[k];
    const auto& b = l.samples[k];
    CHECK_REL(b.time, a.time, 1e-9);
    CHECK_REL(b.edge, a.edge, 1e-9);
    CHECK_REL(b.filling_factor, a.filling_factor, 1e-9);
    // The force law is the same JKR curve (delta > delta0 > 0 here) and a perfect lattice has no dynamics, so
    // only round-off separates each engine from its closed form (1e-9: F(delta) from a(delta) by a cubic root).
    CHECK_REL(a.pressure, analytic(a.time, false), 1e-9);
    CHECK_REL(b.pressure, analytic(b.time, true), 1e-9);
    CHECK_REL(b.pressure, a.pressure, 2.0 * s.edge_speed * dt / L0);
    CHECK_REL(b.coordination, 6.0, 1e-12);
    CHECK_REL(a.coordination, 6.0, 1e-12);
  }
  MESSAGE("lattice: " << ns << " samples, phi " << e.samples.front().filling_factor << " .. "
                      << e.samples.back().filling_factor << ", P up to " << e.samples.back().pressure << " Pa (engine) "
                      << l.samples.back().pressure << " Pa (lmp)");
  CHECK(l.stop_reason == e.stop_reason);
}

TEST_CASE("lammps experiments: collisions through run_collision: LAMMPS's undamped threshold, and refusals") {
  DUSTCAKE_REQUIRE_LMP();
  experiments::CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  s.model = lammps_preset("none");
  s.dt_fraction = 1.0 / 1000.0;  // LAMMPS detects contact at steps: the energy error ~ Fc v dt (test_end_to_end)
  const auto pair = experiments::collision_pair(s);
  const double v_s = contact::v_crit_energy(contact::cycle_energy_load_controlled(pair.jkr), pair.mu);
  Dir dir("collide_api");
  CHECK(lammps::run_collision(s, 0.7 * v_s, {}, dir.path + "/a").stuck);
  const auto b = lammps::run_collision(s, 1.5 * v_s, {}, dir.path + "/b");
  CHECK_FALSE(b.stuck);
  const double e_exp = std::sqrt(1.0 - 1.0 / (1.5 * 1.5));
  const double v = 1.5 * v_s, dt = engine_dt(s.model, s.dt_fraction);
  CHECK(std::abs(b.restitution - e_exp) <= 2.0 * pair.jkr.Fc * v * dt / (pair.mu * v * v * e_exp));
  s.target = experiments::Target::flat;
  CHECK_THROWS_AS(lammps::run_collision(s, 1.0, {}, dir.path + "/c"), InputError);
  s.target = experiments::Target::sphere;
  s.model[nbody::Kind::asperity] = "pd08";
  CHECK_THROWS_AS(lammps::run_collision(s, 1.0, {}, dir.path + "/d"), InputError);
}

TEST_CASE("lammps experiments: map_model lists what is substituted and what is refused") {
  nbody::ModelConfig def;  // jkr none wada wada wada none
  const auto a = lammps::map_model(def);
  CHECK(a.refused.empty());
  CHECK(a.substituted.size() == 4);  // normal jkr, rolling/sliding/twisting wada
  const auto b = lammps::map_model(lammps_preset("pd08"));
  CHECK(b.refused.empty());
  CHECK(b.substituted.empty());
  CHECK(b.mapping.damping == lammps::Damping::pd08);
  auto c = nbody::ModelConfig::normal_only();
  const auto cm = lammps::map_model(c);
  CHECK(cm.refused.size() == 2);  // rolling none, sliding none (twisting none maps to LAMMPS's none)
  CHECK(cm.mapping.twisting == lammps::Twisting::none);
  CHECK_THROWS_AS(lammps::deck_options(c, 0.02, true), InputError);
}
