// dustcake_bench: the N-body engine against LAMMPS on the same systems, in the same run (docs/performance.md).
//
//   dustcake_bench [--json] [--lammps] [--quick] [--cases a,b] [--models a,b] [--repeats N] [--seconds S]
//
// Cases (all silica-pd08, r0 = 0.6 um, random velocities N(0, 0.01 m/s) per component, seed 1):
//   sc-block-1e4, sc-block-1e5  simple-cubic blocks (22^3, 46^3) bonded at 1.3 delta0 (3 bonds per grain)
//   sc-block-64                 the same, 4^3 (a tiny case for the test of the JSON keys; not run by default)
//   bpca-1e4                    a loose BPCA aggregate of 10^4 grains (~2 contacts per grain)
//   dense-1e4                   a dense random packing in a periodic box (~6 contacts per grain), compressed
//                               isotropically every step with the virial pressure sampled every step (the
//                               table build's path: minimum image, box rescaling, virial)
// Models: `default` and `lammps-2021` (the sub-model set that does the work LAMMPS's granular deck does).
// Each (case, model) runs in a forked child (its peak memory is its own); the 1- and 2-thread segments alternate
// and the medians of --repeats segments are reported. With --lammps (and `lmp` installed) the same systems run
// through LAMMPS 2021 (pair granular jkr + linear_history + sds + sds, the engine's time step, the same initial
// velocities) on 1 and 2 MPI ranks; its rate is N x steps / "Loop time". ratio_per_core = dustcake 1 thread /
// LAMMPS 1 rank; thread_speedup = dustcake 2 threads / 1 thread.
// With --lammps and a LAMMPS with the DUSTCAKE package (lammps::find_package_lmp: $DUSTCAKE_PKG_LMP, or
// build/lammps/lmp of scripts/build-lammps.sh) each case also runs, in the same run and interleaved, two decks
// that differ only in the pair style, on that one binary, on 1 and 2 MPI ranks: pair_style dustcake (the package,
// the default model) and stock pair_style granular (the lammps-2021 mapping above); the same grains, velocities,
// time step and steps. Keys package_<dustcake|granular>_*: particle-steps/s on 1 and 2 ranks and per rank, the
// 1 -> 2 rank speed-up and parallel efficiency, peak RSS per grain (largest process); package_dustcake_vs_granular
// the throughput ratio. The binary's build time is read from its BUILD-INFO (top-level key lammps_build).
// Benchmarks are never tests: `cmake --build build --target bench` runs the plain table.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#endif

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "dustcake/lammps/runner.hpp"
#include "dustcake/nbody/system.hpp"

using namespace dustcake;
using namespace dustcake::nbody;

#ifndef DUSTCAKE_BENCH_BUILD
#define DUSTCAKE_BENCH_BUILD "portable"
#endif

namespace {

constexpr double kR0 = 0.6e-6;
const char* kMaterial = "silica-pd08";

struct Options {
  bool json = false, lammps = false, quick = false;
  long profile_steps = 0;  // > 0: run this many steps of the first case and model in-process (callgrind)
  std::vector<std::string> cases = {"sc-block-1e4", "sc-block-1e5", "bpca-1e4", "dense-1e4"};
  std::vector<std::string> models = {"default", "lammps-2021"};
  int repeats = 3;
  double seconds = 1.0;  // per timed segment
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ','))
    if (!t.empty()) v.push_back(t);
  return v;
}

// ------------------------------------------------------------------------------------------- systems
struct Case {
  std::string name, system;
  aggregate::Aggregate agg;
  bool compress = false;     // periodic: isotropic compression every step (box rescaling + virial)
  double strain_rate = 0;    // [1/s] of the box edge
};

double delta0() {
  return contact::pair_properties(find_material(kMaterial), kR0, contact::Geometry::sphere_sphere).jkr.delta0;
}

// A dense random packing in a periodic cube: random centres at filling factor phi, then pairwise pushes apart
// (Jacobi sweeps on a cell list) until no pair is closer than D = 2 r0 - delta0; finally every centre is pulled
// towards its neighbours' mean by a contraction of the box so that pairs within a small gap touch. Pairs that
// touch at set-up become contacts (System).
aggregate::Aggregate dense_packing(int n, double phi, std::uint64_t seed) {
  const double r = kR0, D = 2.0 * r - delta0();
  double L = std::cbrt(n * (4.0 / 3.0) * M_PI * r * r * r / phi);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Eigen::Vector3d> x(n);
  for (auto& p : x) p = Eigen::Vector3d(U(rng), U(rng), U(rng)) * L;
  auto relax = [&](double Dtarget, int sweeps) {
    const int nc = std::max(3, static_cast<int>(std::floor(L / (1.05 * Dtarget))));
    const double h = L / nc;
    std::vector<Eigen::Vector3d> dx(n);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      std::vector<std::vector<int>> cell(static_cast<std::size_t>(nc) * nc * nc);
      auto cid = [&](const Eigen::Vector3d& p, int k) {
        return std::clamp(static_cast<int>(std::floor(p[k] / h)), 0, nc - 1);
      };
      for (int i = 0; i < n; ++i) cell[(cid(x[i], 2) * nc + cid(x[i], 1)) * nc + cid(x[i], 0)].push_back(i);
      for (auto& d : dx) d.setZero();
      double worst = 0;
      for (int i = 0; i < n; ++i) {
        const int cx = cid(x[i], 0), cy = cid(x[i], 1), cz = cid(x[i], 2);
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b)
            for (int c = -1; c <= 1; ++c) {
              const int q = (((cz + a + nc) % nc) * nc + (cy + b + nc) % nc) * nc + (cx + c + nc) % nc;
              for (int j : cell[q]) {
                if (j <= i) continue;
                Eigen::Vector3d s = x[j] - x[i];
                for (int k = 0; k < 3; ++k) s[k] -= L * std::nearbyint(s[k] / L);
                const double d = s.norm();
                if (d >= Dtarget || d == 0.0) continue;
                worst = std::max(worst, Dtarget - d);
                const Eigen::Vector3d push = 0.5 * (Dtarget - d) / d * s;
                dx[i] -= push;
                dx[j] += push;
              }
            }
      }
      for (int i = 0; i < n; ++i) {
        x[i] += 0.6 * dx[i];
        for (int k = 0; k < 3; ++k) x[i][k] -= L * std::floor(x[i][k] / L);
      }
      if (worst < 1e-4 * Dtarget) break;
    }
  };
  relax(D, 2000);
  aggregate::Aggregate a;
  a.position = x;
  a.radius.assign(n, r);
  a.material.assign(n, 0);
  a.materials = {kMaterial};
  a.box_lo = Eigen::Vector3d::Zero();
  a.box_hi = Eigen::Vector3d::Constant(L);
  a.periodic = {true, true, true};
  return a;
}

Case make_case(const std::string& name) {
  Case c;
  c.name = name;
  if (name == "sc-block-1e4" || name == "sc-block-1e5" || name == "sc-block-64") {
    const int side = name == "sc-block-1e4" ? 22 : name == "sc-block-64" ? 4 : 46;
    c.system = "sc-block";
    c.agg = aggregate::bonded_cubic_block(side, side, side, 2 * kR0 - 1.3 * delta0(), kR0, kMaterial);
  } else if (name == "bpca-1e4") {
    c.system = "bpca";
    aggregate::BuildOptions o;
    o.kind = aggregate::Kind::bpca;
    o.grains = 10000;
    o.radius = kR0;
    o.material = kMaterial;
    o.seed = 1;
    c.agg = aggregate::build(o);
  } else if (name == "dense-1e4") {
    c.system = "dense-periodic";
    c.agg = dense_packing(10000, 0.58, 1);
    c.compress = true;
    c.strain_rate = 3.5e3;
  } else {
    throw std::runtime_error("unknown case '" + name + "' (sc-block-1e4, sc-block-1e5, sc-block-64, bpca-1e4, dense-1e4)");
  }
  return c;
}

std::vector<Eigen::Vector3d> initial_velocities(std::size_t n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.0, 0.01);
  std::vector<Eigen::Vector3d> v(n);
  for (auto& x : v) x = Eigen::Vector3d(N(rng), N(rng), N(rng));
  return v;
}

EngineOptions engine_options(const std::string& model) {
  EngineOptions opt;
  opt.model = ModelConfig{};
  apply_preset(model, opt.model);
  return opt;
}

// ------------------------------------------------------------------------------------------- memory
long rss_bytes() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, rss = 0;
  f >> pages >> rss;
  return rss * sysconf(_SC_PAGESIZE);
}

// ------------------------------------------------------------------------------------------- dustcake
struct EngineResult {
  double rate1 = 0, rate2 = 0;  // median particle-steps/s
  std::vector<double> all1, all2;
  long contacts = 0;
  double dt = 0;
  long steps = 0;
  double mem_per_grain = 0;     // peak RSS added by the engine / grains [B]
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void set_threads(int t) {
#ifdef DUSTCAKE_WITH_OPENMP
  omp_set_num_threads(t);
#else
  (void)t;
#endif
}

// One step of a case: for the periodic case as IsotropicRun::advance does it (step and shrink the mean edge by
// v dt, sample the virial pressure).
struct Stepper {
  const Case& cs;
  System& sys;
  double L0 = 0;
  Stepper(const Case& c, System& s) : cs(c), sys(s) {
    if (!cs.compress) return;
    L0 = sys.periodic_box().length().mean();
    sys.refresh_forces();  // the set-up, as IsotropicRun's: dt() is known before the first step
  }
  void operator()() {
    if (!cs.compress) {
      sys.step();
      return;
    }
    const double L = sys.periodic_box().length().mean();
    sys.step_scaled(Eigen::Vector3d::Constant((L - cs.strain_rate * L0 * sys.dt()) / L));
    volatile double p = sys.virial_pressure();
    (void)p;
  }
};

// The steps a profiler measures (callgrind --toggle-collect='*profiled_steps*').
__attribute__((noinline)) void profiled_steps(Stepper& st, long n) {
  for (long k = 0; k < n; ++k) st();
}

// Runs in the child: measures and writes "rate1 rate2 contacts dt steps rss_added" into fd.
void engine_child(const Case& cs, const std::string& model, const Options& o, int fd) {
  const long rss0 = rss_bytes();
  set_threads(1);
  System sys(cs.agg, engine_options(model));
  const auto v0 = initial_velocities(sys.size());
  for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_velocity(i, v0[i]);
  Stepper one_step(cs, sys);
  for (int k = 0; k < 3; ++k) one_step();  // set-up and warm-up
  // Steps per segment from a short calibration at 1 thread.
  long steps = 5;
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) one_step();
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    steps = std::max(5L, static_cast<long>(o.seconds / std::max(el / steps, 1e-9)));
  }
  EngineResult r;
  for (int rep = 0; rep < o.repeats; ++rep)
    for (int th : {1, 2}) {
      set_threads(th);
      const auto t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < steps; ++k) one_step();
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      (th == 1 ? r.all1 : r.all2).push_back(static_cast<double>(sys.size()) * steps / el);
    }
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const double added = std::max(0.0, ru.ru_maxrss * 1024.0 - static_cast<double>(rss0));
  std::ostringstream os;
  os.precision(17);
  for (double x : r.all1) os << x << ' ';
  os << "| ";
  for (double x : r.all2) os << x << ' ';
  os << "| " << sys.contacts().size() << ' ' << sys.dt() << ' ' << steps << ' ' << added << "\n";
  const std::string s = os.str();
  if (write(fd, s.data(), s.size()) != static_cast<ssize_t>(s.size())) _exit(3);
}

EngineResult run_engine(const Case& cs, const std::string& model, const Options& o) {
  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(p[0]);
    try {
      engine_child(cs, model, o, p[1]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dustcake_bench: %s/%s: %s\n", cs.name.c_str(), model.c_str(), e.what());
      _exit(2);
    }
    _exit(0);
  }
  close(p[1]);
  std::string out;
  char buf[4096];
  ssize_t k;
  while ((k = read(p[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(k));
  close(p[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("engine run " + cs.name + "/" + model + " failed");
  EngineResult r;
  std::istringstream is(out);
  std::string tok;
  int part = 0;
  std::vector<double> tail;
  while (is >> tok) {
    if (tok == "|") {
      ++part;
      continue;
    }
    const double x = std::stod(tok);
    (part == 0 ? r.all1 : part == 1 ? r.all2 : tail).push_back(x);
  }
  if (tail.size() != 4) throw std::runtime_error("engine run: malformed child output");
  r.rate1 = median(r.all1);
  r.rate2 = median(r.all2);
  r.contacts = static_cast<long>(tail[0]);
  r.dt = tail[1];
  r.steps = static_cast<long>(tail[2]);
  r.mem_per_grain = tail[3] / static_cast<double>(cs.agg.size());
  return r;
}

// ------------------------------------------------------------------------------------------- LAMMPS
struct LammpsResult {
  bool ran = false;
  double rate1 = 0, rate2 = 0;
  std::vector<double> all1, all2;
  double rss_per_grain = 0;  // peak RSS of the 1-rank lmp process / grains [B]
  long steps = 0;
  std::string error;
};

// Runs argv in dir (stdout/stderr to screen.txt); returns the child's peak RSS [B].
long run_process(const std::vector<std::string>& argv, const std::string& dir) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    if (!freopen("screen.txt", "w", stdout) || !freopen("screen.txt", "a", stderr)) _exit(126);
    setenv("OMP_NUM_THREADS", "1", 1);
    if (geteuid() == 0) {
      setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
      setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (wait4(pid, &status, 0, &ru) < 0) throw std::runtime_error("wait4 failed");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("LAMMPS failed in " + dir + " (see screen.txt there)");
  return ru.ru_maxrss * 1024L;
}

double loop_time(const std::string& dir) {
  std::ifstream f(dir + "/screen.txt");
  std::string line;
  double t = -1;
  while (std::getline(f, line))
    if (line.rfind("Loop time of ", 0) == 0) t = std::stod(line.substr(13));
  if (!(t > 0)) throw std::runtime_error("no 'Loop time' in " + dir + "/screen.txt");
  return t;
}

// A deck of the case: the engine's grains as they are (no trap-2 move: the bench wants the same overlaps),
// the engine's time step and the same initial velocities; `run steps` with nothing else per step, or, for the
// periodic case, the isotropic deck's fix deform + pressure every step. `package`: the same deck on
// pair_style dustcake with the default model (the DUSTCAKE package; the listed contacts in its contacts file)
// instead of the lammps-2021 mapping on pair_style granular.
std::string write_lammps_deck(const Case& cs, double dt, long steps, const std::string& dir, bool package = false) {
  ModelConfig cfg;
  apply_preset(package ? "default" : "lammps-2021", cfg);
  lammps::DeckOptions dopt = lammps::deck_options(cfg, 1.0 / 50.0, true, "", package);
  dopt.timestep = dt;
  dopt.touch = lammps::TouchPolicy::warn;
  std::vector<Material> mats = {find_material(kMaterial)};
  lammps::Deck d;
  std::string body;
  if (cs.compress) {
    aggregate::Aggregate open = cs.agg;
    open.periodic = {false, false, false};
    lammps::IsotropicSpec spec;
    spec.box_lo = cs.agg.box_lo;
    spec.box_hi = cs.agg.box_hi;
    spec.erate = Eigen::Vector3d::Constant(-cs.strain_rate);  // engineering rate: the mean edge shrinks by rate L0 dt per step
    spec.sample_steps = steps;
    spec.steps = steps;
    spec.max_pressure = 1e12;
    d = lammps::build_isotropic_deck(open, mats, spec, dopt);
  } else {
    lammps::ReleaseSpec spec;
    spec.duration = steps * dt * (1 - 1e-9);
    d = lammps::build_release_deck(cs.agg, mats, spec, dopt);
    const auto pos = d.input.find("# Release from rest");
    if (pos == std::string::npos) throw std::runtime_error("unexpected release deck");
    d.input = d.input.substr(0, pos) + "run " + std::to_string(steps) + "\n";
  }
  // Initial velocities: the engine's (atom ids are 1-based grain indices).
  const auto v = initial_velocities(cs.agg.size());
  std::ostringstream vel;
  vel.precision(17);
  vel << "\nVelocities\n\n";
  for (std::size_t i = 0; i < v.size(); ++i) vel << i + 1 << ' ' << v[i].x() << ' ' << v[i].y() << ' ' << v[i].z() << " 0 0 0\n";
  d.data += vel.str();
  lammps::write_deck(d, dir);
  return dir;
}

// LAMMPS's own per-rank memory estimate ("Per MPI rank memory allocation (min/avg/max) = a | b | c Mbytes": max).
double lammps_mb_per_rank(const std::string& dir) {
  std::ifstream f(dir + "/screen.txt");
  std::string line;
  double mb = 0;
  while (std::getline(f, line))
    if (line.find("Per MPI rank memory allocation") != std::string::npos) {
      const auto m = line.rfind(" Mbytes");
      const auto b = line.rfind(' ', m - 1);
      if (m != std::string::npos && b != std::string::npos) mb = std::stod(line.substr(b + 1, m - b - 1));
    }
  return mb;
}

std::vector<std::string> lammps_argv(const std::string& lmp, int ranks) {
  std::vector<std::string> argv;
  if (ranks > 1) {
    argv = {"mpirun", "-np", std::to_string(ranks)};
    if (geteuid() == 0) argv.push_back("--allow-run-as-root");
    argv.push_back("--oversubscribe");
  }
  argv.push_back(lmp);
  for (const char* s : {"-nocite", "-in", lammps::kInputFile, "-log", "log.lammps"}) argv.emplace_back(s);
  return argv;
}

// One deck run repeatedly on 1 and 2 ranks.
struct DeckRuns {
  std::string dir;
  std::vector<double> all1, all2;  // particle-steps/s
  double rss1 = 0, rss2 = 0;       // peak RSS of the largest process [B] (wait4 on mpirun: the largest of its tree)
  double mb1 = 0, mb2 = 0;         // LAMMPS's per-rank estimate [MB]
  void run(const std::string& lmp, int ranks, double n, long steps) {
    const long rss = run_process(lammps_argv(lmp, ranks), dir);
    const double rate = n * static_cast<double>(steps) / loop_time(dir);
    (ranks == 1 ? all1 : all2).push_back(rate);
    (ranks == 1 ? rss1 : rss2) = std::max(ranks == 1 ? rss1 : rss2, static_cast<double>(rss));
    (ranks == 1 ? mb1 : mb2) = lammps_mb_per_rank(dir);
  }
};

// A run directory under $TMPDIR, removed with everything in it when the bench is done with it.
struct TempDir {
  std::string path;
  explicit TempDir(const std::string& stem)
      : path((std::filesystem::temp_directory_path() / (stem + "-" + std::to_string(getpid()))).string()) {
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

LammpsResult run_lammps_case(const Case& cs, double dt, const Options& o, double expected_rate) {
  LammpsResult r;
  const auto lmp = lammps::find_lmp();
  if (!lmp) {
    r.error = "lmp not found";
    return r;
  }
  const double n = static_cast<double>(cs.agg.size());
  r.steps = std::max(20L, static_cast<long>(o.seconds * expected_rate / n));
  const TempDir tmp("dustcake-bench-" + cs.name);
  const std::string& dir = tmp.path;
  try {
    write_lammps_deck(cs, dt, r.steps, dir);
    DeckRuns runs;
    runs.dir = dir;
    for (int rep = 0; rep < o.repeats; ++rep)
      for (int ranks : {1, 2}) runs.run(*lmp, ranks, n, r.steps);
    r.all1 = runs.all1;
    r.all2 = runs.all2;
    r.rss_per_grain = runs.rss1 / n;
    r.rate1 = median(r.all1);
    r.rate2 = median(r.all2);
    r.ran = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

// pair_style dustcake (the package) against stock pair_style granular: the same case, one binary (the package's
// lmp, which runs both), the two decks interleaved in every repeat (1 rank, then 2) so that a load change on a
// shared machine hits both.
struct PackageResult {
  bool ran = false;
  std::string lmp, error;
  long steps = 0;
  double grains = 0;
  DeckRuns dustcake, granular;
};

PackageResult run_package_case(const Case& cs, double dt, const Options& o, double expected_rate) {
  PackageResult r;
  const auto lmp = lammps::find_package_lmp();
  if (!lmp) {
    r.error = "no LAMMPS with the DUSTCAKE package (scripts/build-lammps.sh, or $DUSTCAKE_PKG_LMP)";
    return r;
  }
  r.lmp = *lmp;
  const double n = static_cast<double>(cs.agg.size());
  r.grains = n;
  r.steps = std::max(20L, static_cast<long>(o.seconds * expected_rate / n));
  const TempDir tmp("dustcake-bench-pkg-" + cs.name);
  r.dustcake.dir = tmp.path + "/dustcake";
  r.granular.dir = tmp.path + "/granular";
  try {
    std::filesystem::create_directories(r.dustcake.dir);
    std::filesystem::create_directories(r.granular.dir);
    write_lammps_deck(cs, dt, r.steps, r.dustcake.dir, true);
    write_lammps_deck(cs, dt, r.steps, r.granular.dir, false);
    for (int rep = 0; rep < o.repeats; ++rep)
      for (int ranks : {1, 2})
        for (DeckRuns* d : {&r.dustcake, &r.granular}) d->run(*lmp, ranks, n, r.steps);
    r.ran = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

// The package's figures of one pair style into the case's JSON: package_<style>_*.
void put_package(Json& c, const std::string& style, const DeckRuns& d, double n) {
  const std::string k = "package_" + style + "_";
  const double r1 = median(d.all1), r2 = median(d.all2);
  c[k + "1r_particle_steps_per_s"] = r1;
  c[k + "2r_particle_steps_per_s"] = r2;
  c[k + "2r_per_rank_particle_steps_per_s"] = r2 / 2.0;
  c[k + "1r_all"] = Json::Array(d.all1.begin(), d.all1.end());
  c[k + "2r_all"] = Json::Array(d.all2.begin(), d.all2.end());
  c[k + "speedup_2r"] = r1 > 0 ? r2 / r1 : 0.0;
  c[k + "parallel_efficiency_2r"] = r1 > 0 ? r2 / (2.0 * r1) : 0.0;
  c[k + "peak_bytes_per_grain_1r"] = d.rss1 / n;
  c[k + "peak_bytes_per_grain_2r"] = d.rss2 / n;
  c[k + "lammps_mb_per_rank_1r"] = d.mb1;
  c[k + "lammps_mb_per_rank_2r"] = d.mb2;
}

// BUILD-INFO of scripts/build-lammps.sh next to the package's lmp ("key value" lines); empty when there is none.
std::map<std::string, std::string> read_build_info(const std::string& lmp) {
  std::map<std::string, std::string> b;
  std::ifstream f((std::filesystem::path(lmp).parent_path() / "BUILD-INFO").string());
  std::string line;
  while (std::getline(f, line)) {
    const auto sp = line.find(' ');
    if (sp != std::string::npos) b[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return b;
}

// As JSON: seconds_* and jobs as numbers, the rest as text; null when there is none.
Json build_info_json(const std::map<std::string, std::string>& b) {
  if (b.empty()) return nullptr;
  Json j = Json::object();
  for (const auto& [k, v] : b) {
    if (k.rfind("seconds_", 0) == 0 || k == "jobs") j[k] = std::atof(v.c_str());
    else j[k] = v;
  }
  return j;
}

std::string hostinfo() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "dustcake_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--json") o.json = true;
    else if (a == "--lammps") o.lammps = true;
    else if (a == "--quick") o.quick = true;
    else if (a == "--cases") o.cases = split(next());
    else if (a == "--models") o.models = split(next());
    else if (a == "--repeats") o.repeats = std::max(1, std::atoi(next().c_str()));
    else if (a == "--seconds") o.seconds = std::atof(next().c_str());
    else if (a == "--profile") o.profile_steps = std::atol(next().c_str());
    else if (a == "-h" || a == "--help") {
      std::printf("usage: dustcake_bench [--json] [--lammps] [--quick] [--cases LIST] [--models LIST] [--repeats N] "
                  "[--seconds S] [--profile STEPS]\n  cases: sc-block-1e4,sc-block-1e5,bpca-1e4,dense-1e4 (and sc-block-64); models: default,lammps-2021\n");
      return 0;
    } else {
      std::fprintf(stderr, "dustcake_bench: unknown option %s (--help)\n", a.c_str());
      return 2;
    }
  }
  if (o.quick) {
    o.repeats = 1;
    o.seconds = std::min(o.seconds, 0.3);
  }
  if (o.profile_steps > 0) {  // in-process, one thread: for callgrind / perf
    const Case cs = make_case(o.cases.at(0));
    set_threads(1);
    System sys(cs.agg, engine_options(o.models.at(0)));
    const auto v0 = initial_velocities(sys.size());
    for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_velocity(i, v0[i]);
    Stepper st(cs, sys);
    for (int k = 0; k < 3; ++k) st();
    // the steps' CPU time on this thread (the load of other processes changes it less than the wall time)
    auto cpu_now = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const double c0 = cpu_now();
    profiled_steps(st, o.profile_steps);
    const double cpu = cpu_now() - c0;
    const auto E = sys.energies();
    std::printf("%s/%s: %ld steps, %zu contacts, balance %.17g J, K %.17g J\n", cs.name.c_str(), o.models[0].c_str(),
                o.profile_steps, sys.contacts().size(), E.balance(), E.kinetic());
    std::printf("steps: %.4g CPU-s, %.4g particle-steps per CPU-s\n", cpu,
                static_cast<double>(sys.size()) * static_cast<double>(o.profile_steps) / cpu);
    return 0;
  }
  Json out = Json::object();
  out["build"] = DUSTCAKE_BENCH_BUILD;
  out["cpu"] = hostinfo();
  out["cores"] = static_cast<long>(sysconf(_SC_NPROCESSORS_ONLN));
  out["repeats"] = o.repeats;
  out["segment_seconds"] = o.seconds;
  Json cases = Json::array();
  if (!o.json) {
    std::printf("dustcake_bench (%s build; %s): particle-steps/s, medians of %d segments of ~%.2g s\n", DUSTCAKE_BENCH_BUILD,
                hostinfo().c_str(), o.repeats, o.seconds);
    std::printf("%-14s %-12s %7s %6s %10s %10s %10s %10s %8s %8s %9s %9s\n", "case", "model", "grains", "c/gr", "dc_1t",
                "dc_2t", "lmp_1r", "lmp_2r", "ratio/c", "2t/1t", "dc_B/gr", "lmp_B/gr");
  }
  int rc = 0;
  std::map<std::string, std::string> build_info;               // BUILD-INFO of the package's lmp
  std::vector<std::pair<std::string, PackageResult>> package_rows;  // the plain table's second part
  for (const auto& name : o.cases) {
    Case cs;
    try {
      cs = make_case(name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dustcake_bench: %s\n", e.what());
      return 2;
    }
    LammpsResult lr;
    PackageResult pr;
    bool lammps_done = false;
    for (const auto& model : o.models) {
      EngineResult er;
      try {
        er = run_engine(cs, model, o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dustcake_bench: %s\n", e.what());
        rc = 1;
        continue;
      }
      if (o.lammps && !lammps_done) {
        lr = run_lammps_case(cs, er.dt, o, 2.5e6);
        if (!lr.ran) std::fprintf(stderr, "dustcake_bench: LAMMPS: %s\n", lr.error.c_str());
        pr = run_package_case(cs, er.dt, o, 2.5e6);
        if (!pr.ran) std::fprintf(stderr, "dustcake_bench: LAMMPS package: %s\n", pr.error.c_str());
        else if (build_info.empty()) build_info = read_build_info(pr.lmp);
        if (pr.ran) package_rows.emplace_back(cs.name, pr);
        lammps_done = true;
      }
      const double n = static_cast<double>(cs.agg.size());
      Json c = Json::object();
      c["case"] = cs.name;
      c["system"] = cs.system;
      c["grains"] = static_cast<long>(cs.agg.size());
      c["contacts"] = er.contacts;
      c["contacts_per_grain"] = 2.0 * static_cast<double>(er.contacts) / n;
      c["model"] = model;
      c["dt_s"] = er.dt;
      c["steps_per_segment"] = er.steps;
      c["dustcake_1t_particle_steps_per_s"] = er.rate1;
      c["dustcake_2t_particle_steps_per_s"] = er.rate2;
      c["dustcake_1t_all"] = Json::Array(er.all1.begin(), er.all1.end());
      c["dustcake_2t_all"] = Json::Array(er.all2.begin(), er.all2.end());
      c["thread_speedup"] = er.rate1 > 0 ? er.rate2 / er.rate1 : 0.0;
      c["dustcake_peak_bytes_per_grain"] = er.mem_per_grain;
      if (lr.ran) {
        c["lammps_1r_particle_steps_per_s"] = lr.rate1;
        c["lammps_2r_particle_steps_per_s"] = lr.rate2;
        c["lammps_1r_all"] = Json::Array(lr.all1.begin(), lr.all1.end());
        c["lammps_2r_all"] = Json::Array(lr.all2.begin(), lr.all2.end());
        c["lammps_steps"] = lr.steps;
        c["ratio_per_core"] = er.rate1 / lr.rate1;
        c["ratio_2_cores"] = er.rate2 / lr.rate2;
        c["lammps_thread_speedup"] = lr.rate2 / lr.rate1;
        c["lammps_peak_bytes_per_grain"] = lr.rss_per_grain;
      } else {
        c["lammps_1r_particle_steps_per_s"] = nullptr;
        c["lammps_2r_particle_steps_per_s"] = nullptr;
        c["ratio_per_core"] = nullptr;
      }
      if (o.lammps) {
        c["package_lmp"] = pr.ran ? Json(pr.lmp) : Json(nullptr);
        if (pr.ran) {
          c["package_steps"] = pr.steps;
          c["package_dt_s"] = er.dt;
          put_package(c, "dustcake", pr.dustcake, n);
          put_package(c, "granular", pr.granular, n);
          const double g1 = median(pr.granular.all1), g2 = median(pr.granular.all2);
          c["package_dustcake_vs_granular_1r"] = g1 > 0 ? median(pr.dustcake.all1) / g1 : 0.0;
          c["package_dustcake_vs_granular_2r"] = g2 > 0 ? median(pr.dustcake.all2) / g2 : 0.0;
        }
      }
      if (!o.json) {
        std::printf("%-14s %-12s %7zu %6.2f %10.4g %10.4g %10s %10s %8s %8.2f %9.0f %9s\n", cs.name.c_str(), model.c_str(),
                    cs.agg.size(), 2.0 * er.contacts / n, er.rate1, er.rate2,
                    lr.ran ? std::to_string(lr.rate1).substr(0, 10).c_str() : "-",
                    lr.ran ? std::to_string(lr.rate2).substr(0, 10).c_str() : "-",
                    lr.ran ? std::to_string(er.rate1 / lr.rate1).substr(0, 6).c_str() : "-", er.rate2 / er.rate1,
                    er.mem_per_grain, lr.ran ? std::to_string(static_cast<long>(lr.rss_per_grain)).c_str() : "-");
        std::fflush(stdout);
      }
      cases.push_back(c);
    }
  }
  out["cases"] = cases;
  if (o.lammps) {
    out["lammps_build"] = build_info_json(build_info);
    out["lammps_build_seconds"] =
        build_info.count("seconds_build") ? Json(std::atof(build_info["seconds_build"].c_str())) : Json(nullptr);
  }
  if (!o.json && !package_rows.empty()) {
    std::printf("\npair_style dustcake (package, default model) vs pair_style granular (lammps-2021 mapping): one lmp, "
                "the same deck, interleaved; particle-steps/s\n");
    std::printf("%-14s %-9s %7s %10s %10s %10s %8s %7s %9s %9s\n", "case", "pair", "steps", "1r", "2r", "2r/rank",
                "speedup", "effic", "B/gr_1r", "B/gr_2r");
    for (const auto& [name, p] : package_rows) {
      const double n = p.grains;
      for (const DeckRuns* d : {&p.dustcake, &p.granular}) {
        const double r1 = median(d->all1), r2 = median(d->all2);
        std::printf("%-14s %-9s %7ld %10.4g %10.4g %10.4g %8.2f %7.2f %9.0f %9.0f\n", name.c_str(),
                    d == &p.dustcake ? "dustcake" : "granular", p.steps, r1, r2, r2 / 2, r2 / r1, r2 / (2 * r1),
                    d->rss1 / n, d->rss2 / n);
      }
    }
    if (!build_info.empty())
      std::printf("LAMMPS binary %s: %s mode, LAMMPS part built in %s s (%s s in all; ccache %s)\n",
                  package_rows.front().second.lmp.c_str(), build_info["mode"].c_str(), build_info["seconds_build"].c_str(),
                  build_info["seconds_total"].c_str(), build_info.count("ccache") ? build_info["ccache"].c_str() : "unknown");
  }
  if (o.json) std::printf("%s\n", out.dump(2).c_str());
  return rc;
}
