// Side by side: the embedded engine with the lammps-2021 preset and the real lmp (LAMMPS 29 Sep 2021 -
// Update 2) on the same two-grain head-on collisions (docs/validation.md, "Embedded engine vs LAMMPS").
// Skipped with a message only when lmp is absent.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/mapping.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/lammps/runner.hpp"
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
constexpr double kLammpsDtFraction = 1.0 / 1000.0;  // lmp: dt = T/1000 (no event resolution there)
constexpr double kEngineDtFraction = 1.0 / 50.0;    // engine: its default, events resolved inside the step

lammps::CollideResult run_lmp(const std::string& name, double v, lammps::Damping damping) {
  const Material m = find_material("silica-pd08");
  lammps::DeckOptions o;
  o.mapping.damping = damping;
  o.dt_fraction = kLammpsDtFraction;
  lammps::CollideSpec c;
  c.velocity = v;
  c.target = lammps::CollideTarget::pair;
  const auto deck = lammps::build_collide_deck(lammps::two_grains("silica-pd08", r0, 0.2e-9), {m}, c, o);
  const std::string dir = test::probe_dir(name);
  lammps::write_deck(deck, dir);
  lammps::run_lammps(dir);
  auto r = lammps::analyse_collide(dir);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
  return r;
}

experiments::CollisionResult run_engine(double v, const std::string& damping) {
  experiments::CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = r0;
  nbody::apply_preset("lammps-2021", s.model);
  s.model[nbody::Kind::damping] = damping;
  s.dt_fraction = kEngineDtFraction;
  return experiments::simulate_collision(s, v);
}
}  // namespace

TEST_CASE("engine (lammps-2021) vs lmp: head-on velocity scan, same verdicts, same restitution") {
  DUSTCAKE_REQUIRE_LMP();
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  const auto& j = p.jkr;
  // E_cycle,LAMMPS from the JKR energy (PD08 eq. 4.16): formed at delta = 0, broken where F = -Fc.
  const double E_cycle = contact::elastic_energy(j.a0 * contact::x_max_tension(), j.a0, j.R, j.Fc) -
                         contact::elastic_energy(j.a0 * contact::x_snap_in(), j.a0, j.R, j.Fc);
  CHECK_PRINTED(E_cycle / (j.Fc * j.delta_c), 0.46201, 5);
  const double v_s = contact::v_crit_energy(E_cycle, p.mu);
  for (const double f : {0.5, 0.9, 1.1, 1.5, 3.0}) {
    const double v = f * v_s;
    CAPTURE(f);
    const auto L = run_lmp("scan", v, lammps::Damping::none);
    const auto E = run_engine(v, "none");
    const bool stick = f < 1.0;
    CHECK(L.verdict == (stick ? "stick" : "bounce"));
    CHECK(E.stuck == stick);
    if (stick) continue;
    const double e = std::sqrt(1.0 - 1.0 / (f * f));  // 1/2 mu v_out^2 = 1/2 mu v^2 - E_cycle
    // Tolerance. lmp samples the force jumps at its steps: formation within v dt of touching on F ~ -(8/9) Fc
    // and rupture up to one step beyond delta_p at F ~ -Fc, |dE| <= 2 Fc v dt, so e moves by at most
    // 2 Fc v dt / (mu v^2 e). The engine resolves both events exactly in energy; its Verlet error at T/50
    // is ~ (dt/T)^2 = 4e-4 of the pair energy, below 1e-3 in e (docs/validation.md).
    const double tol_L = 2.0 * j.Fc * v * kLammpsDtFraction * p.period / (p.mu * v * v * e);
    const double tol_E = 1e-3;
    INFO("v = " << v << " m/s: e_lmp = " << L.restitution << ", e_engine = " << E.restitution << ", closed form "
                << e << "; tol lmp " << tol_L << ", engine " << tol_E);
    CHECK(std::abs(L.restitution - e) <= tol_L);
    CHECK(std::abs(E.restitution - e) <= tol_E);
    CHECK(std::abs(L.restitution - E.restitution) <= tol_L + tol_E);
    // The sticking velocity each engine implies, v sqrt(1 - e^2) = sqrt(2 E_cycle / mu):
    MESSAGE("v/v_s = " << f << ": v_stick from e: lmp " << v * std::sqrt(1.0 - L.restitution * L.restitution)
                       << " m/s, engine " << v * std::sqrt(1.0 - E.restitution * E.restitution)
                       << " m/s, sqrt(2 E_cycle/mu) = " << v_s << " m/s");
  }
}

TEST_CASE("engine (lammps-2021) vs lmp: with PD08 damping (`damping velocity`) the bounce agrees too") {
  DUSTCAKE_REQUIRE_LMP();
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  const double v_s = contact::v_crit_energy(contact::cycle_energy_load_controlled(p.jkr), p.mu);
  const double v = 1.5 * v_s;
  const auto L = run_lmp("damped", v, lammps::Damping::pd08);
  const auto E = run_engine(v, "pd08");
  REQUIRE(L.verdict == "bounce");
  REQUIRE_FALSE(E.stuck);
  const double e_undamped = std::sqrt(1.0 - 1.0 / 2.25);
  const double tol_L = 2.0 * p.jkr.Fc * v * kLammpsDtFraction * p.period / (p.mu * v * v * e_undamped);
  INFO("e_lmp = " << L.restitution << ", e_engine = " << E.restitution << ", undamped " << e_undamped);
  CHECK(E.restitution < e_undamped);  // the damping does dissipate ...
  CHECK(std::abs(L.restitution - E.restitution) <= tol_L + 1e-3);  // ... the same in both
}

namespace {
struct ShearRun {
  double dv_max = 0, dw_max = 0, dx_max = 0, w_max = 0;
  nbody::Energies energies;
};
// Two grains in contact at the equilibrium overlap delta0 (F_ne = 0), grain 1 given (0, vt, 0) and spin
// (0, 0, w0), grain 2 the opposite; run n steps at the same dt on lmp and on the engine, compare every 100.
// skin: lmp's neighbour skin [m]; 4 um means no neighbour rebuild during the run (see the last subcase).
ShearRun shear_run(double vt, double w0, double skin = 4e-6) {
  const Material m = find_material("silica-pd08");
  lammps::MappingOptions mo;
  mo.damping = lammps::Damping::none;
  const auto c = lammps::map_pair(m, r0, m, r0, mo);
  const auto& j = c.pair.jkr;
  const double d = 2 * r0 - j.delta0;
  const double dt = c.pair.period / 50.0;
  const int n = 2000, every = 100;
  using lammps::fmt;
  std::string in = test::probe_preamble(1, 1e-5);
  in += test::probe_atom(1, 0, 0, 0) + test::probe_atom(1, d, 0, 0);
  in += "set group all diameter " + fmt(2 * r0) + " density " + fmt(m.density) + "\n";
  in += "set atom 1 vx 0 vy " + fmt(vt) + " vz 0\nset atom 2 vx 0 vy " + fmt(-vt) + " vz 0\n";
  in += "set atom 1 omega 0 0 " + fmt(w0) + "\nset atom 2 omega 0 0 " + fmt(-w0) + "\n";
  in += "pair_style granular\npair_coeff * * " + c.coefficient_args() + "\n";
  in += "neighbor " + fmt(skin) + " bin\nneigh_modify delay 0 every 1 check yes\ntimestep " + fmt(dt) + "\n";
  in += "fix nve all nve/sphere\ncompute om all property/atom omegaz\n";
  in += "fix out all print " + std::to_string(every) + " \"$(step) $(vy[1]) $(c_om[1]) $(x[2])\" file probe.out "
        "screen no title \"# step vy1 wz1 x2\"\n";
  in += "run " + std::to_string(n) + "\n";
  const auto t = test::run_probe("shear", in);
  REQUIRE(t.rows.size() == static_cast<std::size_t>(n / every + 1));

  aggregate::Aggregate agg;
  agg.position = {Eigen::Vector3d::Zero(), Eigen::Vector3d(d, 0, 0)};
  agg.radius = {r0, r0};
  agg.material = {0, 0};
  agg.materials = {"silica-pd08"};
  agg.contacts = {{0, 1}};
  nbody::EngineOptions opt;
  nbody::apply_preset("lammps-2021", opt.model);
  opt.model[nbody::Kind::damping] = "none";
  opt.dt = dt;
  nbody::System sys(agg, opt);
  sys.set_velocity(0, Eigen::Vector3d(0, vt, 0));
  sys.set_velocity(1, Eigen::Vector3d(0, -vt, 0));
  sys.set_angular_velocity(0, Eigen::Vector3d(0, 0, w0));
  sys.set_angular_velocity(1, Eigen::Vector3d(0, 0, -w0));
  sys.refresh_forces();
  ShearRun r;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    if (k > 0) sys.run(every);
    const auto& row = t.rows[k];
    r.w_max = std::max(r.w_max, std::abs(row[2]));
    r.dv_max = std::max(r.dv_max, std::abs(sys.velocities()[0].y() - row[1]));
    r.dw_max = std::max(r.dw_max, std::abs(sys.angular_velocities()[0].z() - row[2]));
    r.dx_max = std::max(r.dx_max, std::abs(sys.positions()[1].x() - row[3]));
  }
  r.energies = sys.energies();
  return r;
}
}  // namespace

TEST_CASE("engine (lammps-2021) vs lmp: capped sliding and capped rolling follow lmp step by step") {
  DUSTCAKE_REQUIRE_LMP();
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  // No events (the contact never breaks), the same dt and velocity Verlet in both: the trajectories must
  // coincide up to round-off and the details in which the implementations differ (LAMMPS skips the frame
  // update when the normal part of a history is below 1e-10 of its cap). Allowed: 1e-9 of the velocity
  // scales and of delta0 after 2000 steps (measured: <= 1e-12).
  SUBCASE("sliding: opposite tangential velocities +-1 m/s, the pair orbits (rotating tangent plane)") {
    const double vt = 1.0;  // fast enough to slide: the spring force 2 v_t k_s / omega_s exceeds mu_s 2 Fc
    const auto r = shear_run(vt, 0.0);
    MESSAGE("sliding: max |dv_y| = " << r.dv_max / vt << " v_t, |dw_z| = " << r.dw_max / r.w_max
                                     << " max|w|, |dx| = " << r.dx_max / p.jkr.delta0 << " delta0; slip work "
                                     << r.energies.dissipated.sliding << " J");
    CHECK(r.energies.dissipated.sliding > 0.0);  // the cap was reached
    CHECK(r.dv_max <= 1e-9 * vt);
    CHECK(r.dw_max <= 1e-9 * r.w_max);
    CHECK(r.dx_max <= 1e-9 * p.jkr.delta0);
  }
  SUBCASE("rolling: opposite spins 1e6 rad/s about z, no orbit") {
    const auto r = shear_run(0.0, 1e6);
    MESSAGE("rolling: max |dw_z| = " << r.dw_max / r.w_max << " max|w|; slip work " << r.energies.dissipated.rolling
                                     << " J");
    CHECK(r.energies.dissipated.rolling > 0.0);  // the cap was reached
    CHECK(r.dw_max <= 1e-9 * r.w_max);
    CHECK(r.dx_max <= 1e-9 * p.jkr.delta0);
  }
  SUBCASE("sliding and rolling together: +-1 m/s and +-1e6 rad/s, the rolling history in a rotating frame") {
    const double vt = 1.0;
    const auto r = shear_run(vt, 1e6);
    // LAMMPS trap (found here, docs/lammps.md trap 12): with a small skin (1e-7 m) lmp rebuilds its neighbour
    // list while the pair orbits, and after a rebuild at step ~1000 its rolling torque jumps: w_z departs from
    // the engine by > 1 % of max|w| while v_y (normal and sliding forces) still agrees to 1e-12. With no
    // rebuild (skin 4 um) the runs coincide. The engine keeps its contact state across rebuilds.
    const auto rebuilt = shear_run(vt, 1e6, 1e-7);
    MESSAGE("both, skin 1e-7 m: |dv_y| = " << rebuilt.dv_max / vt << " v_t, |dw_z| = " << rebuilt.dw_max / rebuilt.w_max
                                           << " max|w|");
    CHECK(rebuilt.dv_max <= 1e-9 * vt);
    CHECK(rebuilt.dw_max > 1e-3 * rebuilt.w_max);
    MESSAGE("both: max |dv_y| = " << r.dv_max / vt << " v_t, |dw_z| = " << r.dw_max / r.w_max
                                  << " max|w|, |dx| = " << r.dx_max / p.jkr.delta0 << " delta0");
    CHECK(r.energies.dissipated.sliding > 0.0);
    CHECK(r.energies.dissipated.rolling > 0.0);
    CHECK(r.dv_max <= 1e-9 * vt);
    CHECK(r.dw_max <= 1e-9 * r.w_max);
    CHECK(r.dx_max <= 1e-9 * p.jkr.delta0);
  }
}
