// The monotone smooth a table's values inside the simulated range come from (tables/smooth.hpp): isotonic
// regression by pool-adjacent-violators, and the penalised smoother that stays inside the data's band.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/smooth.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

TEST_CASE("smooth: isotonic regression pools adjacent violators with their weights") {
  // Hand-worked: (1, 3, 2, 4) equal weights -> (1, 2.5, 2.5, 4); weights (1, 1, 3, 1) -> the pool is (3 + 6)/4.
  CHECK(isotonic_regression({1, 3, 2, 4}, {1, 1, 1, 1}) == std::vector<double>{1, 2.5, 2.5, 4});
  CHECK(isotonic_regression({1, 3, 2, 4}, {1, 1, 3, 1}) == std::vector<double>{1, 2.25, 2.25, 4});
  // A decreasing run pools completely into its weighted mean.
  CHECK(isotonic_regression({3, 2, 1}, {1, 1, 1}) == std::vector<double>{2, 2, 2});
  // Non-decreasing data are left alone.
  CHECK(isotonic_regression({1, 1, 2, 5}, {1, 2, 3, 4}) == std::vector<double>{1, 1, 2, 5});
  CHECK_THROWS_AS(isotonic_regression({1, 2}, {1, 0}), InputError);
}

TEST_CASE("smooth: stays inside the band, monotone, and removes noise on a known curve") {
  // 40 bins of a Sirono curve with 5 % log-normal scatter (fixed seeds): the smooth is non-decreasing, every point
  // within 2 sigma of its datum, chi2/point <= 1, and its rms error against the truth is below the data's.
  const sirono::StrengthParams truth{1000.0, 0.05, 0.6, 0.8, 1.0};
  int better = 0;
  double sum_data = 0, sum_smooth = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 0.05);
    std::vector<double> phi, y, s;
    for (int i = 0; i < 40; ++i) {
      phi.push_back(0.12 + 0.01 * i);
      y.push_back(sirono::branch(truth, phi.back()) * std::exp(n(rng)));
      s.push_back(0.05);
    }
    const SmoothResult r = monotone_smooth(phi, y, s);
    REQUIRE(r.value.size() == phi.size());
    double e_data = 0, e_smooth = 0;
    for (std::size_t i = 0; i < phi.size(); ++i) {
      if (i > 0) CHECK(r.value[i] >= r.value[i - 1]);
      CHECK(std::abs(std::log(r.value[i] / y[i])) <= 2.0 * s[i] * (1 + 1e-12));
      const double t = sirono::branch(truth, phi[i]);
      e_data += std::pow(std::log(y[i] / t), 2);
      e_smooth += std::pow(std::log(r.value[i] / t), 2);
    }
    CHECK(r.chi2_per_point <= 1.0 + 1e-12);
    CHECK(r.outside_band == 0);
    CHECK(r.max_pull <= 2.0 + 1e-9);
    if (e_smooth < e_data) ++better;
    sum_data += e_data;
    sum_smooth += e_smooth;
  }
  // The smoother is closer to the truth than the data in every realisation and removes most of the squared noise
  // overall (it may follow a 2-sigma excursion where the band requires it, so not the ~8x of a 5-parameter fit).
  MESSAGE("squared error of the smooth / of the data: " << sum_smooth / sum_data);
  CHECK(better == 20);
  CHECK(sum_smooth < 0.5 * sum_data);
}

TEST_CASE("smooth: a power law is kept exactly, data that fall are pooled and reported") {
  std::vector<double> phi, y, s;
  for (int i = 0; i < 12; ++i) {
    phi.push_back(0.1 + 0.03 * i);
    y.push_back(5.0 * std::pow(phi.back(), 3.7));
    s.push_back(0.02);
  }
  const SmoothResult r = monotone_smooth(phi, y, s);
  CHECK(r.lambda > 1e3);  // the largest penalty: the curvature of a power law in log-log is zero
  // (to 1e-6: at lambda ~ 1e8 x the weights the solve is conditioned ~1e8, so round-off reaches ~1e-8)
  for (std::size_t i = 0; i < phi.size(); ++i) CHECK_REL(r.value[i], y[i], 1e-6);
  // A bin that drops by 10 sigma cannot be followed by a monotone curve: pooled, non-decreasing, reported.
  std::vector<double> yd = y;
  yd[6] = y[5] * 0.8;
  const SmoothResult d = monotone_smooth(phi, yd, s);
  for (std::size_t i = 1; i < phi.size(); ++i) CHECK(d.value[i] >= d.value[i - 1]);
  CHECK(d.outside_band > 0);
  CHECK(d.method.find("outside the band") != std::string::npos);
  CHECK_THROWS_AS(monotone_smooth({0.2, 0.1}, {1, 2}, {0.1, 0.1}), InputError);
  CHECK_THROWS_AS(monotone_smooth({0.1, 0.2}, {1, -2}, {0.1, 0.1}), InputError);
  // One or two points: isotonic only.
  CHECK_REL(monotone_smooth({0.3}, {7.0}, {0.1}).value.at(0), 7.0, 1e-15);
}
