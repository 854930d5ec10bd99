// Sound speeds (PD08 eqs. 4.29, 4.33; physics.md Table E), damping constant, the paper's cake filling factor.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/geometry.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/core/units.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::contact;
namespace u = dustcake::units;

namespace {
struct Chain {
  double r0, m, delta0, k_n, gamma;
};
Chain chain_of(const char* name, double r0) {
  const Material mat = find_material(name);
  const auto p = pair_properties(mat, r0, Geometry::sphere_sphere);
  return {r0, sphere_mass(r0, mat.density), p.jkr.delta0, p.jkr.k_n, mat.surface_energy};
}
}  // namespace

TEST_CASE("chain sound speed, PD08 silica: seed 513 / 503 m/s, recomputed 513.8 / 503.5") {
  const Chain c = chain_of("silica-pd08", 0.6e-6);
  CHECK_PRINTED(chain_sound_speed(0, c.r0, c.delta0, c.k_n, c.m), 513.8, 4);
  CHECK_PRINTED(chain_sound_speed(50, c.r0, c.delta0, c.k_n, c.m), 503.5, 4);
  CHECK_PRINTED(chain_sound_speed(50, c.r0, c.delta0, c.k_n, c.m, ChainSprings::n_minus_one), 508.6, 4);
  // The seed's printed values (3 digits): 513 and 503 m/s; 513.75 rounds to 514, the seed truncates.
  CHECK(std::abs(chain_sound_speed(0, c.r0, c.delta0, c.k_n, c.m) - 513.0) < 1.0);
  CHECK_PRINTED(chain_sound_speed(50, c.r0, c.delta0, c.k_n, c.m), 503, 3);
  // The seed's "3 %" between 512 and 503 m/s is 1.8 % (section 9.7).
  CHECK_PRINTED(512.0 / chain_sound_speed(50, c.r0, c.delta0, c.k_n, c.m) - 1.0, 0.017, 2);
}

TEST_CASE("simulated-chain bookkeeping: 1.16e-7 s over 99 (r0 - delta0) or 49 (2 r0 - delta0)") {
  const Chain c = chain_of("silica-pd08", 0.6e-6);
  CHECK_PRINTED(99 * (c.r0 - c.delta0) / 1.16e-7, 511.9, 4);
  CHECK_PRINTED(49 * (2 * c.r0 - c.delta0) / 1.16e-7, 506.8, 4);
}

TEST_CASE("rolling sound speed: 16.5 m/s needs 6 pi gamma (physics.md section 7)") {
  const Chain c = chain_of("silica-pd08", 0.6e-6);
  auto cr = [&](RollingSpring s, int n) {
    return chain_sound_speed(n, c.r0, c.delta0, rolling_spring_constant(s, c.gamma), c.m);
  };
  CHECK_PRINTED(cr(RollingSpring::pd08, 50), 16.48, 4);
  CHECK_PRINTED(cr(RollingSpring::pd08, 50), 16.5, 3);  // the seed's number
  CHECK_PRINTED(cr(RollingSpring::pd08, 0), 16.82, 4);
  CHECK_PRINTED(cr(RollingSpring::no_slip, 50), 11.66, 4);
  CHECK_PRINTED(cr(RollingSpring::wada, 50), 23.31, 4);
  // r0 = 0.75 um silica, n -> infinity: 15.05 (6 pi gamma) and 21.28 m/s (12 pi gamma)
  const Chain c75 = chain_of("silica-pd08", 0.75e-6);
  CHECK_PRINTED(chain_sound_speed(0, c75.r0, c75.delta0, rolling_spring_constant(RollingSpring::pd08, c75.gamma), c75.m),
                15.05, 4);
  CHECK_PRINTED(chain_sound_speed(0, c75.r0, c75.delta0, rolling_spring_constant(RollingSpring::wada, c75.gamma), c75.m),
                21.28, 4);
}

TEST_CASE("ice sound speeds: 100 aligned 0.1 um DT97-ice grains give the seed's 885 / 250 m/s") {
  const Chain c = chain_of("ice-dt97", 0.1e-6);
  const double chain = chain_sound_speed(100, c.r0, c.delta0, c.k_n, c.m);
  const double roll = chain_sound_speed(100, c.r0, c.delta0, rolling_spring_constant(RollingSpring::pd08, c.gamma), c.m);
  CHECK_PRINTED(chain, 884.8, 4);
  CHECK_PRINTED(roll, 252.4, 4);
  CHECK_PRINTED(chain, 885, 3);
  CHECK_PRINTED(roll, 250, 2);
  // With gamma = 100 (ice-wada), which the seed claims to use, the numbers would be 716.5 / 132.1 (section 9.5).
  const Chain w = chain_of("ice-wada", 0.1e-6);
  CHECK_PRINTED(chain_sound_speed(100, w.r0, w.delta0, w.k_n, w.m), 716.5, 4);
  CHECK_PRINTED(chain_sound_speed(100, w.r0, w.delta0, rolling_spring_constant(RollingSpring::pd08, w.gamma), w.m), 132.1, 4);
}

TEST_CASE("chain formula limits: Mouraille's granular chain (r = 1 mm, 2000 kg/m^3, k = 1e5 N/m) ~ 219 m/s") {
  const double m = sphere_mass(1e-3, 2000.0);
  CHECK_PRINTED(chain_sound_speed(0, 1e-3, 0.0, 1e5, m), 219, 3);
  CHECK_THROWS_AS(chain_sound_speed(1, 1e-6, 0.0, 1.0, 1.0), InputError);
}

TEST_CASE("weak damping: c = mu ln20 / (100 T)") {
  const double mu = 1.2e-15, k = 440.0;
  const double T = vibration_period(mu, k);
  CHECK_REL(T, 2 * std::numbers::pi * std::sqrt(mu / k), 1e-15);
  const double c = weak_damping_constant(mu, k);
  CHECK_REL(c, mu * std::log(20.0) / (100 * T), 1e-14);
  // Energy left after 100 periods with E ~ exp(-c t / mu) is 5 %.
  CHECK_REL(std::exp(-c * 100 * T / mu), 0.05, 1e-12);
  CHECK_THROWS_AS(weak_damping_constant(mu, k, 1.5), InputError);
}

TEST_CASE("the paper's cake: 291 grains of 0.6 um in a d = h = 13.2 um cylinder have phi = 0.1458") {
  const double V = geometry::cylinder_volume(13.2e-6, 13.2e-6);
  CHECK_REL(geometry::filling_factor(291, 0.6e-6, V), 0.1458, 1e-3);
  CHECK_PRINTED(geometry::filling_factor(291, 0.6e-6, V), 0.146, 3);  // the seed's 0.146
}
