// dustcake_bench: the N-body engine against LAMMPS on the same systems, in the same run (docs/performance.md).
//
//   dustcake_bench [--json] [--lammps] [--quick] [--cases a,b|none] [--models a,b] [--repeats N] [--seconds S]
//                  [--vcrit|--no-vcrit] [--vcrit-steps 5,10,...] [--vcrit-tolerance 0.01] [--order input,spatial]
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
// --order input,spatial: the engine's grain order (EngineOptions::grain_order; `input` the builders' numbering,
// the default; `spatial` = `morton`): each (case, model) runs once per order, key grain_order. Keys
// cross_half_contacts (of the grain-grain contacts, the fraction whose grains lie in different halves of the
// grains: the two threads' ranges of the drift and the reduction) and foreign_contact_ends (of the contact ends,
// the fraction whose grain lies in the other half than the contact's half of the contact blocks), at set-up and
// after the timed segments (*_end).
// With --lammps and a LAMMPS with the DUSTCAKE package (lammps::find_package_lmp: $DUSTCAKE_PKG_LMP, or
// build/lammps/lmp of scripts/build-lammps.sh) each case also runs, in the same run and interleaved, two decks
// that differ only in the pair style, on that one binary, on 1 and 2 MPI ranks: pair_style dustcake (the package,
// the default model) and stock pair_style granular (the lammps-2021 mapping above); the same grains, velocities,
// time step and steps. Keys package_<dustcake|granular>_*: particle-steps/s on 1 and 2 ranks and per rank, the
// 1 -> 2 rank speed-up and parallel efficiency, peak RSS per grain (largest process); package_dustcake_vs_granular
// the throughput ratio. The binary's build time is read from its BUILD-INFO (top-level key lammps_build).
// Time to solution (--vcrit; on with --lammps when --cases is not given): the two-grain head-on sticking threshold
// v_crit by bisection to --vcrit-tolerance at dt = T_min / n for each n of --vcrit-steps, on the embedded engine
// and on LAMMPS (stock pair granular for lammps-2021, pair dustcake of the package for the default model); the
// converged step of each engine (experiments::converged_step_index) and the wall time of the whole bisection there
// (top-level key vcrit: vcrit_<engine>_m_per_s, dt_converged_<engine>_s, time_to_vcrit_<engine>_s,
// time_to_vcrit_ratio = LAMMPS / dustcake, the sequences, and the control vcrit_engines_agree).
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

#include "dustcake/nbody/omp.hpp"
#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/vcrit_scan.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/engine.hpp"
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
  int profile_threads = 1;  // engine threads of the --profile run
  std::vector<std::string> cases = {"sc-block-1e4", "sc-block-1e5", "bpca-1e4", "dense-1e4"};
  std::vector<std::string> models = {"default", "lammps-2021"};
  std::vector<aggregate::GrainOrder> orders = {aggregate::GrainOrder::input};
  int repeats = 3;
  double seconds = 1.0;  // per timed segment
  bool cases_given = false;
  int vcrit = -1;        // the time-to-v_crit case: 1 on, 0 off, -1 = with --lammps when --cases is not given
  std::vector<int> vcrit_steps = {5, 10, 20, 50, 100, 200, 500, 1000};  // dt = T_min / n
  double vcrit_tolerance = 0.01;
  double vcrit_precision = -1;  // of each bisection; default a quarter of the tolerance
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

EngineOptions engine_options(const std::string& model, aggregate::GrainOrder order = aggregate::GrainOrder::input) {
  EngineOptions opt;
  opt.model = ModelConfig{};
  apply_preset(model, opt.model);
  opt.grain_order = order;
  return opt;
}

// How the grains' order splits the contacts between two threads (their ranges: contiguous halves of the 256-grain
// chunks of the drift and the reduction, and of the 256-contact blocks of the contact pass).
struct Locality {
  double cross = 0;    // grain-grain contacts whose grains lie in different halves of the grains
  double foreign = 0;  // contact ends whose grain lies in the other half than the contact's block
};
Locality locality(const System& s) {
  const std::size_t n = s.size(), nc = s.contact_count();
  const std::size_t g_half = slice((n + 255) / 256, 0, 2).second * 256, c_half = slice((nc + 255) / 256, 0, 2).second * 256;
  long pairs = 0, cross = 0, ends = 0, foreign = 0;
  for (std::size_t k = 0; k < nc; ++k) {
    const auto [i, j] = s.contact_grains(k);
    const bool hc = k >= c_half, hi = static_cast<std::size_t>(i) >= g_half;
    ++ends;
    foreign += hi != hc;
    if (j < 0) continue;
    const bool hj = static_cast<std::size_t>(j) >= g_half;
    ++pairs;
    ++ends;
    cross += hi != hj;
    foreign += hj != hc;
  }
  return {pairs ? static_cast<double>(cross) / static_cast<double>(pairs) : 0.0,
          ends ? static_cast<double>(foreign) / static_cast<double>(ends) : 0.0};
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
  Locality loc0, loc1;          // at set-up, after the segments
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
void engine_child(const Case& cs, const std::string& model, aggregate::GrainOrder order, const Options& o, int fd) {
  const long rss0 = rss_bytes();
  set_threads(1);
  System sys(cs.agg, engine_options(model, order));
  const Locality loc0 = locality(sys);
  const auto v0 = initial_velocities(sys.size());
  for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_velocity(i, v0[static_cast<std::size_t>(sys.input_index(i))]);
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
  const Locality loc1 = locality(sys);
  os << "| " << sys.contacts().size() << ' ' << sys.dt() << ' ' << steps << ' ' << added << ' ' << loc0.cross << ' '
     << loc0.foreign << ' ' << loc1.cross << ' ' << loc1.foreign << "\n";
  const std::string s = os.str();
  if (write(fd, s.data(), s.size()) != static_cast<ssize_t>(s.size())) _exit(3);
}

EngineResult run_engine(const Case& cs, const std::string& model, aggregate::GrainOrder order, const Options& o) {
  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(p[0]);
    try {
      engine_child(cs, model, order, o, p[1]);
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
  if (tail.size() != 8) throw std::runtime_error("engine run: malformed child output");
  r.rate1 = median(r.all1);
  r.rate2 = median(r.all2);
  r.contacts = static_cast<long>(tail[0]);
  r.dt = tail[1];
  r.steps = static_cast<long>(tail[2]);
  r.mem_per_grain = tail[3] / static_cast<double>(cs.agg.size());
  r.loc0 = {tail[4], tail[5]};
  r.loc1 = {tail[6], tail[7]};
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

// The "Loop time" of a LAMMPS log (0 when there is none: a run that failed before its loop).
double loop_time_log(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  double t = 0;
  while (std::getline(f, line))
    if (line.rfind("Loop time of ", 0) == 0) t = std::stod(line.substr(13));
  return t;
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

// ------------------------------------------------------------------------------------------- time to v_crit
// The two-grain head-on sticking threshold (silica-pd08, r0 = 0.6 um) by bisection to vcrit_tolerance, at
// dt = T_min / n for each n of vcrit_steps, on the embedded engine (contacts resolved at their events inside the
// step) and on LAMMPS (the stock pair granular for the lammps-2021 model: contacts at steps; the package's pair
// dustcake for any other model, which resolves events in the step as the engine does). The converged step of an
// engine: experiments::converged_step_index (the largest step whose v_crit and every finer one's lie within the
// tolerance of the finest step's). Time to solution: the wall time of the whole bisection at that step.
experiments::CollideSetup vcrit_setup(const std::string& model) {
  experiments::CollideSetup s;
  s.material = find_material(kMaterial);
  s.radius = kR0;
  s.target = experiments::Target::sphere;
  s.model = preset_for(model, s.material);
  return s;
}

Json step_point_json(const experiments::StepPoint& p) {
  Json j = Json::object();
  j["n"] = p.n;
  j["dt_s"] = p.dt;
  j["ok"] = p.ok;
  j["v_crit_m_per_s"] = p.ok ? Json(p.vc.v_crit) : Json(nullptr);
  if (p.ok) j["bracket_m_per_s"] = Json(Json::Array{p.vc.v_stick, p.vc.v_bounce});
  j["impacts"] = p.vc.simulations;
  j["steps"] = p.steps;
  j["wall_s"] = p.wall_s;
  if (!p.ok) j["error"] = p.error;
  return j;
}

struct VcritRow {
  std::string model;
  experiments::StepScan dc, lmp;
  std::vector<double> lammps_loop_s;  // per point of lmp: the sum of LAMMPS's "Loop time" over the bisection's runs
  std::vector<double> dc_repeat_s;    // wall times of the repeated embedded bisections at its converged step
  bool lammps_ran = false;
  std::string lammps_error, lammps_pair;
};

void print_point(const char* engine, const experiments::StepPoint& p) {
  if (p.ok)
    std::printf("  %-9s n = %5d  dt = %-10.4g s  v_crit = %-10.6g m/s  %3d impacts %9ld steps %10.4g s\n", engine, p.n,
                p.dt, p.vc.v_crit, p.vc.simulations, p.steps, p.wall_s);
  else
    std::printf("  %-9s n = %5d  dt = %-10.4g failed: %s\n", engine, p.n, p.dt, p.error.c_str());
  std::fflush(stdout);
}

VcritRow run_vcrit(const std::string& model, const Options& o, bool text) {
  VcritRow row;
  row.model = model;
  const std::vector<int>& ns = o.vcrit_steps;
  const double tol = o.vcrit_tolerance, prec = o.vcrit_precision;
  const experiments::CollideSetup s = vcrit_setup(model);
  auto show = [&](const char* engine) {
    return [engine, text](const experiments::StepPoint& p) {
      if (text) print_point(engine, p);
    };
  };
  experiments::EmbeddedEngine embedded;
  row.dc = experiments::scan_critical_velocity(embedded, s, ns, tol, prec, show("dustcake"));
  // The embedded bisection takes milliseconds: its time to solution is the median of repeats of the bisection at
  // the converged step (at least --repeats, and until 0.5 s in all), each giving the same v_crit.
  if (const auto* c = row.dc.converged_point()) {
    double total = 0;
    for (int k = 0; k < std::max(3, o.repeats) || (total < 0.5 && k < 1000); ++k) {
      const auto again = experiments::scan_critical_velocity(embedded, s, {c->n}, tol, prec);
      if (!again.points[0].ok || again.points[0].vc.v_crit != c->vc.v_crit)
        throw std::runtime_error("the embedded bisection at n = " + std::to_string(c->n) + " is not reproducible");
      row.dc_repeat_s.push_back(again.points[0].wall_s);
      total += again.points[0].wall_s;
    }
  }
  if (!o.lammps) return row;
  const TempDir tmp("dustcake-bench-vcrit-" + model);
  lammps::EngineOptions eo;
  eo.root = tmp.path;
  lammps::LammpsEngine engine(eo);
  row.lammps_pair = lammps::LammpsEngine::uses_package(s.model) ? "dustcake" : "granular";
  try {
    if (!lammps::find_lmp()) throw std::runtime_error("lmp not found");
    engine.check(s);
    row.lmp = experiments::scan_critical_velocity(engine, s, ns, tol, prec, show("lammps"));
    row.lammps_ran = true;
    // LAMMPS's own integration time of each bisection (the runs n<N>-vcrit<k> under the root): the wall time
    // less the process start-ups, deck writing and parsing.
    for (const auto& p : row.lmp.points) {
      double sum = 0;
      for (int k = 0; k < p.vc.simulations; ++k) {
        char name[48];
        std::snprintf(name, sizeof name, "/n%d-vcrit%03d", p.n, k);
        sum += loop_time_log(tmp.path + name + "/log.lammps");
      }
      row.lammps_loop_s.push_back(sum);
    }
  } catch (const std::exception& e) {
    row.lammps_error = e.what();
  }
  return row;
}

// The figures of one engine's scan: the sequence and, at the converged step, v_crit, dt, wall time and steps.
void put_scan(Json& c, const std::string& engine, const experiments::StepScan& scan) {
  Json seq = Json::array();
  const experiments::StepPoint* last = scan.points.empty() ? nullptr : &scan.points.back();
  for (const auto& p : scan.points) {
    Json j = step_point_json(p);
    j["rel_to_finest"] = p.ok && last && last->ok ? Json(p.vc.v_crit / last->vc.v_crit - 1.0) : Json(nullptr);
    seq.push_back(j);
  }
  c["vcrit_sequence_" + engine] = seq;
  c["t_min_" + engine + "_s"] = scan.t_min;
  const experiments::StepPoint* p = scan.converged_point();
  const experiments::StepPoint* fine = scan.points.empty() ? nullptr : &scan.points.back();
  c["vcrit_finest_" + engine + "_m_per_s"] = fine && fine->ok ? Json(fine->vc.v_crit) : Json(nullptr);
  c["vcrit_" + engine + "_m_per_s"] = p ? Json(p->vc.v_crit) : Json(nullptr);
  c["dt_converged_" + engine + "_s"] = p ? Json(p->dt) : Json(nullptr);
  c["n_converged_" + engine] = p ? Json(p->n) : Json(nullptr);
  c["time_to_vcrit_" + engine + "_s"] = p ? Json(p->wall_s) : Json(nullptr);
  c["steps_to_vcrit_" + engine] = p ? Json(p->steps) : Json(nullptr);
  c["impacts_to_vcrit_" + engine] = p ? Json(p->vc.simulations) : Json(nullptr);
}

Json vcrit_json(const VcritRow& r, const Options& o) {
  const std::vector<int>& ns = o.vcrit_steps;
  const double tol = o.vcrit_tolerance;
  Json c = Json::object();
  c["case"] = "vcrit-pair";
  c["system"] = "two-grain head-on impact";
  c["material"] = kMaterial;
  c["radius_m"] = kR0;
  c["model"] = r.model;
  c["tolerance"] = tol;
  c["bisection_precision"] = o.vcrit_precision;
  c["steps_per_period"] = Json::Array(ns.begin(), ns.end());
  c["convergence_rule"] =
      "the largest dt = T_min/n whose v_crit and every finer step's lie within the tolerance of the finest step's";
  put_scan(c, "dustcake", r.dc);
  // The embedded time to solution: the median of the repeated bisections at the converged step.
  const double dc_time = r.dc_repeat_s.empty() ? 0.0 : median(r.dc_repeat_s);
  if (r.dc.converged_point()) {
    c["time_to_vcrit_dustcake_s"] = dc_time;
    c["time_to_vcrit_dustcake_all"] = Json::Array(r.dc_repeat_s.begin(), r.dc_repeat_s.end());
  }
  c["lammps_pair_style"] = r.lammps_pair.empty() ? Json(nullptr) : Json(r.lammps_pair);
  if (r.lammps_ran) {
    put_scan(c, "lammps", r.lmp);
    const auto* a = r.dc.converged_point();
    const auto* b = r.lmp.converged_point();
    c["time_to_vcrit_ratio"] = a && b && dc_time > 0 ? Json(b->wall_s / dc_time) : Json(nullptr);
    Json loops = Json::array();
    for (double x : r.lammps_loop_s) loops.push_back(x);
    c["lammps_loop_s_per_point"] = loops;
    const double loop = b ? r.lammps_loop_s[static_cast<std::size_t>(r.lmp.converged)] : 0.0;
    c["time_to_vcrit_lammps_loop_s"] = b ? Json(loop) : Json(nullptr);
    c["time_to_vcrit_loop_ratio"] = a && b && dc_time > 0 ? Json(loop / dc_time) : Json(nullptr);
    c["steps_to_vcrit_ratio"] = a && b && a->steps > 0 ? Json(static_cast<double>(b->steps) / a->steps) : Json(nullptr);
    c["dt_converged_ratio"] = a && b ? Json(a->dt / b->dt) : Json(nullptr);
    // The control: the same model on both engines gives the same converged v_crit within the tolerance.
    if (a && b) {
      const double d = std::abs(a->vc.v_crit - b->vc.v_crit) / b->vc.v_crit;
      c["vcrit_engines_rel_diff"] = d;
      c["vcrit_engines_agree"] = d <= tol;
    } else {
      c["vcrit_engines_rel_diff"] = nullptr;
      c["vcrit_engines_agree"] = nullptr;
    }
    const auto& fa = r.dc.points.back();
    const auto& fb = r.lmp.points.back();
    c["vcrit_finest_engines_rel_diff"] =
        fa.ok && fb.ok ? Json(std::abs(fa.vc.v_crit - fb.vc.v_crit) / fb.vc.v_crit) : Json(nullptr);
  } else {
    c["vcrit_lammps_m_per_s"] = nullptr;
    c["dt_converged_lammps_s"] = nullptr;
    c["time_to_vcrit_lammps_s"] = nullptr;
    c["time_to_vcrit_ratio"] = nullptr;
    if (!r.lammps_error.empty()) c["lammps_error"] = r.lammps_error;
  }
  return c;
}

void print_vcrit(const VcritRow& r) {
  auto line = [](const char* engine, const experiments::StepScan& s) {
    const auto& fine = s.points.back();
    std::printf("  %-9s v_crit / finest - 1 [%%]:", engine);
    for (const auto& q : s.points) {
      if (q.ok && fine.ok) std::printf("  n=%d %+.2f", q.n, 100.0 * (q.vc.v_crit / fine.vc.v_crit - 1.0));
      else std::printf("  n=%d failed", q.n);
    }
    std::printf("\n");
    const auto* p = s.converged_point();
    if (!p) {
      std::printf("  %-9s no converged step\n", engine);
      return;
    }
    std::printf("  %-9s converged at n = %d (dt = %.4g s): v_crit = %.6g m/s in %.4g s (%d impacts, %ld steps)\n", engine,
                p->n, p->dt, p->vc.v_crit, p->wall_s, p->vc.simulations, p->steps);
  };
  const double dc_time = r.dc_repeat_s.empty() ? 0.0 : median(r.dc_repeat_s);
  std::printf("v_crit %s:\n", r.model.c_str());
  line("dustcake", r.dc);
  if (!r.dc_repeat_s.empty())
    std::printf("  dustcake  the bisection at that step again, %zu times: median %.4g s\n", r.dc_repeat_s.size(), dc_time);
  if (r.lammps_ran) {
    line("lammps", r.lmp);
    const auto *a = r.dc.converged_point(), *b = r.lmp.converged_point();
    if (a && b)
      std::printf("  time to v_crit: LAMMPS / dustcake = %.3g (LAMMPS's loop time only: %.3g); v_crit differ by %.3g %%\n",
                  b->wall_s / dc_time, r.lammps_loop_s[static_cast<std::size_t>(r.lmp.converged)] / dc_time,
                  100.0 * std::abs(a->vc.v_crit - b->vc.v_crit) / b->vc.v_crit);
  } else if (!r.lammps_error.empty()) {
    std::printf("  lammps    not run: %s\n", r.lammps_error.c_str());
  }
  std::fflush(stdout);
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
    else if (a == "--cases") {
      o.cases = split(next());
      o.cases_given = true;
      if (o.cases.size() == 1 && o.cases[0] == "none") o.cases.clear();
    } else if (a == "--vcrit") o.vcrit = 1;
    else if (a == "--no-vcrit") o.vcrit = 0;
    else if (a == "--vcrit-steps") {
      o.vcrit_steps.clear();
      for (const auto& t : split(next())) o.vcrit_steps.push_back(std::atoi(t.c_str()));
    } else if (a == "--vcrit-tolerance") o.vcrit_tolerance = std::atof(next().c_str());
    else if (a == "--vcrit-precision") o.vcrit_precision = std::atof(next().c_str());
    else if (a == "--models") o.models = split(next());
    else if (a == "--order") {
      o.orders.clear();
      try {
        for (const auto& x : split(next())) o.orders.push_back(aggregate::parse_grain_order(x, "--order"));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dustcake_bench: %s\n", e.what());
        return 2;
      }
      if (o.orders.empty()) o.orders = {aggregate::GrainOrder::input};
    }
    else if (a == "--repeats") o.repeats = std::max(1, std::atoi(next().c_str()));
    else if (a == "--seconds") o.seconds = std::atof(next().c_str());
    else if (a == "--profile") o.profile_steps = std::atol(next().c_str());
    else if (a == "--threads") o.profile_threads = std::max(1, std::atoi(next().c_str()));
    else if (a == "-h" || a == "--help") {
      std::printf("usage: dustcake_bench [--json] [--lammps] [--quick] [--cases LIST|none] [--models LIST] [--repeats N] "
                  "[--seconds S] [--profile STEPS [--threads T]] [--order input,spatial]\n"
                  "                      [--vcrit|--no-vcrit] [--vcrit-steps N1,N2,...] [--vcrit-tolerance REL] [--vcrit-precision REL]\n"
                  "  cases: sc-block-1e4,sc-block-1e5,bpca-1e4,dense-1e4 (and sc-block-64); models: default,lammps-2021\n"
                  "  --vcrit: the time to a converged v_crit (two grains, dt = T_min/n for n in --vcrit-steps, default\n"
                  "  5,10,20,50,100,200,500,1000; tolerance default 0.01, bisection precision default tolerance/4);\n"
                  "  on with --lammps unless --cases is given\n");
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
  if (o.vcrit < 0) o.vcrit = o.lammps && !o.cases_given ? 1 : 0;
  if (o.vcrit) {
    const bool steps_ok = !o.vcrit_steps.empty() &&
                          std::all_of(o.vcrit_steps.begin(), o.vcrit_steps.end(), [](int n) { return n >= 3; }) &&
                          std::is_sorted(o.vcrit_steps.begin(), o.vcrit_steps.end()) &&
                          std::adjacent_find(o.vcrit_steps.begin(), o.vcrit_steps.end()) == o.vcrit_steps.end();
    if (!steps_ok) {
      std::fprintf(stderr, "dustcake_bench: --vcrit-steps: integers >= 3, strictly increasing (dt = T_min / n)\n");
      return 2;
    }
    if (!(o.vcrit_tolerance >= 1e-6 && o.vcrit_tolerance <= 0.1)) {
      std::fprintf(stderr, "dustcake_bench: --vcrit-tolerance %g: allowed 1e-6 .. 0.1\n", o.vcrit_tolerance);
      return 2;
    }
    if (o.vcrit_precision < 0) o.vcrit_precision = 0.25 * o.vcrit_tolerance;
    if (!(o.vcrit_precision >= 1e-7 && o.vcrit_precision <= o.vcrit_tolerance)) {
      std::fprintf(stderr, "dustcake_bench: --vcrit-precision %g: allowed 1e-7 .. the tolerance %g\n", o.vcrit_precision,
                   o.vcrit_tolerance);
      return 2;
    }
  }
  if (o.profile_steps > 0) {  // in-process, one thread unless --threads: for callgrind / perf
    const Case cs = make_case(o.cases.at(0));
    set_threads(1);
    System sys(cs.agg, engine_options(o.models.at(0), o.orders.at(0)));
    const auto v0 = initial_velocities(sys.size());
    for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_velocity(i, v0[static_cast<std::size_t>(sys.input_index(i))]);
    Stepper st(cs, sys);
    for (int k = 0; k < 3; ++k) st();
    set_threads(o.profile_threads);
    // the steps' CPU time on this thread (the load of other processes changes it less than the wall time; with
    // --threads T > 1 only the calling thread's share)
    auto cpu_now = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const long ev0 = sys.events().onsets + sys.events().ruptures, rb0 = sys.neighbor_rebuilds();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_now();
    profiled_steps(st, o.profile_steps);
    const double cpu = cpu_now() - c0;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto E = sys.energies();
    std::printf("%s/%s: %ld steps, %zu contacts, balance %.17g J, K %.17g J\n", cs.name.c_str(), o.models[0].c_str(),
                o.profile_steps, sys.contacts().size(), E.balance(), E.kinetic());
    std::printf("  %d thread(s): %.3g s wall, %.3g us a step; %ld events, %ld neighbour rebuilds in the steps\n",
                o.profile_threads, el, 1e6 * el / static_cast<double>(o.profile_steps),
                sys.events().onsets + sys.events().ruptures - ev0, sys.neighbor_rebuilds() - rb0);
    std::printf("steps: %.4g CPU-s, %.4g particle-steps per CPU-s%s\n", cpu,
                static_cast<double>(sys.size()) * static_cast<double>(o.profile_steps) / cpu,
                o.profile_threads > 1 ? " (the calling thread's CPU only)" : "");
    const Locality loc = locality(sys);
    std::printf("grain order %s: of two threads' halves, %.4f of the contacts cross, %.4f of the contact ends are foreign\n",
                grain_order_name(o.orders.at(0)), loc.cross, loc.foreign);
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
    for (const auto& model : o.models)
    for (const auto order : o.orders) {
      EngineResult er;
      try {
        er = run_engine(cs, model, order, o);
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
      c["grain_order"] = aggregate::grain_order_name(order);
      c["cross_half_contacts"] = er.loc0.cross;
      c["foreign_contact_ends"] = er.loc0.foreign;
      c["cross_half_contacts_end"] = er.loc1.cross;
      c["foreign_contact_ends_end"] = er.loc1.foreign;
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
        const std::string label = order == aggregate::GrainOrder::input ? model : model + "/" + grain_order_name(order);
        std::printf("%-14s %-12s %7zu %6.2f %10.4g %10.4g %10s %10s %8s %8.2f %9.0f %9s\n", cs.name.c_str(), label.c_str(),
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
  if (o.vcrit) {
    Json rows = Json::array();
    if (!o.json)
      std::printf("\ntime to a converged v_crit (two grains, %s, r0 = %g m, tolerance %g, bisection to %g; dt = T_min/n)\n",
                  kMaterial, kR0, o.vcrit_tolerance, o.vcrit_precision);
    // The lammps-2021 model first: the same physics on both engines, the control.
    std::vector<std::string> models = o.models;
    std::stable_partition(models.begin(), models.end(), [](const std::string& m) { return m == "lammps-2021"; });
    for (const auto& model : models) {
      try {
        if (!o.json) std::printf("model %s\n", model.c_str());
        const VcritRow r = run_vcrit(model, o, !o.json);
        if (!o.json) print_vcrit(r);
        rows.push_back(vcrit_json(r, o));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dustcake_bench: v_crit %s: %s\n", model.c_str(), e.what());
        rc = 1;
      }
    }
    out["vcrit"] = rows;
  }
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
