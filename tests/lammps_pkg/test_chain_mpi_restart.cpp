// pair_style dustcake against the embedded engine beyond two grains on one rank: the 50-grain chain (equal to
// 1e-12), newton off and two MPI ranks (the contact history and the event take-backs cross ranks), and a
// restart in the middle of a run (the contact history through NEIGH_HISTORY and the tallies).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using Eigen::Vector3d;

namespace {
constexpr double r0 = 0.6e-6;

contact::PairProperties silica_pair() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
}

double engine_dt(const test::PkgSetup& s) {
  auto sys = test::make_engine(s);
  return sys.dt();
}

// The chain of experiments::simulate_chain: 50 grains along x at 2 r0 - delta0, the first pushed 0.1 delta0 into it.
test::PkgSetup chain(int n) {
  const auto p = silica_pair();
  test::PkgSetup s;
  s.name = "chain";
  const double spacing = 2 * r0 - p.jkr.delta0;
  s.grains.resize(n);
  for (int k = 0; k < n; ++k) s.grains[k].x = Vector3d(k * spacing, 0, 0);
  s.grains[0].x.x() += 0.1 * p.jkr.delta0;
  s.skin = 0.12 * r0;
  s.dt = engine_dt(s);
  const double c = contact::chain_sound_speed(0, r0, p.jkr.delta0, p.jkr.k_n,
                                              contact::sphere_mass(r0, s.material.density));
  s.steps = static_cast<long>(2.5 * (n - 1) * spacing / c / s.dt);
  s.every = 25;  // compared every 25 steps (a difference, once there, does not go away)
  return s;
}

test::PkgSetup oblique() {
  test::PkgSetup s;
  s.name = "oblique-mpi";
  s.model[nbody::Kind::damping] = "pd08";
  s.model[nbody::Kind::asperity] = "pd08";
  s.skin = 0.12 * r0;
  s.grains.resize(2);
  s.dt = engine_dt(s);
  const double v = 1.1;
  s.grains[0].x = Vector3d(-r0 - 2 * v * s.dt, -0.3 * r0, 0);
  s.grains[1].x = Vector3d(r0 + 2 * v * s.dt, 0.3 * r0, 0.05 * r0);
  s.grains[0].v = Vector3d(v, 0.1 * v, 0);
  s.grains[1].v = Vector3d(-v, -0.1 * v, 0.02 * v);
  s.grains[0].w = Vector3d(2e5, -1e5, 3e5);
  s.grains[1].w = Vector3d(-1e5, 4e5, -2e5);
  s.steps = 1500;
  return s;
}

void report(const test::TraceDiff& d, const std::string& what) {
  MESSAGE(what << ": " << d.steps_compared << " steps; max |LAMMPS - engine|: x " << d.x << " delta0, v " << d.v
               << ", omega " << d.w << ", F " << d.F << ", T " << d.T << " (of each maximum)");
}

void check_equal(const test::TraceDiff& d, double tol) {
  CHECK(d.x <= tol);
  CHECK(d.v <= tol);
  CHECK(d.w <= tol);
  CHECK(d.F <= tol);
  CHECK(d.T <= tol);
  for (int c = 0; c < 12; ++c) CHECK(d.tally[c] <= tol);
  for (int c = 12; c < 16; ++c) CHECK(d.tally[c] == 0.0);
  CHECK(d.contact_count_mismatch == 0);
}
// A grain rolling round a fixed one (rolling spring at its cap, sliding and twisting loaded): the restart tests.
test::PkgSetup rolling_setup(const std::string& name, long steps) {
  const auto p = silica_pair();
  test::PkgSetup s;
  s.name = name;
  s.skin = 0.12 * r0;
  s.grains.resize(2);
  s.grains[0].prescribed = true;
  s.grains[1].x = Eigen::Vector3d(2 * r0 - p.jkr.delta0, 0, 0);
  s.grains[1].fext = Eigen::Vector3d(0, 3 * p.k_r * p.jkr.R * p.xi_roll / r0, 0);
  s.grains[1].w = Eigen::Vector3d(3e4, 0, 0);  // and some twist
  s.dt = engine_dt(s);
  s.steps = steps;
  return s;
}

/// The second half of a restart test: a new lmp reads `rfile` (`after_read`: commands right after read_restart)
/// and runs `steps` more with the set-up's fixes and outputs; its dump and tallies.
std::pair<std::vector<std::vector<std::array<double, 18>>>, std::vector<std::array<double, 16>>> run_from_restart(
    const test::PkgSetup& s, const std::string& rfile, const std::string& after_read, long steps, const std::string& lmp,
    const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-" + std::to_string(::getpid()) + "-" + tag);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string in = "read_restart " + rfile + "\n" + after_read;
  in += "neighbor " + lammps::fmt(s.skin) + " bin\nneigh_modify delay 0 every 1 check yes\n";
  in += "group walls id 1\ngroup free id 2\nfix nve free nve/sphere\nfix walls walls nve/noforce\n";
  in += "fix ext2 free addforce " + lammps::fmt(s.grains[1].fext.x()) + " " + lammps::fmt(s.grains[1].fext.y()) + " " +
        lammps::fmt(s.grains[1].fext.z()) + "\n";
  in += test::output_commands() + "thermo 0\nrun " + std::to_string(steps) + "\n";
  io::write_file_atomic((dir / "in.pkg").string(), in);
  lammps::RunOptions ro;
  ro.lmp = lmp;
  lammps::run_lammps(dir.string(), ro, "in.pkg");
  auto B = test::read_dump((dir / "traj.dump").string(), 2);
  auto Bt = test::read_tallies((dir / "tallies.out").string());
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
  return {std::move(B), std::move(Bt)};
}

}  // namespace

TEST_CASE("pair dustcake vs engine: a 50-grain chain wave, equal to 1e-12") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  auto s = chain(50);
  const auto E = test::run_engine_trace(s);
  // the pulse reaches the last grain within the run (it is a real wave, not a chain at rest)
  double v_last = 0;
  for (const auto& fr : E.atoms) v_last = std::max(v_last, std::abs(fr[49][3]));
  REQUIRE(v_last > 0.0);
  SUBCASE("1 rank, newton on") {
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto d = test::compare(L, E, p.jkr.delta0);
    report(d, "chain, 1 rank");
    check_equal(d, 1e-12);
  }
  SUBCASE("1 rank, newton off") {
    s.newton = false;
    s.name = "chain-noff";
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto d = test::compare(L, E, p.jkr.delta0);
    report(d, "chain, newton off");
    check_equal(d, 1e-12);
  }
  SUBCASE("2 ranks (the chain cut between two grains in contact), newton on and off") {
    for (const bool newton : {true, false}) {
      CAPTURE(newton);
      s.newton = newton;
      s.ranks = 2;
      s.name = newton ? "chain-2" : "chain-2-noff";
      const auto L = test::run_pkg_lmp(s, lmp);
      const auto d = test::compare(L, E, p.jkr.delta0);
      report(d, newton ? "chain, 2 ranks, newton on" : "chain, 2 ranks, newton off");
      check_equal(d, 1e-12);
    }
  }
}

TEST_CASE("pair dustcake vs engine: events across two ranks (the grains on different ranks)") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  auto s = oblique();
  const auto E = test::run_engine_trace(s);
  for (const bool newton : {true, false}) {
    CAPTURE(newton);
    s.newton = newton;
    s.ranks = 2;
    s.name = newton ? "oblique-2" : "oblique-2-noff";
    const auto L = test::run_pkg_lmp(s, lmp);
    const auto d = test::compare(L, E, p.jkr.delta0);
    report(d, newton ? "oblique collision, 2 ranks, newton on" : "oblique collision, 2 ranks, newton off");
    check_equal(d, 1e-10);
    CHECK(L.tallies.back()[12] == 1);  // formed once and broke once, with asperities, on both ranks' pair copy
    CHECK(L.tallies.back()[13] == 1);
  }
}

TEST_CASE("pair dustcake vs engine: the time step's round-off (nve/sphere's dt/(2m) against the engine's (dt/2)/m)") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // fix nve/sphere kicks with (dt/2)/m and ((dt/2)/0.4)/(r^2 m), the engine with (dt/2)(1/m) and
  // (dt/2)(1/(0.4 m r^2)). At the engine's own dt for silica 0.6 um these happen to round alike and the runs
  // agree bit for bit; at the dt chosen here they do not, and the difference that grows from one ulp per
  // kick is what the 1e-10 bound has to cover (the control: it is not zero).
  const auto p = silica_pair();
  auto s = oblique();
  s.name = "oblique-dt";
  const double m = contact::sphere_mass(r0, s.material.density), I = 0.4 * m * r0 * r0;
  const double dt0 = s.dt;
  for (int k = 0; k < 1000; ++k) {
    const double dt = dt0 * (0.9 + 1e-3 * k), h = 0.5 * dt;
    if (h / m != h * (1.0 / m) && (h / 0.4) / (r0 * r0 * m) != h * (1.0 / I)) {
      s.dt = dt;
      break;
    }
  }
  REQUIRE(s.dt != dt0);
  s.grains[0].x = Vector3d(-r0 - 2 * 1.1 * s.dt, -0.3 * r0, 0);
  s.grains[1].x = Vector3d(r0 + 2 * 1.1 * s.dt, 0.3 * r0, 0.05 * r0);
  const auto E = test::run_engine_trace(s);
  const auto L = test::run_pkg_lmp(s, lmp);
  const auto d = test::compare(L, E, p.jkr.delta0);
  report(d, "oblique collision at dt = " + std::to_string(s.dt / dt0) + " x the engine's");
  CHECK(d.worst() > 0.0);
  check_equal(d, 1e-10);
}

TEST_CASE("pair dustcake: a restart carries the contact history and the tallies") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto p = silica_pair();
  // A grain rolling round a fixed one (rolling spring at its cap, sliding and twisting loaded). LAMMPS
  // recomputes the forces at the set-up of every run (as the engine's refresh_forces), so the reference is
  // `run N` + `run N` in one lmp; the restart (write_restart after N, a new lmp that reads it and runs N)
  // must give the same run bit for bit. An uninterrupted `run 2N` differs by the set-up recomputation
  // (pointer updates landing on the caps again: round-off), reported and bounded.
  const long N = 4000;
  const test::PkgSetup s = rolling_setup("restart", 2 * N);
  const auto whole = test::run_pkg_lmp(s, lmp);
  auto two = s;
  two.name = "restart-two-runs";
  two.run_command = "run " + std::to_string(N) + "\nrun " + std::to_string(N);
  const auto twice = test::run_pkg_lmp(two, lmp);
  REQUIRE(twice.atoms.size() == static_cast<std::size_t>(2 * N + 1));
  REQUIRE(whole.tallies[N][6] > 0.0);  // rolling at its cap before the restart
  // first half, then the restart file
  auto first = s;
  first.name = "restart-a";
  first.steps = N;
  const std::string rfile = (std::filesystem::temp_directory_path() /
                             ("dustcake-pkg-" + std::to_string(::getpid()) + "-state.restart")).string();
  first.run_command = "run " + std::to_string(N) + "\nwrite_restart " + rfile;
  const auto A = test::run_pkg_lmp(first, lmp);
  // second half: read_restart brings the atoms, pair_style/pair_coeff, the contact history and the tallies
  const auto [B, Bt] = run_from_restart(s, rfile, "atom_modify sort 0 0\ncomm_modify vel yes\n", N, lmp, "restart-b");
  std::filesystem::remove(rfile);
  REQUIRE(A.atoms.size() == static_cast<std::size_t>(N + 1));
  REQUIRE(B.size() == static_cast<std::size_t>(N + 1));
  REQUIRE(Bt.size() == static_cast<std::size_t>(N + 1));
  long differ = 0;
  std::string first_diff;
  // (step N itself: the dump of the two-run deck holds the end of the first run, the restart's its set-up
  // recomputation, so forces and spring energies are compared from the next step on)
  for (long k = 0; k <= N; ++k) {
    for (int c = 0; c < 18; ++c)
      if ((k > 0 || c < 9) && B[k][1][c] != twice.atoms[N + k][1][c] && ++differ == 1)
        first_diff = "step +" + std::to_string(k) + " atom column " + std::to_string(c);
    for (int c = 4; c < 16; ++c)
      if (k > 0 && Bt[k][c] != twice.tallies[N + k][c] && ++differ == 1)
        first_diff = "step +" + std::to_string(k) + " tally " + std::to_string(c);
  }
  for (int c = 4; c < 16; ++c) CHECK(Bt[0][c] == twice.tallies[N][c]);  // the tallies came back
  INFO("first difference: " << first_diff);
  CHECK(differ == 0);  // restart = continuing in the same process, bit for bit
  double dx = 0, dv = 0, dw = 0, vmax = 0, wmax = 0;
  for (long k = 0; k <= N; ++k) {
    const auto& b = twice.atoms[N + k][1];
    const auto& w = whole.atoms[N + k][1];
    for (int c = 0; c < 3; ++c) {
      dx = std::max(dx, std::abs(b[c] - w[c]) / p.jkr.delta0);
      dv = std::max(dv, std::abs(b[3 + c] - w[3 + c]));
      dw = std::max(dw, std::abs(b[6 + c] - w[6 + c]));
      vmax = std::max(vmax, std::abs(w[3 + c]));
      wmax = std::max(wmax, std::abs(w[6 + c]));
    }
  }
  MESSAGE("two runs vs one over the last " << N << " steps: x " << dx << " delta0, v " << dv / vmax << ", omega "
                                            << dw / wmax << " (the set-up recomputation at step N)");
  CHECK(dx <= 1e-9);
  CHECK(dv <= 1e-9 * vmax);
  CHECK(dw <= 1e-9 * wmax);
  CHECK(Bt.back()[15] == 1);  // the contact survived the restart
}

TEST_CASE("pair dustcake: fix dustcake/resume continues a restart as the run that wrote it, bit for bit") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  // The rolling grain of the test above. With fix dustcake/resume in both runs (the same ID) the restart carries
  // the forces and the set-up of the run that reads it leaves the contact history as written: the second half
  // equals the uninterrupted `run 2N` bit for bit (without the fix it differs by the set-up recomputation).
  const long N = 4000;
  test::PkgSetup s = rolling_setup("resume", 2 * N);
  s.lammps_extra = "fix dcresume all dustcake/resume\n";
  const auto whole = test::run_pkg_lmp(s, lmp);
  REQUIRE(whole.tallies[N][6] > 0.0);  // rolling at its cap at the restart
  auto first = s;
  first.name = "resume-a";
  first.steps = N;
  const std::string rfile = (std::filesystem::temp_directory_path() /
                             ("dustcake-pkg-" + std::to_string(::getpid()) + "-resume.restart")).string();
  first.run_command = "run " + std::to_string(N) + "\nwrite_restart " + rfile;
  const auto A = test::run_pkg_lmp(first, lmp);
  REQUIRE(A.atoms.size() == static_cast<std::size_t>(N + 1));
  const auto [B, Bt] = run_from_restart(s, rfile, "comm_modify vel yes\nfix dcresume all dustcake/resume\n", N, lmp, "resume-b");
  std::filesystem::remove(rfile);
  REQUIRE(B.size() == static_cast<std::size_t>(N + 1));
  REQUIRE(Bt.size() == static_cast<std::size_t>(N + 1));
  long differ = 0;
  std::string first_diff;
  // Every step from the restart's on: positions, velocities, spins, forces, torques, contacts (0..15; 16, 17 are
  // the per-atom formed/broken counts since the run began; at the restart's own step the forces, torques and
  // energies 0..3 are the set-up's output, evaluated on a copy of the history: compared from the next step on).
  for (long k = 0; k <= N; ++k) {
    for (int g = 0; g < 2; ++g)
      for (int c = 0; c < 16; ++c)
        if ((k > 0 || c < 9 || c == 15) && B[k][g][c] != whole.atoms[N + k][g][c] && ++differ == 1)
          first_diff = "step +" + std::to_string(k) + " atom " + std::to_string(g) + " column " + std::to_string(c);
    for (int c = k > 0 ? 0 : 4; c < 16; ++c)
      if (Bt[k][c] != whole.tallies[N + k][c] && ++differ == 1)
        first_diff = "step +" + std::to_string(k) + " tally " + std::to_string(c);
  }
  INFO("first difference: " << first_diff);
  CHECK(differ == 0);
  CHECK(Bt.back()[15] == 1);
}
