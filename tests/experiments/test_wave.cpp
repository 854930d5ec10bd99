// Sound speed in an aggregate: the response-time criterion on a straight chain against the engine's chain
// experiment (experiments::simulate_chain, `wave chain`), threshold monotonicity, and input errors.
#include <doctest/doctest.h>

#include <algorithm>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
aggregate::Aggregate chain50() {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::chain;
  o.grains = 50;
  return aggregate::build(o);
}
WaveSetup chain_setup(double threshold) {
  WaveSetup s;
  s.direction = Eigen::Vector3d::UnitX();
  s.force = 1e-7;  // on grain 0; F/k_n = 2.3e-10 m (k_n = 440 N/m), far below the breaking force
  s.threshold = threshold;
  s.model = nbody::ModelConfig::normal_only();  // as `wave chain` (normal JKR only)
  s.far_fraction = 0.02;                        // the last grain
  return s;
}
}  // namespace

TEST_CASE("wave on a chain: far-end speed vs the engine's chain sound speed") {
  experiments::ChainSetup cs;
  cs.material = find_material("silica-pd08");
  cs.radius = 0.6e-6;
  cs.grains = 50;
  const double c_chain = experiments::simulate_chain(cs).speed(experiments::Arrival::velocity_peak);  // 505.9 m/s
  const auto chain = chain50();
  // A constant-force step spreads as it travels (dispersive discrete chain): a displacement threshold times
  // the leading edge of the front, which runs ahead of the velocity peak. The lead shrinks as the threshold
  // grows; at threshold = F/k_n (2e-10 m) it is below 10 %, and it is never negative.
  const auto r_small = simulate_wave(chain, chain_setup(1e-12));
  const auto r_mid = simulate_wave(chain, chain_setup(5e-11));
  const auto r_big = simulate_wave(chain, chain_setup(2e-10));
  CHECK(r_small.responded == 49);
  CHECK(r_small.pushed == 1);
  CHECK(r_small.far_mean_speed > r_mid.far_mean_speed);
  CHECK(r_mid.far_mean_speed > r_big.far_mean_speed);
  CHECK(r_big.far_mean_speed > c_chain);
  CHECK(r_big.far_mean_speed < 1.10 * c_chain);
  // Distance of the last grain: 49 (2 r0 - delta0).
  CHECK_REL(r_big.length, 49 * aggregate::contact_distance(cs.material, cs.radius, cs.radius), 1e-12);
}

TEST_CASE("wave: response times increase with distance along a chain") {
  const auto r = simulate_wave(chain50(), chain_setup(5e-11));
  std::vector<WaveGrain> g = r.grains;
  std::sort(g.begin(), g.end(), [](const WaveGrain& a, const WaveGrain& b) { return a.distance < b.distance; });
  bool monotonic = true;
  for (std::size_t k = 1; k < g.size(); ++k) monotonic = monotonic && g[k].time > g[k - 1].time;
  CHECK(monotonic);
}

TEST_CASE("wave: input errors name the parameter") {
  auto s = chain_setup(1e-12);
  s.force = -1;
  CHECK_THROWS_WITH_AS(simulate_wave(chain50(), s), doctest::Contains("--force"), InputError);
  CHECK_THROWS_WITH_AS(parse_response("peak"), doctest::Contains("--criterion"), InputError);
}
