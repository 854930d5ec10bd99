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

TEST_CASE("experiments: PD08 compression between wall grains compacts the cake like flat walls do") {
  // Wall grains of 100 um against true flat walls, 0.1 m/s to 60 % height reduction (docs/validation.md,
  // "Wall grains: the pointer-update bug"). The wall grains' sag over the cake (0.26-1 um) is small, so both
  // must give the same compaction: phi within 0.01 at equal height, the interval-mean pressure within a factor 2
  // once it is above 100 Pa (the measured ratio is 0.56-0.75), the coordination rising (a compaction), and a
  // lateral growth near the lab's x1.6 (Blum & Schraepler 2004). Before the unequal-radii pointer fix the
  // wall-grain run had P_mean ~ 25 Pa throughout, coordination falling to 1.1 and hull growth x2.5.
  auto run = [](WallKind w) {
    CompressSetup s;
    s.wall_speed = 0.1;  // quasi-static within 0.01 in phi(height) against 0.05 m/s (docs/validation.md)
    s.max_compression = 0.6;
    s.walls = w;
    Compression c(pd08_cake(), s);
    c.advance();
    return c.samples();
  };
  const auto g = run(WallKind::grains);
  const auto f = run(WallKind::flat);
  REQUIRE(g.size() > 100);
  REQUIRE(f.size() > 100);
  const auto& a = g.front();
  const auto& b = g.back();
  std::printf("compress (wall grains): phi %.4f -> %.4f, P_mean %.3g Pa, growth hull %.2f gyration %.2f, coord %.2f -> %.2f\n",
              a.filling_factor, b.filling_factor, b.pressure_mean, b.growth_hull, b.growth_gyration, a.coordination,
              b.coordination);
  CHECK(a.filling_factor > 0.13);
  CHECK(a.filling_factor < 0.16);
  CHECK(b.filling_factor > a.filling_factor + 0.06);  // compaction
  CHECK(b.coordination > a.coordination + 0.6);       // contacts form as it compacts (1.8 -> 2.8)
  CHECK(b.growth_hull > 1.2);                         // lateral spreading, lab x1.6
  CHECK(b.growth_hull < 2.0);
  // Block means over the last 20 % of each run (equal height ranges: same travel, same sampling).
  auto tail_mean = [](const std::vector<CompressSample>& v, double CompressSample::*m) {
    const std::size_t k0 = v.size() * 4 / 5;
    double sum = 0;
    for (std::size_t k = k0; k < v.size(); ++k) sum += v[k].*m;
    return sum / static_cast<double>(v.size() - k0);
  };
  const double phig = tail_mean(g, &CompressSample::filling_factor), phif = tail_mean(f, &CompressSample::filling_factor);
  const double Pg = tail_mean(g, &CompressSample::pressure_mean), Pf = tail_mean(f, &CompressSample::pressure_mean);
  std::printf("last 20 %%: phi %.4f (grains) vs %.4f (flat), P_mean %.3g vs %.3g Pa\n", phig, phif, Pg, Pf);
  CHECK(std::abs(phig - phif) < 0.01);
  REQUIRE(Pf > 100.0);
  CHECK(Pg / Pf > 0.5);
  CHECK(Pg / Pf < 2.0);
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
