// `dustcake calibrate` (tables/calibrate.hpp): the target CSV, the log-grid optimiser on stub objectives whose
// minimum and Gauss-Newton errors are known in closed form, and one tiny real calibration that must recover the
// factors its own synthetic target was generated with.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/calibrate.hpp"
#include "dustcake/tables/laws.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

TEST_CASE("calibrate: target CSV with units") {
  const auto t = calibration_target_from_csv_text("# comment\n\nphi, Sigma [kPa], note\n0.2, 1, a\n0.25, 2.5, b\n0.3, 300 Pa, c\n", "t.csv");
  REQUIRE(t.phi.size() == 3);
  CHECK(t.phi[1] == 0.25);
  CHECK_REL(t.sigma[0], 1e3, 1e-15);
  CHECK_REL(t.sigma[1], 2.5e3, 1e-15);
  CHECK_REL(t.sigma[2], 300.0, 1e-15);  // a suffix overrides the header's unit
  const auto d = calibration_target_from_csv_text("Sigma,phi\n10,0.1\n20,0.2\n1e3 dyn/cm^2,0.3\n", "d.csv");
  CHECK_REL(d.sigma[2], 100.0, 1e-15);  // default Pa; columns in any order
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,P\n0.1,1\n0.2,2\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma\n0.1,1\n0.1,2\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma\n0.1,1\n0.2,0\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma\n0.1,1\n0.2,2 m\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma [m]\n0.1,1\n0.2,2\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma\n0.1,1\n0.2,2\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv_text("phi,Sigma\n0.1,1\n0.2\n0.3,3\n", "x"), InputError);
  CHECK_THROWS_AS(calibration_target_from_csv("/nonexistent/target.csv"), IoError);
}

TEST_CASE("calibrate: the default target is the omnidirectional laboratory curve") {
  const auto t = default_calibration_target();
  const auto l = laws::omnidirectional_sirono();
  CHECK(t.radius == 0.75e-6);
  CHECK(t.phi.front() == 0.15);
  CHECK_REL(t.phi.back(), 0.45, 1e-12);
  for (std::size_t i = 0; i < t.phi.size(); ++i) CHECK(t.sigma[i] == l.value(t.phi[i]));
  // the formula at 0.15 (371 Pa), with miluphcuda's K = 2.302585 for ln 10 as the law evaluates it
  CHECK_REL(t.sigma.front(), 13e3 * std::pow(0.46 / 0.43 - 1.0, 0.58 * 2.302585), 1e-12);
}

namespace {
// Linear residuals r_i = a_i (u - u0) + b_i (v - v0) + e_i: S is exactly quadratic, its minimum and the
// Gauss-Newton covariance s^2 (J^T J)^-1 follow from linear least squares.
struct LinearStub {
  double u0, v0;
  std::vector<double> a{1.0, 0.5, -0.3, 2.0, 0.1, 0.7}, b{0.2, -0.4, 1.0, 0.3, 0.9, 0.05},
      e{0.01, -0.02, 0.015, 0.0, -0.01, 0.005};
  int calls = 0;
  std::vector<double> operator()(double u, double v) {
    ++calls;
    std::vector<double> r;
    for (std::size_t i = 0; i < a.size(); ++i) r.push_back(a[i] * (u - u0) + b[i] * (v - v0) + e[i]);
    return r;
  }
  void exact(double& u, double& v, double& su, double& sv, double& rho) const {
    const auto n = static_cast<Eigen::Index>(a.size());
    Eigen::MatrixXd J(n, 2);
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      J(i, 0) = a[static_cast<std::size_t>(i)];
      J(i, 1) = b[static_cast<std::size_t>(i)];
      y(i) = -e[static_cast<std::size_t>(i)] + a[static_cast<std::size_t>(i)] * u0 + b[static_cast<std::size_t>(i)] * v0;
    }
    const Eigen::Vector2d x = (J.transpose() * J).ldlt().solve(J.transpose() * y);
    u = x(0);
    v = x(1);
    const double s2 = (J * x - y).squaredNorm() / static_cast<double>(n - 2);
    const Eigen::Matrix2d cov = s2 * (J.transpose() * J).inverse();
    su = std::sqrt(cov(0, 0));
    sv = std::sqrt(cov(1, 1));
    rho = cov(0, 1) / (su * sv);
  }
};
std::vector<double> log_grid(std::initializer_list<double> f) {
  std::vector<double> g;
  for (double x : f) g.push_back(std::log(x));
  return g;
}
}  // namespace

TEST_CASE("calibrate: the optimiser finds the minimum of a quadratic objective and its Gauss-Newton errors") {
  LinearStub f{std::log(5.0), std::log(2.0)};
  LogGridOptions o;
  o.u_grid = log_grid({1, 2.5, 6.25, 15.625});
  o.v_grid = log_grid({1, 2.5, 6.25});
  o.refine = 1;
  const auto r = minimise_log_grid(std::ref(f), o);
  double u, v, su, sv, rho;
  f.exact(u, v, su, sv, rho);
  // One refinement step lands on the minimum of the quadratic model, which is S itself.
  CHECK_REL(r.u, u, 1e-9);
  CHECK_REL(r.v, v, 1e-9);
  CHECK_REL(r.sigma_u, su, 1e-6);
  CHECK_REL(r.sigma_v, sv, 1e-6);
  CHECK_REL(r.correlation, rho, 1e-6);
  CHECK(r.u_constrained);
  CHECK(r.v_constrained);
  CHECK_FALSE(r.on_limit_u);
  CHECK_FALSE(r.on_limit_v);
  CHECK(f.calls == 13);  // 12 grid points + 1 refinement
  CHECK(r.points.back().stage == "refine");
}

TEST_CASE("calibrate: the grid is extended past an edge where the best point lies") {
  LinearStub f{std::log(40.0), std::log(1.0)};
  LogGridOptions o;
  o.u_grid = log_grid({1, 2.5, 6.25});
  o.v_grid = log_grid({1, 2.5, 6.25});
  o.refine = 2;
  const auto r = minimise_log_grid(std::ref(f), o);
  double u, v, su, sv, rho;
  f.exact(u, v, su, sv, rho);
  CHECK_REL(r.u, u, 1e-9);
  CHECK_REL(r.v, v, 1e-9);
  int extended = 0;
  for (const auto& p : r.points) extended += p.stage == "extend";
  CHECK(extended >= 6);  // two columns at 15.6 and 39.1 (and a row below v = 0, since v0 = 0 sits on the edge)
  // With no extension allowed the best point stays on the edge and says so.
  LinearStub g{std::log(40.0), std::log(2.0)};
  o.max_extend = 0;
  o.refine = 0;
  const auto q = minimise_log_grid(std::ref(g), o);
  CHECK(q.on_limit_u);
  CHECK(std::abs(q.u - std::log(6.25)) < 1e-12);
}

TEST_CASE("calibrate: a factor the objective does not depend on is unconstrained") {
  auto f = [](double u, double) {
    std::vector<double> r;
    for (double a : {1.0, 0.5, 2.0, -1.0}) r.push_back(a * (u - std::log(3.0)) + 0.01 * a * a);
    return r;
  };
  LogGridOptions o;
  o.u_grid = log_grid({1, 2, 4, 8});
  o.v_grid = log_grid({1, 2, 4});
  o.refine = 1;
  o.max_extend = 0;
  const auto r = minimise_log_grid(f, o);
  CHECK_FALSE(r.v_constrained);
  CHECK(std::isinf(r.sigma_v));
  CHECK(r.u_constrained);  // u alone: its error with v held (v does not matter)
  CHECK(std::isfinite(r.sigma_u));
  // Fixed v (one value): a 1-D fit, u constrained, sigma from the parabola's curvature.
  o.v_grid = {0.0};
  const auto q = minimise_log_grid(f, o);
  CHECK(q.u_constrained);
  CHECK(q.sigma_v == 0);
  // r = a (u - u*) + c with c = 0.01 a^2: u* shifts by -sum(a c)/sum(a^2); sigma_u^2 = s^2 / sum a^2
  const double sa2 = 1 + 0.25 + 4 + 1, sac = 0.01 * (1 + 0.125 + 8 - 1);
  CHECK_REL(q.u, std::log(3.0) - sac / sa2, 1e-9);
  double S = 0;
  for (double a : {1.0, 0.5, 2.0, -1.0}) {
    const double x = a * (q.u - std::log(3.0)) + 0.01 * a * a;
    S += x * x;
  }
  CHECK_REL(q.sigma_u, std::sqrt(S / 3.0 / sa2), 1e-6);
}

TEST_CASE("calibrate: bad settings are refused") {
  auto f = [](double, double) { return std::vector<double>{0.1, 0.2, 0.3}; };
  LogGridOptions o;
  o.u_grid = {0.0, -1.0};
  o.v_grid = {0.0};
  CHECK_THROWS_AS(minimise_log_grid(f, o), InputError);
  o.u_grid = {};
  CHECK_THROWS_AS(minimise_log_grid(f, o), InputError);
  auto none = [](double, double) { return std::vector<double>{NAN, NAN, 1.0}; };
  o.u_grid = {0.0, 1.0};
  CHECK_THROWS_AS(minimise_log_grid(none, o), DomainError);
  experiments::EmbeddedEngine engine;
  CalibrationConfig c;
  c.work_dir = "";
  CHECK_THROWS_AS(calibrate(c, default_calibration_target(), engine), InputError);
  c.work_dir = (std::filesystem::temp_directory_path() / "dustcake-test-calibrate-bad").string();
  c.grains = 8;
  CHECK_THROWS_AS(calibrate(c, default_calibration_target(), engine), InputError);
  c.grains = 64;
  c.rolling_grid = {0.0, 1.0};
  CHECK_THROWS_AS(calibrate(c, default_calibration_target(), engine), InputError);
  std::filesystem::remove_all(c.work_dir);
  CHECK_THROWS_AS(calibrated_material(find_material("silica-pd08"), -1.0, 1.0), InputError);
  const Material m = calibrated_material(find_material("silica-pd08"), 4.0, 2.0, "x");
  CHECK(m.rolling_multiplier == 4.0);
  CHECK(m.sliding_multiplier == 2.0);
  CHECK(m.name == "x");
}

TEST_CASE("calibrate: recovers the factors of a synthetic target made by the model itself") {
  // Tiny and cheap: 40 grains, one seed, to phi 0.3 at 10x the campaign's strain rate. Step 1: the model's own curve at f_r = 3 (the target);
  // step 2: calibrate f_r on the grid 1, 3, 9 with f_s fixed: the objective is exactly 0 at f_r = 3 (the same
  // seed, the same run, bit for bit) and > 0 elsewhere, so the calibration must return 3.
  experiments::EmbeddedEngine engine;
  CalibrationConfig c;
  c.material = "silica-pd08";
  c.radius = 0.75e-6;
  c.grains = 40;
  c.seeds = 1;
  c.seed = 7;
  c.progress = false;
  c.threads = 1;
  // 10x the campaign's rate: this test is about the pipeline recovering its own factors, not about quasi-statics
  c.strain_rate = 10.0 * campaign_strain_rate(find_material("silica-pd08"), 0.75e-6);
  c.refine = 0;
  c.work_dir = (std::filesystem::temp_directory_path() / "dustcake-test-calibrate").string();
  c.rolling_grid = {3.0};
  c.sliding_grid = {1.0};
  CalibrationTarget probe;
  probe.name = "probe";
  for (double phi = 0.16; phi <= 0.28 + 1e-9; phi += 0.02) {
    probe.phi.push_back(phi);
    probe.sigma.push_back(1.0);
  }
  const auto gen = calibrate(c, probe, engine);
  CalibrationTarget synth;
  synth.name = "synthetic f_r = 3";
  for (std::size_t i = 0; i < probe.phi.size(); ++i)
    if (std::isfinite(gen.model[i])) {
      synth.phi.push_back(probe.phi[i]);
      synth.sigma.push_back(gen.model[i]);
    }
  REQUIRE(synth.phi.size() >= 3);
  c.rolling_grid = {1.0, 3.0, 9.0};
  c.refine = 1;
  const auto r = calibrate(c, synth, engine);
  std::filesystem::remove_all(c.work_dir);
  CHECK(r.rolling == 3.0);  // the grid value itself
  CHECK(r.sliding == 1.0);
  CHECK(r.rms_residual == 0.0);
  CHECK(r.runs == 4);  // 3 grid trials + 1 refinement (the refined point is worse than the exact one)
  // the grid neighbours are worse: a factor of 3 in the rolling strength moves the curve
  for (const auto& t : r.trials)
    if (std::abs(t.rolling - 3.0) > 1e-9) CHECK(t.objective > 0.01);
  CHECK(r.rolling_constrained);
  CHECK(r.rolling_sigma < r.rolling);
}
