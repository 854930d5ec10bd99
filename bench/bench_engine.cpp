// N-body engine benchmark: particle-steps per second for a dense simple-cubic block of silica grains
// (every neighbour bonded at 1.3 delta0; all Wada springs and pd08 damping on; small random velocities) of
// ~1e3, 1e4 and 1e5 grains on 1 and 2 OpenMP threads, with ratios to the 1-thread 1e3 baseline of the same run.
// Run with `cmake --build build --target bench` (or ./build/bin/dustcake_bench [--quick]).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#endif

#include "dustcake/contact/pair.hpp"
#include "dustcake/aggregate/builders.hpp"
#include "dustcake/nbody/system.hpp"

using namespace dustcake;
using namespace dustcake::nbody;

namespace {
aggregate::Aggregate cubic_block(int n, double spacing, double r) {
  return aggregate::bonded_cubic_block(n, n, n, spacing, r, "silica-pd08");
}

double particle_steps_per_second(int n, int threads, double min_seconds) {
#ifdef DUSTCAKE_WITH_OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  const double r0 = 0.6e-6;
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  EngineOptions opt;
  opt.model = ModelConfig{};
  opt.model[nbody::Kind::damping] = "pd08";
  System sys(cubic_block(n, 2 * r0 - 1.3 * p.jkr.delta0, r0), opt);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.0, 0.01);
  for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_velocity(i, Eigen::Vector3d(N(rng), N(rng), N(rng)));
  sys.run(2);  // set-up and warm-up
  long steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double el = 0;
  do {
    sys.step();
    ++steps;
    el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (el < min_seconds || steps < 3);
  return static_cast<double>(sys.size()) * steps / el;
}
}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const double min_s = quick ? 0.2 : 2.0;
  const int sides[] = {10, 22, 46};  // 1000, 10648, 97336 grains
  std::printf("dustcake_bench: N-body engine, simple-cubic silica block (r0 = 0.6 um, 3 bonds/grain), all Wada "
              "springs + pd08 damping\n");
  std::printf("%-10s %-8s %-22s %-10s\n", "grains", "threads", "particle-steps/s", "ratio");
  double base = 0;
  for (int side : sides) {
    for (int th : {1, 2}) {
      const double r = particle_steps_per_second(side, th, min_s);
      if (base == 0) base = r;
      std::printf("%-10d %-8d %-22.4g %-10.3f\n", side * side * side, th, r, r / base);
      std::fflush(stdout);
    }
  }
  return 0;
}
