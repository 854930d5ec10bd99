// Long validation runs of the compression and sound-speed experiments (`ctest -L validation`, or
// ./build/tests/dustcake_validation -tc='experiments*'). Shape checks of docs/validation.md "Compression" and
// "Sound speed" on the PD08 cake (RBD recipe of docs/aggregates.md, 292 grains, phi = 0.146). Several minutes.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/wave.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
aggregate::Aggregate pd08_cake() {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::rbd;
  o.periodic = true;
  aggregate::CutShape c;
  c.kind = "cylinder";
  c.diameter = c.height = 13.2e-6;
  const double nan = std::nan("");
  c.centre = Eigen::Vector3d(nan, nan, nan);
  o.cut = c;
  o.target_filling_factor = 0.1458;
  o.seed = 1;
  return aggregate::build(o);
}
}  // namespace

TEST_CASE("experiments: PD08 compression between wall grains compacts the cake and widens it") {
  CompressSetup s;
  s.wall_speed = 0.1;         // quasi-static within 0.01 in phi(height) against 0.05 m/s (docs/validation.md)
  s.max_compression = 0.6;
  Compression c(pd08_cake(), s);
  c.advance();
  REQUIRE(c.samples().size() > 100);
  const auto& a = c.samples().front();
  const auto& b = c.samples().back();
  std::printf("compress: phi %.4f -> %.4f, P_mean %.3g Pa, growth hull %.2f gyration %.2f, %ld steps\n",
              a.filling_factor, b.filling_factor, b.pressure_mean, b.growth_hull, b.growth_gyration, c.steps());
  CHECK(a.filling_factor > 0.13);
  CHECK(a.filling_factor < 0.16);
  CHECK(b.filling_factor > a.filling_factor + 0.08);  // compaction
  CHECK(b.growth_hull > 1.5);                         // lateral spreading (PD08: ~4x, 40 %)
  CHECK(b.growth_gyration > 1.2);
}

TEST_CASE("experiments: sound speed in the PD08 cake grows with the push force") {
  WaveSetup s;
  const auto cake = pd08_cake();
  s.force = 5e-8;
  const auto lo = simulate_wave(cake, s);
  s.force = 5e-6;
  const auto hi = simulate_wave(cake, s);
  std::printf("wave: far-end speed %.2f m/s (5e-8 N), %.2f m/s (5e-6 N)\n", lo.far_mean_speed, hi.far_mean_speed);
  // PD08: ~20 and ~60 m/s; the order of magnitude and the increase with force are what is checked.
  CHECK(lo.far_mean_speed > 5.0);
  CHECK(lo.far_mean_speed < 60.0);
  CHECK(hi.far_mean_speed > 2.0 * lo.far_mean_speed);
  CHECK(hi.far_mean_speed < 200.0);
}
