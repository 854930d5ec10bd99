// Fit quality figures and the degenerate-fit rule (tables/quality.hpp) on synthetic data with known truth: a good
// fit is not flagged; a fit that ends on its bound, one with an error larger than its value, and one with the
// wrong functional form are.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/io.hpp"
#include "dustcake/tables/quality.hpp"
#include "support/approx.hpp"
#include "tables/table_fixtures.hpp"

using namespace dustcake;
using namespace dustcake::tables;

namespace {

struct Data {
  std::vector<double> phi, q, sl;
};
Data noisy(const std::function<double(double)>& f, double lo, double hi, int n, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  Data d;
  for (int i = 0; i < n; ++i) {
    d.phi.push_back(lo + (hi - lo) * i / (n - 1));
    d.q.push_back(f(d.phi.back()) * std::exp(noise * z(rng)));
    d.sl.push_back(noise);
  }
  return d;
}

}  // namespace

TEST_CASE("quality: a good Sirono fit is not flagged") {
  const sirono::StrengthParams truth{1000.0, 0.05, 0.6, 0.8, 1.0};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Data d = noisy([&](double p) { return sirono::branch(truth, p); }, 0.12, 0.5, 39, 0.05, seed);
    FitOptions o;
    o.sigma_ln = d.sl;
    const FitRecord f = fit_sirono_strength(d.phi, d.q, o);
    const FitQuality q = assess_fit(f, d.phi, d.q, d.sl);
    CAPTURE(q.summary());
    CHECK_FALSE(q.degenerate);
    CHECK(q.at_bound.empty());
    CHECK(q.dof == 39 - 4);
    CHECK(q.chi2_dof > 0.3);  // chi2/dof of a right model with the right errors: 1 +- 0.24 (35 dof), 3 sigma
    CHECK(q.chi2_dof < 1.75);
    CHECK(q.max_relative_error < 1.0);
    CHECK(q.band_coverage > 0.55);  // each point: |r| <= sqrt(s^2 + s_fit^2), >= 68 % expected
  }
}

TEST_CASE("quality: a fit that sits on its bound is flagged degenerate") {
  // A pure power law shows no divergence: the Sirono fit runs phimax to its bound 1 (the silica case).
  const Data d = noisy([](double p) { return 2e4 * std::pow(p, 5.0); }, 0.12, 0.5, 39, 0.03, 7);
  FitOptions o;
  o.sigma_ln = d.sl;
  const FitRecord f = fit_sirono_strength(d.phi, d.q, o);
  const FitQuality q = assess_fit(f, d.phi, d.q, d.sl);
  CAPTURE(q.summary());
  CHECK(q.degenerate);
  REQUIRE(!q.at_bound.empty());
  CHECK(q.at_bound.front().find("phimax") != std::string::npos);
  CHECK(q.summary().rfind("DEGENERATE", 0) == 0);
}

TEST_CASE("quality: an error larger than the value, and a wrong form, are flagged") {
  // A nearly flat quantity over a narrow range with 40 % scatter: the exponent's error exceeds its value.
  const Data d = noisy([](double p) { return 100.0 * std::pow(p, 0.05); }, 0.25, 0.3, 5, 0.4, 3);
  FitOptions o;
  o.sigma_ln = d.sl;
  const FitRecord f = fit_power_law(d.phi, d.q, "x_power_law", "x", "Pa", 0, o);
  const FitQuality q = assess_fit(f, d.phi, d.q, d.sl);
  CAPTURE(q.summary());
  CHECK(q.degenerate);
  CHECK(q.worst_parameter == "n");
  CHECK(q.max_relative_error > 1.0);
  // A power law through a Sirono curve from 0.12 to 0.55 with 1 % errors: chi2/dof far above 10.
  const sirono::StrengthParams truth{1000.0, 0.05, 0.6, 0.8, 1.0};
  const Data w = noisy([&](double p) { return sirono::branch(truth, p); }, 0.12, 0.55, 30, 0.01, 4);
  FitOptions ow;
  ow.sigma_ln = w.sl;
  const FitRecord g = fit_power_law(w.phi, w.q, "y_power_law", "compressive_strength", "Pa", 0, ow);
  const FitQuality qg = assess_fit(g, w.phi, w.q, w.sl);
  CAPTURE(qg.summary());
  CHECK(qg.degenerate);
  CHECK(qg.chi2_dof > 10.0);
  CHECK(qg.at_bound.empty());
}

TEST_CASE("quality: the figures are stored in the fit record and survive HDF5 and CSV") {
  Table t = synthetic_demo_table(5);
  REQUIRE(stored_quality(t.fits[0]).has_value());
  const FitQuality q0 = *stored_quality(t.fits[0]);
  dustcake::test::TempPath h("q.h5"), c("q.csv");
  write_hdf5(t, h.path);
  write_csv(t, c.path);
  for (const Table& r : {read_hdf5(h.path), read_csv(c.path)}) {
    const auto q = stored_quality(r.fits[0]);
    REQUIRE(q.has_value());
    CHECK(q->degenerate == q0.degenerate);
    CHECK(q->chi2_dof == q0.chi2_dof);
    CHECK(q->band_coverage == q0.band_coverage);
    CHECK(q->summary() == q0.summary());
  }
  // A record without figures (a file from before them) reports none.
  FitRecord bare = t.fits[0];
  bare.extra_numbers.clear();
  bare.extra_text.clear();
  CHECK_FALSE(stored_quality(bare).has_value());
  CHECK_FALSE(flagged_degenerate(bare));
}
