// Fits: recovery of known parameters from model points with fixed-seed noise, covariance sanity
// (pull distribution), residual rms; the miluphcuda form itself.
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <random>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/fits.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

namespace {

struct Samples {
  std::vector<double> phi, q;
};

Samples sirono_samples(const sirono::StrengthParams& p, double lo, double hi, int n, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  Samples s;
  for (int i = 0; i < n; ++i) {
    const double phi = lo + (hi - lo) * i / (n - 1);
    s.phi.push_back(phi);
    s.q.push_back(sirono::branch(p, phi) * std::exp(g(rng)));
  }
  return s;
}

}  // namespace

TEST_CASE("sirono: the miluphcuda form, plateau, cut-off and jump") {
  const sirono::StrengthParams p{500.0, 0.05, 0.7, 0.6, 2.0};
  // Plateau below/at 0.125, DBL_MAX at/above 0.58.
  CHECK(sirono::miluphcuda_strength(p, 0.1) == 2.0 * 31.45166);
  CHECK(sirono::miluphcuda_strength(p, 0.125) == 2.0 * 31.45166);
  CHECK(sirono::miluphcuda_strength(p, 0.58) == DBL_MAX);
  // Branch by hand: alpha pm ((phimax - phi0)/(phimax - phi) - 1)^(delta * 2.302585).
  const double by_hand = 2.0 * 500.0 * std::pow((0.7 - 0.05) / (0.7 - 0.3) - 1.0, 0.6 * 2.302585);
  CHECK(sirono::miluphcuda_strength(p, 0.3) == by_hand);
  CHECK(sirono::branch(p, 0.3) == by_hand);
  // The jump at 0.125 is the branch there minus the plateau.
  CHECK_REL(sirono::jump_at_plateau(p), sirono::branch(p, 0.125) - 2.0 * 31.45166, 1e-15);
  // A parameter set tuned so that the branch meets the plateau has no jump: pm chosen for it.
  sirono::StrengthParams c = p;
  c.pm = 31.45166 / std::pow((c.phimax - c.phi0) / (c.phimax - 0.125) - 1.0, c.delta * 2.302585);
  CHECK(test::abs_small(sirono::jump_at_plateau(c), 1e-12));
  // NaN where phi < phi0 (negative base): the trap the emitter guards against.
  CHECK(std::isnan(sirono::branch(sirono::StrengthParams{500, 0.2, 0.7, 0.6, 1}, 0.15)));
  // T = 10^(2.8 + 1.48 phi) Pa
  CHECK_REL(sirono::miluphcuda_tensile(0.5), std::pow(10.0, 3.54), 1e-15);
}

TEST_CASE("fits: Sirono parameters recovered from noisy model points (fixed seed)") {
  const sirono::StrengthParams truth{800.0, 0.08, 0.64, 0.7, 1.0};
  const auto s = sirono_samples(truth, 0.15, 0.55, 40, 0.05, 2024);
  const FitRecord f = fit_sirono_strength(s.phi, s.q);
  CHECK(f.name == "sirono_geretshauser");
  CHECK(f.n_points == 40);
  CHECK(f.phi_min == 0.15);
  CHECK(f.phi_max == 0.55);
  // Each parameter within 3 sigma of the truth, and sigma small enough to mean something (< 25 %).
  for (auto [name, val] : {std::pair{"pm", truth.pm}, {"phi0", truth.phi0}, {"phimax", truth.phimax}, {"delta", truth.delta}}) {
    CAPTURE(name);
    const double est = f.value(name), sig = f.sigma(name);
    CHECK(sig > 0);
    CHECK(std::fabs(est - val) <= 3.0 * sig);
    CHECK(sig < 0.25 * std::fabs(val));
  }
  CHECK(f.find("alpha")->fixed);
  CHECK(f.sigma("alpha") == 0.0);
  // rms of ln residuals ~ the 5 % noise (chi-square with 36 dof: +-25 % is > 3 sigma).
  CHECK(f.rms_dlog > 0.035);
  CHECK(f.rms_dlog < 0.065);
  // Covariance symmetric with positive diagonal.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) CHECK_REL(f.covariance[static_cast<size_t>(i * 5 + j)] + 1e-300, f.covariance[static_cast<size_t>(j * 5 + i)] + 1e-300, 1e-10);
  // Jump recorded as extra number, equal to the formula's.
  bool found = false;
  for (const auto& [k, v] : f.extra_numbers)
    if (k == "jump_at_phi_0p125") {
      found = true;
      CHECK(v == sirono::jump_at_plateau(strength_params(f)));
    }
  CHECK(found);
}

TEST_CASE("fits: noise-free Sirono points give the exact parameters") {
  const sirono::StrengthParams truth{300.0, 0.1, 0.6, 0.9, 1.0};
  const auto s = sirono_samples(truth, 0.15, 0.5, 25, 0.0, 1);
  const FitRecord f = fit_sirono_strength(s.phi, s.q);
  CHECK_REL(f.value("pm"), 300.0, 1e-6);
  CHECK_REL(f.value("phi0"), 0.1, 1e-6);
  CHECK_REL(f.value("phimax"), 0.6, 1e-6);
  CHECK_REL(f.value("delta"), 0.9, 1e-6);
  CHECK(f.rms_dlog < 1e-9);
}

TEST_CASE("fits: covariance is calibrated -- pulls over 40 seeds behave like a unit normal") {
  const sirono::StrengthParams truth{800.0, 0.08, 0.64, 0.7, 1.0};
  int within2[4] = {0, 0, 0, 0}, within3[4] = {0, 0, 0, 0};
  const char* names[4] = {"pm", "phi0", "phimax", "delta"};
  const double vals[4] = {truth.pm, truth.phi0, truth.phimax, truth.delta};
  const int n_seeds = 40;
  for (int seed = 0; seed < n_seeds; ++seed) {
    const auto s = sirono_samples(truth, 0.15, 0.55, 30, 0.05, 1000 + static_cast<std::uint64_t>(seed));
    const FitRecord f = fit_sirono_strength(s.phi, s.q);
    for (int k = 0; k < 4; ++k) {
      const double pull = (f.value(names[k]) - vals[k]) / f.sigma(names[k]);
      within2[k] += std::fabs(pull) < 2.0;
      within3[k] += std::fabs(pull) < 3.0;
    }
  }
  for (int k = 0; k < 4; ++k) {
    CAPTURE(names[k]);
    // Normal: 95.4 % within 2 sigma, 99.7 % within 3; allow for the nonlinearity and 40 draws.
    CHECK(within2[k] >= 32);
    CHECK(within3[k] >= 38);
  }
}

TEST_CASE("fits: weighted fit uses the given sigmas unscaled") {
  const sirono::StrengthParams truth{800.0, 0.08, 0.64, 0.7, 1.0};
  const auto s = sirono_samples(truth, 0.15, 0.55, 40, 0.05, 77);
  FitOptions w;
  w.sigma_ln.assign(40, 0.05);
  const FitRecord fu = fit_sirono_strength(s.phi, s.q), fw = fit_sirono_strength(s.phi, s.q, w);
  // Same best fit; covariances differ by the ratio (rms/0.05)^2 * n/(n-p).
  CHECK_REL(fw.value("delta"), fu.value("delta"), 1e-6);
  const double ratio = fu.rms_dlog * fu.rms_dlog * 40.0 / 36.0 / (0.05 * 0.05);
  CHECK_REL(fu.sigma("delta") * fu.sigma("delta"), fw.sigma("delta") * fw.sigma("delta") * ratio, 1e-5);
}

TEST_CASE("fits: miluphcuda-safe options keep phi0 < 0.125 and phimax > 0.58") {
  // Data saturating early (phimax near 0.4), as PD08's compression curve does.
  const sirono::StrengthParams truth{200.0, 0.13, 0.42, 0.5, 1.0};
  const auto s = sirono_samples(truth, 0.15, 0.38, 30, 0.03, 5);
  const FitRecord free = fit_sirono_strength(s.phi, s.q);
  CHECK(free.value("phimax") < 0.58);
  const FitRecord safe = fit_sirono_strength(s.phi, s.q, miluphcuda_safe_fit_options());
  CHECK(safe.value("phi0") < 0.125);
  CHECK(safe.value("phimax") > 0.58);
  CHECK(safe.rms_dlog >= free.rms_dlog);  // constraints can only cost
}

TEST_CASE("fits: power law recovered with calibrated sigma") {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<double> phi, q;
  for (int i = 0; i < 30; ++i) {
    phi.push_back(0.02 + 0.004 * i);
    q.push_back(50.0 * std::pow(phi.back() / 0.05, 2.5) * std::exp(g(rng)));
  }
  const FitRecord f = fit_power_law(phi, q, "power_law", "compressive_strength", "Pa", 0.05);
  CHECK(std::fabs(f.value("n") - 2.5) <= 3 * f.sigma("n"));
  CHECK(std::fabs(f.value("a") - 50.0) <= 3 * f.sigma("a"));
  CHECK(f.sigma("n") < 0.2);
  CHECK(f.value("phi_ref") == 0.05);
  CHECK_REL(power_law_value(f, 0.05), f.value("a"), 1e-15);
  // Ordinary least squares in log space has a closed form: compare.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < phi.size(); ++i) {
    const double x = std::log(phi[i] / 0.05), y = std::log(q[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double nn = static_cast<double>(phi.size());
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  CHECK_REL(f.value("n"), slope, 1e-8);
}

TEST_CASE("fits: bad samples are refused") {
  CHECK_THROWS_AS(fit_sirono_strength({0.2, 0.3}, {1, 2}), InputError);
  CHECK_THROWS_AS(fit_sirono_strength({0.2, 0.3, 0.4, 0.5, 0.6}, {1, 2, -3, 4, 5}), InputError);
  CHECK_THROWS_AS(fit_sirono_strength({0.2, 0.3, 0.4, 0.5, 0.6}, {1, 2, 3}), InputError);
  CHECK_THROWS_AS(fit_power_law({0.1, 0.2, 1.5}, {1, 2, 3}, "p", "q", "Pa"), InputError);
  // Decreasing strength has no Sirono fit with delta > 0.
  CHECK_THROWS_AS(fit_sirono_strength({0.2, 0.3, 0.4, 0.5, 0.55}, {50, 40, 30, 20, 10}), DomainError);
}
