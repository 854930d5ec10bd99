// End to end: export a deck with dustcake, run the real lmp through dustcake's runner, parse its output.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/mapping.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/lammps/runner.hpp"
#include "lammps/lammps_probe.hpp"
#include "support/approx.hpp"

using namespace dustcake;

namespace {
constexpr double r0 = 0.6e-6;

lammps::CollideResult collide(const std::string& name, double v, double dt_fraction, bool wall = false) {
  const Material m = find_material("silica-pd08");
  lammps::DeckOptions o;
  o.mapping.damping = lammps::Damping::none;
  o.dt_fraction = dt_fraction;
  lammps::CollideSpec c;
  c.velocity = v;
  c.target = wall ? lammps::CollideTarget::wall : lammps::CollideTarget::pair;
  aggregate::Aggregate agg = lammps::two_grains("silica-pd08", r0, 0.2e-9);
  if (wall) {
    agg.position.pop_back();
    agg.radius.pop_back();
    agg.material.pop_back();
    c.wall_gap = 0.2e-9;
  }
  const auto deck = lammps::build_collide_deck(agg, {m}, c, o);
  const std::string dir = test::probe_dir(name);
  lammps::write_deck(deck, dir);
  lammps::run_lammps(dir);
  auto r = lammps::analyse_collide(dir);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
  return r;
}
}  // namespace

TEST_CASE("lammps end to end: two-grain collide deck, stick below and bounce above LAMMPS's threshold") {
  DUSTCAKE_REQUIRE_LMP();
  const Material m = find_material("silica-pd08");
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  // Undamped LAMMPS rules: formed at delta = 0, broken at -delta_p, so 1/2 mu v_s^2 = lammps_cycle_energy.
  const double E = contact::cycle_energy_load_controlled(p.jkr);
  const double v_s = std::sqrt(2.0 * E / p.mu);
  const double dtf = 1.0 / 1000.0;  // dt = T/1000: the contact forms within v dt of touching (see below)
  SUBCASE("0.7 v_s sticks") {
    const auto r = collide("stick", 0.7 * v_s, dtf);
    CHECK(r.verdict == "stick");
    CHECK(r.restitution == 0.0);
    CHECK(r.max_overlap > p.jkr.delta0);
  }
  SUBCASE("1.5 v_s bounces with e = sqrt(1 - (v_s/v)^2)") {
    const double v = 1.5 * v_s;
    const auto r = collide("bounce", v, dtf);
    REQUIRE(r.verdict == "bounce");
    const double e = std::sqrt(1.0 - (v_s / v) * (v_s / v));
    // Energy error of the step-sampled contact: formation at some delta_f in [0, v dt) on the branch where
    // F ~ -(8/9) Fc, and up to one step at F ~ -Fc beyond the last sampled contact before rupture:
    // |dE| <= 2 Fc v dt; e changes by dE / (mu v^2 e). Velocity Verlet's own error ~ (dt/T)^2 is negligible.
    const double dt = dtf * p.period;
    const double tol_e = 2.0 * p.jkr.Fc * v * dt / (p.mu * v * v * e);
    INFO("v_s = " << v_s << " m/s, e = " << r.restitution << " expected " << e << " +- " << tol_e);
    CHECK(std::abs(r.restitution - e) <= tol_e);
    CHECK(r.contact_time > 0);
  }
}

TEST_CASE("lammps end to end: a grain onto a (frozen) wall grain: stick below, bounce above the threshold") {
  DUSTCAKE_REQUIRE_LMP();
  const Material m = find_material("silica-pd08");
  // The deck's wall is a frozen wall grain of radius 1e-4 m (PD08): JKR with R_eff = r R_w/(r + R_w), and an
  // immovable partner, so the energy balance uses the grain's own mass.
  const auto p = contact::pair_properties(m, r0, m, 1e-4);
  const double mass = contact::sphere_mass(r0, m.density);
  const double E = contact::cycle_energy_load_controlled(p.jkr);
  const double v_s = std::sqrt(2.0 * E / mass);
  const double dtf = 1.0 / 1000.0;
  const double v = 2.0 * v_s;
  CHECK(collide("wallstick", 0.7 * v_s, dtf, true).verdict == "stick");
  const auto r = collide("wallbounce", v, dtf, true);
  REQUIRE(r.verdict == "bounce");
  const double e = std::sqrt(1.0 - 0.25);
  // Same bound as for two grains; dt is the deck's, T/1000 of the shortest period (the grain-wall pair's,
  // 2 pi sqrt(m/k_n) with the grain mass).
  const double dt = dtf * 2.0 * M_PI * std::sqrt(mass / p.jkr.k_n);
  const double tol_e = 2.0 * p.jkr.Fc * v * dt / (mass * v * v * e);
  INFO("e = " << r.restitution << " expected " << e << " +- " << tol_e);
  CHECK(std::abs(r.restitution - e) <= tol_e);
}

TEST_CASE("lammps end to end: LAMMPS's own error text becomes the dustcake::Error message") {
  DUSTCAKE_REQUIRE_LMP();
  const std::string dir = test::probe_dir("error");
  io::write_file_atomic(dir + "/in.dustcake", "units si\natom_style sphere\nfoo_bar_command 1 2\n");
  try {
    lammps::run_lammps(dir);
    FAIL("no exception");
  } catch (const Error& e) {
    const std::string msg = e.what();
    CHECK(msg.find("ERROR: Unknown command: foo_bar_command 1 2") != std::string::npos);
    CHECK(msg.find("exit 1") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

// Open MPI failing to start (its singleton MPI_Init could not fork its daemon; seen once on the loaded CI machine): the
// run is launched again; a LAMMPS error after the banner, or a failure that is not Open MPI's start, is not.
TEST_CASE("lammps runner: a failed Open MPI start is launched again, at most three times in all") {
  const std::string ompi =
      "  ompi_mpi_init: ompi_rte_init failed\n  --> Returned \"Unable to start a daemon on the local node\" (-127) "
      "instead of \"Success\" (0)\n*** An error occurred in MPI_Init\n";
  CHECK(lammps::mpi_start_failed(ompi));
  CHECK(lammps::mpi_start_failed("[vm:1] [[INVALID],INVALID] ORTE_ERROR_LOG: orte_init failed\n"));
  CHECK_FALSE(lammps::mpi_start_failed("LAMMPS (29 Sep 2021 - Update 2)\nERROR: Unknown command: x\n"));
  CHECK_FALSE(lammps::mpi_start_failed("LAMMPS (29 Sep 2021)\n" + ompi));  // LAMMPS had started: not a start failure
  CHECK_FALSE(lammps::mpi_start_failed(""));

  const std::string dir = test::probe_dir("mpi_start");
  io::write_file_atomic(dir + "/in.dustcake", "units si\n");
  // A stand-in for lmp: fails like Open MPI's start for the first `fails` launches (counted in a file), then runs.
  const auto fake = [&](int fails) {
    const std::string script = dir + "/fake_lmp.sh";
    io::write_file_atomic(script, "#!/bin/sh\nn=$(cat count 2>/dev/null || echo 0)\nn=$((n + 1))\necho $n > count\n"
                                  "if [ $n -le " + std::to_string(fails) + " ]; then\n  echo '  ompi_mpi_init: "
                                  "ompi_rte_init failed'\n  echo '*** An error occurred in MPI_Init'\n  exit 1\nfi\n"
                                  "echo 'LAMMPS (fake)'\nexit 0\n");
    std::filesystem::permissions(script, std::filesystem::perms::owner_all);
    std::filesystem::remove(dir + "/count");
    lammps::RunOptions o;
    o.lmp = script;
    return o;
  };
  const auto launches = [&] { return std::stoi(io::read_file(dir + "/count")); };
  {
    const auto r = lammps::run_lammps(dir, fake(1));
    CHECK(r.exit_code == 0);
    CHECK(r.start_retries == 1);
    CHECK(launches() == 2);
    CHECK(r.screen.find("LAMMPS (fake)") != std::string::npos);
  }
  {
    const auto r = lammps::run_lammps(dir, fake(2));
    CHECK(r.start_retries == 2);
    CHECK(launches() == 3);
  }
  // Three failed starts: the error, with Open MPI's text, after the third launch.
  const auto o = fake(5);
  CHECK_THROWS_WITH_AS(lammps::run_lammps(dir, o), doctest::Contains("ompi_rte_init failed"), Error);
  CHECK(launches() == 3);
  std::filesystem::remove_all(dir);
}

TEST_CASE("lammps end to end: wave along a chain and compression of a small block run and parse") {
  DUSTCAKE_REQUIRE_LMP();
  const Material m = find_material("silica-pd08");
  const auto p = contact::pair_properties(m, r0, contact::Geometry::sphere_sphere);
  SUBCASE("wave: 30-grain chain") {
    const auto agg = lammps::chain("silica-pd08", r0, 30);
    lammps::WaveSpec w;
    w.push_force = 0.1 * p.jkr.Fc;
    const auto deck = lammps::build_wave_deck(agg, {m}, w);
    const std::string dir = test::probe_dir("wave");
    lammps::write_deck(deck, dir);
    lammps::run_lammps(dir);
    const auto res = lammps::analyse_wave(dir);
    CHECK(res.n_arrived == 30);
    const double c = contact::chain_sound_speed(0, r0, p.jkr.delta0, p.jkr.k_n, contact::sphere_mass(r0, m.density));
    MESSAGE("LAMMPS chain front speed " << res.sound_speed << " m/s, PD08 eq. 4.29 (n -> inf) " << c << " m/s");
    // The arrival (|d| > 0.1 delta0) of a step-force front moves at the long-wavelength speed up to discreteness
    // corrections ~ n^(-2/3); the dump interval T/5 ~ one grain's transit time gives each arrival a jitter of one
    // frame, i.e. ~3 % of the 28-grain fit window: tolerance 3 %.
    CHECK_REL(res.sound_speed, c, 0.03);
    // The same deck on 2 MPI ranks (comm_style tiled, newton off: trap 9) gives the same arrivals: force sums
    // are reordered across ranks (1e-16 relative), which can move at most a borderline arrival by one frame.
    lammps::RunOptions two;
    two.ranks = 2;
    lammps::run_lammps(dir, two);
    const auto res2 = lammps::analyse_wave(dir);
    REQUIRE(res2.arrivals.rows.size() == res.arrivals.rows.size());
    int differ = 0;
    for (std::size_t k = 0; k < res.arrivals.rows.size(); ++k) differ += res.arrivals.rows[k][3] != res2.arrivals.rows[k][3];
    CHECK(differ <= 1);
    CHECK_REL(res2.sound_speed, res.sound_speed, 0.005);
    std::filesystem::remove_all(dir);
  }
  SUBCASE("compress: 3x3x3 block, 2 % strain") {
    const auto agg = lammps::cubic_block("silica-pd08", r0, 3, 3, 3);
    lammps::CompressSpec cs;
    cs.strain = 0.02;
    const auto deck = lammps::build_compress_deck(agg, {m}, cs);
    const std::string dir = test::probe_dir("compress");
    lammps::write_deck(deck, dir);
    lammps::run_lammps(dir);
    const auto t = lammps::analyse_compress(dir);
    const auto& last = t.rows.back();
    const std::string csv = t.to_csv();
    MESSAGE("last row: " << csv.substr(csv.rfind('\n', csv.size() - 2) + 1));
    CHECK_REL(last[t.column("strain")], 0.02, 0.01);
    // Momentum balance of the cake: int (F_top - F_bottom) dt = change of the cake's momentum, which is
    // < 27 m x 0.05 m/s ~ 3e-15 N s against int F_top dt ~ 1e-10 N s here. The means of the samples (every 10
    // steps, forces vary on T = 50 steps) carry a sampling error of ~1 %: tolerance 3 %.
    double ft = 0, fb = 0, fmax = 0;
    for (const auto& row : t.rows) {
      ft += row[t.column("F_top")];
      fb += row[t.column("F_bottom")];
      fmax = std::max(fmax, row[t.column("F_top")]);
    }
    CHECK(fmax > 100 * p.jkr.Fc);  // the piston really loads the cake
    CHECK_REL(fb, ft, 0.03);
    if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
  }
}
