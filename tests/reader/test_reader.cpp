// dustcake_table reader: C ABI, header-only evaluator, load rules and bad files.
// Links only dustcake_table (+ HDF5, its dependency) and doctest.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dustcake/reader/dustcake_table.h"
#include "dustcake/reader/evaluator.hpp"
#include "dustcake/reader/seal.hpp"
#include "h5_writer.hpp"

using namespace reader_test;

namespace {

struct Tmp {
  std::string path;
  explicit Tmp(const std::string& n) {
    static int c = 0;
    path = "/tmp/dustcake_reader_test_" + std::to_string(::getpid()) + "_" + std::to_string(c++) + "_" + n;
  }
  ~Tmp() { std::remove(path.c_str()); }
};

bool rel(double a, double b, double rtol) { return std::isfinite(a) && std::fabs(a - b) <= rtol * std::fabs(b); }

struct Opened {
  dustcake_table* t = nullptr;
  int err = 0;
  char msg[512] = {};
  explicit Opened(const std::string& path) { t = dustcake_table_open_ex(path.c_str(), &err, msg, sizeof msg); }
  ~Opened() { dustcake_table_close(t); }
};

/// Opens a file written from `spec`; returns the error code (0 on success) and the message.
std::pair<int, std::string> try_open(const H5Spec& spec) {
  Tmp f("case.h5");
  REQUIRE(write_h5(f.path, spec));
  Opened o(f.path);
  if (o.t) CHECK(o.err == 0);
  return {o.t ? 0 : o.err, o.msg};
}

void write_text(const std::string& path, const std::string& s) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o << s;
}

}  // namespace

TEST_CASE("reader: opens a good file, lookup, units, grid, metadata") {
  Tmp f("good.h5");
  REQUIRE(write_h5(f.path, good_spec()));
  Opened o(f.path);
  REQUIRE_MESSAGE(o.t, o.msg);
  CHECK(dustcake_table_n_quantities(o.t) == 2);
  const int s = dustcake_table_quantity(o.t, "compressive_strength");
  const int k = dustcake_table_quantity(o.t, "bulk_modulus");
  CHECK(s >= 0);
  CHECK(k >= 0);
  CHECK(s != k);
  CHECK(dustcake_table_quantity(o.t, "nope") == DUSTCAKE_ERR_UNKNOWN_QUANTITY);
  CHECK(std::string(dustcake_table_quantity_unit(o.t, s)) == "Pa");
  CHECK(std::string(dustcake_table_quantity_name(o.t, k)) == "bulk_modulus");
  CHECK(dustcake_table_quantity_name(o.t, 7) == nullptr);
  CHECK(dustcake_table_matrix_density(o.t) == 2000.0);
  CHECK(std::string(dustcake_table_material(o.t)) == "test-material");
  CHECK(std::string(dustcake_table_schema_version(o.t)) == "1.0.0");
  const double* phi = nullptr;
  int n = 0;
  CHECK(dustcake_table_grid(o.t, &phi, &n) == 0);
  CHECK(n == 12);
  CHECK(phi[0] == 0.05);
  double lo = 0, hi = 0;
  CHECK(dustcake_table_valid_range(o.t, s, &lo, &hi) == 0);
  CHECK(lo == 0.1);
  CHECK(hi == 0.5);
  CHECK(std::string(dustcake_version()).find('.') != std::string::npos);
  CHECK(std::string(dustcake_strerror(DUSTCAKE_ERR_GRID)).find("grid") != std::string::npos);
}

TEST_CASE("reader: exact at nodes, power laws exact between nodes, derivative matches") {
  Tmp f("good.h5");
  const H5Spec spec = good_spec();
  REQUIRE(write_h5(f.path, spec));
  Opened o(f.path);
  REQUIRE(o.t);
  const int S = dustcake_table_quantity(o.t, "compressive_strength"), K = dustcake_table_quantity(o.t, "bulk_modulus");
  REQUIRE(S >= 0);
  REQUIRE(K >= 0);
  for (size_t i = 0; i < spec.phi.size(); ++i) {
    double v = 0, d = 0;
    dustcake_table_eval(o.t, S, spec.phi[i], &v, &d);
    CHECK(v == spec.q[0].values[i]);  // bitwise: stored value returned
  }
  // PCHIP of a straight line in (ln phi, ln q) is that line: Sigma = 100 (phi/0.2)^4 everywhere.
  for (double p = 0.05; p <= 0.6; p += 0.00731) {
    double v = 0, d = 0;
    const int rc = dustcake_table_eval(o.t, S, p, &v, &d);
    CHECK(rc >= 0);
    const double ref = 100.0 * std::pow(p / 0.2, 4.0), dref = 4.0 * ref / p;
    CHECK_MESSAGE(rel(v, ref, 1e-13), p << ": " << v << " vs " << ref);
    CHECK_MESSAGE(rel(d, dref, 1e-12), p << ": " << d << " vs " << dref);
  }
  // Density variant: phi = rho / rho_s, dq/drho = dq/dphi / rho_s.
  double v1 = 0, d1 = 0, v2 = 0, d2 = 0;
  dustcake_table_eval(o.t, S, 0.237, &v1, &d1);
  dustcake_table_eval_rho(o.t, S, 0.237 * 2000.0, &v2, &d2);
  CHECK(rel(v2, v1, 1e-14));
  CHECK(rel(d2, d1 / 2000.0, 1e-14));
  // Sigma: linear in phi between nodes (10 % of the node values here).
  double sg = 0;
  CHECK(dustcake_table_sigma(o.t, S, 0.1, &sg) == 0);
  CHECK(sg == spec.q[0].sigma[1]);
  CHECK(dustcake_table_sigma(o.t, K, 0.1, &sg) == DUSTCAKE_ERR_NO_SIGMA);
}

TEST_CASE("reader: out-of-range flags and policies") {
  Tmp f("good.h5");
  REQUIRE(write_h5(f.path, good_spec()));
  Opened o(f.path);
  REQUIRE(o.t);
  const int S = dustcake_table_quantity(o.t, "compressive_strength"), K = dustcake_table_quantity(o.t, "bulk_modulus");
  REQUIRE(S >= 0);
  REQUIRE(K >= 0);
  double v = 0, d = 0;
  CHECK(dustcake_table_eval(o.t, S, 0.3, &v, &d) == 0);
  CHECK(dustcake_table_eval(o.t, S, 0.07, &v, &d) == DUSTCAKE_FLAG_BELOW_VALID);
  CHECK(dustcake_table_eval(o.t, S, 0.55, &v, &d) == DUSTCAKE_FLAG_ABOVE_VALID);
  // below grid: clamp -> first node value, zero derivative
  CHECK(dustcake_table_eval(o.t, S, 0.01, &v, &d) == (DUSTCAKE_FLAG_BELOW_VALID | DUSTCAKE_FLAG_BELOW_GRID));
  CHECK(v == 100.0 * std::pow(0.25, 4.0));
  CHECK(d == 0.0);
  // above grid: inf
  CHECK(dustcake_table_eval(o.t, S, 0.7, &v, &d) == (DUSTCAKE_FLAG_ABOVE_VALID | DUSTCAKE_FLAG_ABOVE_GRID));
  CHECK(std::isinf(v));
  // K: power-law extrapolation above continues the law exactly; error below.
  CHECK(dustcake_table_eval(o.t, K, 0.8, &v, &d) == (DUSTCAKE_FLAG_ABOVE_VALID | DUSTCAKE_FLAG_ABOVE_GRID));
  CHECK(rel(v, 1e5 * std::pow(0.8 / 0.3, 3.0), 1e-12));
  CHECK(dustcake_table_eval(o.t, K, 0.01, &v, &d) == DUSTCAKE_ERR_OUT_OF_RANGE);
  CHECK(std::isnan(v));
  // bad arguments
  CHECK(dustcake_table_eval(o.t, S, -0.1, &v, &d) == DUSTCAKE_ERR_ARGUMENT);
  CHECK(dustcake_table_eval(o.t, S, NAN, &v, &d) == DUSTCAKE_ERR_ARGUMENT);
  CHECK(dustcake_table_eval(o.t, 5, 0.2, &v, &d) == DUSTCAKE_ERR_UNKNOWN_QUANTITY);
  CHECK(dustcake_table_eval(nullptr, 0, 0.2, &v, &d) == DUSTCAKE_ERR_ARGUMENT);
  CHECK(dustcake_table_eval(o.t, S, 0.2, nullptr, &d) == DUSTCAKE_ERR_ARGUMENT);
  CHECK(dustcake_table_eval(o.t, S, 0.2, &v, nullptr) == 0);  // derivative optional
}

TEST_CASE("reader: eval_n and the flat buffer give the same numbers as eval") {
  Tmp f("good.h5");
  REQUIRE(write_h5(f.path, good_spec()));
  Opened o(f.path);
  REQUIRE(o.t);
  const int S = dustcake_table_quantity(o.t, "compressive_strength"), K = dustcake_table_quantity(o.t, "bulk_modulus");
  REQUIRE(S >= 0);
  REQUIRE(K >= 0);
  std::vector<double> phi;
  for (int i = 0; i < 200; ++i) phi.push_back(0.02 + 0.004 * i);
  std::vector<double> v(phi.size()), d(phi.size());
  std::vector<int> fl(phi.size());
  const int rc = dustcake_table_eval_n(o.t, S, phi.size(), phi.data(), v.data(), d.data(), fl.data());
  CHECK(rc == (DUSTCAKE_FLAG_BELOW_VALID | DUSTCAKE_FLAG_ABOVE_VALID | DUSTCAKE_FLAG_BELOW_GRID | DUSTCAKE_FLAG_ABOVE_GRID));
  const double* buf = nullptr;
  size_t nd = 0;
  const dustcake_quantity_view* views = nullptr;
  int nv = 0;
  REQUIRE(dustcake_table_flat(o.t, &buf, &nd, &views, &nv) == 0);
  CHECK(nv == 2);
  // A copy of the buffer (as a device copy would be) evaluated by the header-only core.
  const std::vector<double> copy(buf, buf + nd);
  const auto qv = dustcake::reader::QuantityView::from_flat(copy.data(), views[S]);
  for (size_t i = 0; i < phi.size(); ++i) {
    double v1 = 0, d1 = 0;
    const int r1 = dustcake_table_eval(o.t, S, phi[i], &v1, &d1);
    dustcake::reader::Result r{};
    const int r2 = qv.eval(phi[i], r);
    CHECK(r1 == fl[i]);
    CHECK(r2 == fl[i]);
    CHECK(v1 == v[i]);
    CHECK(d1 == d[i]);
    CHECK(r.value == v[i]);
    CHECK(r.dvalue == d[i]);
  }
  // One failing entry: NaN there, the error code returned, the others written.
  phi[3] = -1;
  CHECK(dustcake_table_eval_n(o.t, S, phi.size(), phi.data(), v.data(), nullptr, fl.data()) == DUSTCAKE_ERR_ARGUMENT);
  CHECK(std::isnan(v[3]));
  CHECK(fl[3] == DUSTCAKE_ERR_ARGUMENT);
  CHECK(std::isfinite(v[4]));
}

TEST_CASE("reader: PCHIP is monotone on monotone data and continuous in value and slope") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> step(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 20;
    std::vector<double> x(n), y(n), dd(n);
    double xv = 0, yv = 0;
    for (int i = 0; i < n; ++i) {
      xv += 0.01 + step(rng);
      // steps with long flat stretches and sudden jumps
      yv += (step(rng) < 0.3) ? 0.0 : std::pow(step(rng), 3.0) * 10.0;
      x[i] = xv;
      y[i] = yv;
    }
    dustcake::reader::pchip_slopes(x.data(), y.data(), n, dd.data());
    dustcake::reader::QuantityView v;
    v.phi = x.data();
    v.x = x.data();
    v.q = y.data();
    v.y = y.data();
    v.d = dd.data();
    v.n = n;
    v.interp = DUSTCAKE_INTERP_PCHIP_LINEAR;
    v.valid_lo = x.front();
    v.valid_hi = x.back();
    double prev = -1e300;
    for (int k = 0; k <= 2000; ++k) {
      const double p = x.front() + (x.back() - x.front()) * k / 2000.0;
      const auto r = v.inside(p);
      CHECK_MESSAGE(r.value >= prev - 1e-12 * std::fabs(prev), "trial " << trial << " at " << p);
      CHECK(r.dvalue >= -1e-12);
      prev = r.value;
    }
    // Slope continuity across interior nodes: the jump of dy/dx across x_i shrinks linearly with the
    // offset h (curvature only), i.e. the one-sided limits agree.
    for (int i = 1; i + 1 < n; ++i) {
      auto jump = [&](double h) { return std::fabs(v.inside(x[i] - h).dvalue - v.inside(x[i] + h).dvalue); };
      const double span = x[i + 1] - x[i - 1];
      CHECK(jump(1e-9 * span) <= 0.05 * jump(1e-7 * span) + 1e-9 * (1.0 + std::fabs(dd[i])));
    }
  }
}

TEST_CASE("reader: concurrent evaluation gives the serial results") {
  Tmp f("good.h5");
  REQUIRE(write_h5(f.path, good_spec()));
  Opened o(f.path);
  REQUIRE(o.t);
  const int S = dustcake_table_quantity(o.t, "compressive_strength"), K = dustcake_table_quantity(o.t, "bulk_modulus");
  REQUIRE(S >= 0);
  REQUIRE(K >= 0);
  std::vector<double> phi(5000), ref(5000);
  for (size_t i = 0; i < phi.size(); ++i) phi[i] = 0.03 + 0.6 * static_cast<double>(i) / phi.size();
  for (size_t i = 0; i < phi.size(); ++i) dustcake_table_eval(o.t, S, phi[i], &ref[i], nullptr);
  std::vector<std::thread> th;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t)
    th.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (size_t i = 0; i < phi.size(); ++i) {
          double v = 0;
          dustcake_table_eval(o.t, S, phi[i], &v, nullptr);
          if (!(v == ref[i]) && !(std::isinf(v) && std::isinf(ref[i]))) ++mismatches[static_cast<size_t>(t)];
        }
    });
  for (auto& x : th) x.join();
  for (int m : mismatches) CHECK(m == 0);
}

TEST_CASE("reader: bad HDF5 files are rejected with a clear message") {
  auto expect = [](H5Spec s, int code, const std::string& needle) {
    const auto [rc, msg] = try_open(s);
    CHECK_MESSAGE(rc == code, msg);
    CHECK_MESSAGE(msg.find(needle) != std::string::npos, msg);
  };
  CHECK(try_open(good_spec()).first == 0);
  { auto s = good_spec(); s.version = "3.0.0"; expect(s, DUSTCAKE_ERR_SCHEMA_VERSION, "3.0.0"); }
  { auto s = good_spec(); s.version = "0.9.0"; expect(s, DUSTCAKE_ERR_SCHEMA_VERSION, "0.9.0"); }
  { auto s = good_spec(); s.version = "2.0.0"; s.q[0].bounds.assign(s.phi.size(), 0); s.q[0].bounds[2] = 3;
    expect(s, DUSTCAKE_ERR_VALUE, "_bound"); }
  { auto s = good_spec(); s.version = "2.0.0"; s.q[0].bounds.assign(3, 0); expect(s, DUSTCAKE_ERR_FORMAT, "_bound"); }
  { auto s = good_spec(); s.version = "2.0.0"; s.initial_structure = "dla"; expect(s, DUSTCAKE_ERR_FORMAT, "dla"); }
  { auto s = good_spec(); s.version = "one"; expect(s, DUSTCAKE_ERR_SCHEMA_VERSION, "one"); }
  { auto s = good_spec(); s.schema = "eos-table"; expect(s, DUSTCAKE_ERR_SCHEMA, "eos-table"); }
  { auto s = good_spec(); s.write_grid_phi = false; expect(s, DUSTCAKE_ERR_MISSING, "/grid/phi"); }
  { auto s = good_spec(); s.write_rho = false; expect(s, DUSTCAKE_ERR_MISSING, "/grid/rho"); }
  { auto s = good_spec(); s.write_properties = false; expect(s, DUSTCAKE_ERR_MISSING, "/properties"); }
  { auto s = good_spec(); s.write_rho_s = false; expect(s, DUSTCAKE_ERR_MISSING, "matrix_density"); }
  { auto s = good_spec(); s.q[0].write_units = false; expect(s, DUSTCAKE_ERR_MISSING, "units"); }
  { auto s = good_spec(); s.q[0].write_valid = false; expect(s, DUSTCAKE_ERR_MISSING, "valid_phi"); }
  { auto s = good_spec(); s.q[0].interpolation = "spline"; expect(s, DUSTCAKE_ERR_FORMAT, "spline"); }
  { auto s = good_spec(); s.q[0].above = "wrap"; expect(s, DUSTCAKE_ERR_FORMAT, "wrap"); }
  { auto s = good_spec(); std::swap(s.phi[3], s.phi[4]); expect(s, DUSTCAKE_ERR_GRID, "strictly increasing"); }
  { auto s = good_spec(); s.phi[5] = s.phi[4]; expect(s, DUSTCAKE_ERR_GRID, "strictly increasing"); }
  { auto s = good_spec(); s.phi.back() = 1.2; expect(s, DUSTCAKE_ERR_GRID, "0 < phi < 1"); }
  { auto s = good_spec(); s.phi[2] = NAN; expect(s, DUSTCAKE_ERR_NONFINITE, "phi"); }
  { auto s = good_spec(); s.q[0].values[4] = NAN; expect(s, DUSTCAKE_ERR_NONFINITE, "compressive_strength"); }
  { auto s = good_spec(); s.q[1].values[4] = INFINITY; expect(s, DUSTCAKE_ERR_NONFINITE, "bulk_modulus"); }
  { auto s = good_spec(); s.q[0].values[4] = 0.0; expect(s, DUSTCAKE_ERR_VALUE, "> 0"); }
  { auto s = good_spec(); s.q[0].values[6] = s.q[0].values[5] * 0.9; expect(s, DUSTCAKE_ERR_VALUE, "decreasing"); }
  { auto s = good_spec(); s.q[0].values.pop_back(); expect(s, DUSTCAKE_ERR_FORMAT, "values"); }
  { auto s = good_spec(); s.q[0].sigma[1] = -1; expect(s, DUSTCAKE_ERR_VALUE, "_sigma"); }
  { auto s = good_spec(); s.q[0].flags[1] = 9; expect(s, DUSTCAKE_ERR_VALUE, "_flag"); }
  { auto s = good_spec(); s.q[0].valid[1] = 0.01; expect(s, DUSTCAKE_ERR_VALUE, "valid_phi"); }
  { auto s = good_spec(); s.rho_override = std::vector<double>(s.phi.size(), 1.0); expect(s, DUSTCAKE_ERR_GRID, "rho"); }
  { auto s = good_spec(); s.alpha_override = s.phi; expect(s, DUSTCAKE_ERR_GRID, "alpha"); }
  { auto s = good_spec(); s.q.clear(); expect(s, DUSTCAKE_ERR_MISSING, "no quantities"); }
}

TEST_CASE("reader: schema 2.x bound points and initial structure, 1.x files read under the 2.x names") {
  // 2.x: the bound bits come with every evaluation that rests on a bound node.
  H5Spec s = good_spec();
  s.version = "2.0.0";
  s.initial_structure = "bcca";
  H5Quantity t = s.q[1];
  t.name = "tensile_strength";
  t.below = "clamp";
  t.bounds.assign(s.phi.size(), 0);
  for (size_t i = 8; i < s.phi.size(); ++i) t.bounds[i] = 1;  // phi >= 0.45: lower bounds
  t.bounds[0] = 2;                                             // phi = 0.05: an upper bound
  s.q.push_back(t);
  Tmp f("bounds.h5");
  REQUIRE(write_h5(f.path, s));
  {
    Opened o(f.path);
    REQUIRE_MESSAGE(o.t, o.msg);
    CHECK(std::string(dustcake_table_initial_structure(o.t)) == "bcca");
    const int T = dustcake_table_quantity(o.t, "tensile_strength");
    REQUIRE(T >= 0);
    double v = 0;
    CHECK(dustcake_table_eval(o.t, T, 0.3, &v, nullptr) == 0);                                   // an estimate
    CHECK(dustcake_table_eval(o.t, T, 0.45, &v, nullptr) == DUSTCAKE_FLAG_LOWER_BOUND);           // the first bound node
    CHECK(dustcake_table_eval(o.t, T, 0.43, &v, nullptr) == DUSTCAKE_FLAG_LOWER_BOUND);           // between 0.4 and 0.45
    CHECK(dustcake_table_eval(o.t, T, 0.40, &v, nullptr) == 0);                                   // the node before it
    CHECK((dustcake_table_eval(o.t, T, 0.7, &v, nullptr) & DUSTCAKE_FLAG_LOWER_BOUND) != 0);      // above the grid
    CHECK(dustcake_table_eval(o.t, T, 0.05, &v, nullptr) == DUSTCAKE_FLAG_UPPER_BOUND);
    CHECK(dustcake_table_eval(o.t, T, 0.07, &v, nullptr) == DUSTCAKE_FLAG_UPPER_BOUND);
    const double phis[3] = {0.3, 0.43, 0.07};
    double vals[3];
    int fl[3];
    CHECK(dustcake_table_eval_n(o.t, T, 3, phis, vals, nullptr, fl) == (DUSTCAKE_FLAG_LOWER_BOUND | DUSTCAKE_FLAG_UPPER_BOUND));
    CHECK(fl[0] == 0);
    CHECK(fl[1] == DUSTCAKE_FLAG_LOWER_BOUND);
    // Without bounds, a quantity never reports the bits.
    const int S = dustcake_table_quantity(o.t, "compressive_strength");
    CHECK(dustcake_table_eval(o.t, S, 0.45, &v, nullptr) == 0);
  }
  // 1.x: tensile_strength and shear_strength were the isotropic probe and sqrt(T Sigma); they come back under the 2.x
  // names, the initial structure from /material preparation; _bound is not a reserved suffix in 1.x.
  H5Spec o1 = good_spec();
  o1.preparation = "RBD";
  H5Quantity t1 = o1.q[1];
  t1.name = "tensile_strength";
  t1.below = "clamp";
  H5Quantity y1 = t1;
  y1.name = "shear_strength";
  o1.q.push_back(t1);
  o1.q.push_back(y1);
  Tmp f1("v1.h5");
  REQUIRE(write_h5(f1.path, o1));
  Opened o(f1.path);
  REQUIRE_MESSAGE(o.t, o.msg);
  CHECK(std::string(dustcake_table_schema_version(o.t)) == "1.0.0");
  CHECK(dustcake_table_quantity(o.t, "tensile_strength") == DUSTCAKE_ERR_UNKNOWN_QUANTITY);
  CHECK(dustcake_table_quantity(o.t, "shear_strength") == DUSTCAKE_ERR_UNKNOWN_QUANTITY);
  const int Ti = dustcake_table_quantity(o.t, "tensile_strength_isotropic");
  REQUIRE(Ti >= 0);
  CHECK(dustcake_table_quantity(o.t, "shear_strength_von_mises") >= 0);
  double v = 0;
  dustcake_table_eval(o.t, Ti, o1.phi[3], &v, nullptr);
  CHECK(v == t1.values[3]);
  CHECK(std::string(dustcake_table_initial_structure(o.t)) == "rbd");
}

TEST_CASE("reader: truncated, empty, missing and foreign files are rejected") {
  Tmp good("good.h5"), bad("bad.h5");
  REQUIRE(write_h5(good.path, good_spec()));
  std::string bytes;
  {
    std::ifstream in(good.path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  REQUIRE(bytes.size() > 1000);
  for (size_t cut : {bytes.size() / 2, bytes.size() - 1, size_t(100), size_t(8)}) {
    write_text(bad.path, bytes.substr(0, cut));
    Opened o(bad.path);
    CHECK_MESSAGE(o.t == nullptr, "accepted a file truncated at " << cut);
    CHECK(o.err == DUSTCAKE_ERR_IO);
    CHECK(std::string(o.msg).size() > 10);
  }
  write_text(bad.path, "");
  { Opened o(bad.path); CHECK(o.t == nullptr); CHECK(o.err == DUSTCAKE_ERR_IO); }
  write_text(bad.path, "hello, world\n1,2,3\n");
  { Opened o(bad.path); CHECK(o.t == nullptr); CHECK(o.err == DUSTCAKE_ERR_IO); }
  { Opened o("/nonexistent/x.h5"); CHECK(o.t == nullptr); CHECK(o.err == DUSTCAKE_ERR_IO); }
  int err = 0;
  CHECK(dustcake_table_open(nullptr, &err) == nullptr);
  CHECK(err == DUSTCAKE_ERR_ARGUMENT);
}

TEST_CASE("reader: CSV tables load with the same rules") {
  const std::string head =
      "# schema: porous-aggregate-table 1.0.0\n"
      "# material.name: csv-test\n"
      "# material.matrix_density[kg m-3]: 2000\n"
      "# quantity.compressive_strength.interpolation: pchip_loglog\n"
      "# quantity.compressive_strength.valid_phi: 0.1 0.3\n"
      "# quantity.compressive_strength.below_range: clamp\n"
      "# quantity.compressive_strength.above_range: inf\n"
      "phi,rho[kg m-3],alpha,compressive_strength[Pa],compressive_strength_sigma[Pa]\n";
  Tmp f("t.csv");
  write_text(f.path, head + "0.1,200,10,10,1\n0.2,400,5,100,10\n0.3,600,3.3333333333333335,1000,100\n");
  {
    Opened o(f.path);
    REQUIRE_MESSAGE(o.t, o.msg);
    double v = 0;
    CHECK(dustcake_table_eval(o.t, 0, 0.2, &v, nullptr) == 0);
    CHECK(v == 100.0);
    CHECK(std::string(dustcake_table_quantity_unit(o.t, 0)) == "Pa");
    CHECK(std::string(dustcake_table_material(o.t)) == "csv-test");
  }
  auto rejects = [&](const std::string& text, int code) {
    write_text(f.path, text);
    Opened o(f.path);
    CHECK_MESSAGE(o.t == nullptr, text);
    CHECK_MESSAGE(o.err == code, o.msg);
  };
  rejects(head + "0.1,200,10,10,1\n0.2,400,5,100,10\n0.3,600,3.33", DUSTCAKE_ERR_FORMAT);             // truncated row
  rejects(head + "0.1,200,10,10,1\n0.2,400,5,nan,10\n", DUSTCAKE_ERR_NONFINITE);
  rejects(head + "0.2,400,5,10,1\n0.1,200,10,100,10\n", DUSTCAKE_ERR_GRID);
  rejects(head + "0.1,200,10,100,1\n0.2,400,5,10,10\n", DUSTCAKE_ERR_VALUE);
  std::string v2 = head;
  v2.replace(v2.find("1.0.0"), 5, "3.1.0");
  rejects(v2 + "0.1,200,10,10,1\n0.2,400,5,100,10\n", DUSTCAKE_ERR_SCHEMA_VERSION);
}

TEST_CASE("reader: today's format (1.8 HDF5, UTF-8 strings, user block) unsealed, sealed, and a broken seal") {
  auto spec = good_spec();
  spec.modern = true;
  Tmp f("modern.h5"), s("sealed.h5");
  REQUIRE(write_h5(f.path, spec));
  {
    Opened o(f.path);  // HDF5 signature at byte 512, no seal: opens, unverified
    REQUIRE_MESSAGE(o.t, o.msg);
    CHECK(dustcake_table_checksum_verified(o.t) == 0);
    CHECK(std::string(dustcake_table_material(o.t)) == "test-material");  // a variable-length UTF-8 attribute
  }
  std::string bytes;
  {
    std::ifstream in(f.path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  REQUIRE(dustcake::reader::seal::write(bytes));
  write_text(s.path, bytes);
  {
    Opened o(s.path);
    REQUIRE_MESSAGE(o.t, o.msg);
    CHECK(dustcake_table_checksum_verified(o.t) == 1);
  }
  bytes[bytes.size() - 100] ^= 0x01;  // one bit of the content
  write_text(s.path, bytes);
  {
    Opened o(s.path);
    CHECK(o.t == nullptr);
    CHECK(o.err == DUSTCAKE_ERR_CHECKSUM);
    CHECK(std::string(o.msg).find("content checksum mismatch") != std::string::npos);
    CHECK(std::string(dustcake_strerror(DUSTCAKE_ERR_CHECKSUM)).find("checksum") != std::string::npos);
  }
  CHECK(dustcake_table_checksum_verified(nullptr) == DUSTCAKE_ERR_ARGUMENT);
}

TEST_CASE("reader: messages quoting a corrupt file are printable") {
  auto spec = good_spec();
  spec.schema = std::string("por\x1b[31mous\xff", 12);
  const auto [code, msg] = try_open(spec);
  CHECK(code == DUSTCAKE_ERR_SCHEMA);
  CHECK(msg.find('\x1b') == std::string::npos);
  CHECK(msg.find('\xff') == std::string::npos);
  CHECK(msg.find("por?[31mous?") != std::string::npos);
}
