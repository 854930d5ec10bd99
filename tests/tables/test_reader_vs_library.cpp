// The reader (dustcake_table, its own loader) and the library (tables::evaluate) return identical numbers
// for files the library wrote, HDF5 and CSV; and the grid helper's contract.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/reader/dustcake_table.h"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/grid.hpp"
#include "dustcake/tables/io.hpp"
#include "tables/table_fixtures.hpp"

using namespace dustcake;
using namespace dustcake::tables;
using dustcake::test::TempPath;

TEST_CASE("reader vs library: identical value, derivative, flags and sigma (HDF5 and CSV)") {
  const Table t = synthetic_demo_table(4242);
  TempPath h5("rv.h5"), csv("rv.csv");
  write_hdf5(t, h5.path);
  write_csv(t, csv.path);
  for (const std::string& path : {h5.path, csv.path}) {
    CAPTURE(path);
    int err = 0;
    char msg[256];
    dustcake_table* r = dustcake_table_open_ex(path.c_str(), &err, msg, sizeof msg);
    REQUIRE_MESSAGE(r, msg);
    CHECK(dustcake_table_n_quantities(r) == static_cast<int>(t.quantities.size()));
    CHECK(dustcake_table_matrix_density(r) == t.material.matrix_density);
    CHECK(std::string(dustcake_table_generator(r)) == t.provenance.generator);
    for (const auto& q : t.quantities) {
      const int qi = dustcake_table_quantity(r, q.name.c_str());
      REQUIRE(qi >= 0);
      CHECK(std::string(dustcake_table_quantity_unit(r, qi)) == q.unit);
      int mismatches = 0;
      for (int k = 0; k <= 3000; ++k) {
        const double phi = 0.005 + 0.7 * k / 3000.0;  // beyond both ends of the grid [0.03, 0.59]
        double v = 0, d = 0, s = 0;
        const int rc = dustcake_table_eval(r, qi, phi, &v, &d);
        const Evaluation e = evaluate(t, q, phi);
        REQUIRE(rc >= 0);
        dustcake_table_sigma(r, qi, phi, &s);
        const bool same = rc == e.flags && (v == e.value) && (d == e.dvalue) && s == e.sigma;
        if (!same) ++mismatches;
      }
      CHECK_MESSAGE(mismatches == 0, q.name);
      // Node values come back bitwise.
      for (size_t i = 0; i < t.phi.size(); ++i) {
        double v = 0;
        dustcake_table_eval(r, qi, t.phi[i], &v, nullptr);
        CHECK(v == q.values[i]);
      }
    }
    dustcake_table_close(r);
  }
}

TEST_CASE("reader vs library: both reject the same invalid file") {
  // A table valid except for Sigma decreasing at one node, written through CSV text (the writer refuses it).
  Table t = synthetic_demo_table(1);
  std::string text = to_csv(t);
  const auto& q = t.at("compressive_strength");
  const std::string a = format_exact(q.values[40]), b = format_exact(q.values[39] * 0.5);
  const auto pos = text.find("," + a + ",");
  REQUIRE(pos != std::string::npos);
  text.replace(pos + 1, a.size(), b);
  TempPath p("bad.csv");
  io::write_file_atomic(p.path, text);
  CHECK_THROWS_AS((void)read_table(p.path), InputError);
  int err = 0;
  CHECK(dustcake_table_open(p.path.c_str(), &err) == nullptr);
  CHECK(err == DUSTCAKE_ERR_VALUE);
}

TEST_CASE("grid: refined grid is strictly monotone, bounded in step and dense where Sigma rises") {
  const sirono::StrengthParams sp{1000.0, 0.02, 0.62, 0.8, 1.0};
  auto q = [&](double phi) { return sirono::branch(sp, phi); };
  GridOptions o;
  o.max_dlogq = 0.05;
  o.max_dphi = 0.02;
  o.min_dphi = 1e-5;
  const auto g = refined_grid(q, 0.03, 0.615, o);
  REQUIRE(g.size() > 10);
  CHECK(g.front() == 0.03);
  CHECK(g.back() == 0.615);
  double smallest = 1, largest = 0;
  for (size_t i = 1; i < g.size(); ++i) {
    const double h = g[i] - g[i - 1];
    CHECK(h > 0);
    CHECK(h <= o.max_dphi * (1 + 1e-12) + o.min_dphi);
    // the ln-step bound holds wherever the step could still shrink
    if (h >= 2 * o.min_dphi) CHECK(std::fabs(std::log(q(g[i]) / q(g[i - 1]))) <= o.max_dlogq * (1 + 1e-12));
    smallest = std::min(smallest, h);
    largest = std::max(largest, h);
  }
  // Near phimax = 0.62 the steps are far smaller than in the middle of the range.
  CHECK(smallest < 0.1 * largest);  // measured: 7.8e-5 vs 2.5e-3
  CHECK(g[g.size() - 1] - g[g.size() - 2] < g[g.size() / 2] - g[g.size() / 2 - 1]);
  CHECK_THROWS_AS(refined_grid(q, 0.3, 0.2), InputError);
  CHECK_THROWS_AS(refined_grid(q, 0.01, 0.5), InputError);  // q is NaN below phi0 = 0.02
  const auto u = uniform_grid(0.1, 0.5, 5);
  CHECK(u == std::vector<double>{0.1, 0.2, 0.30000000000000004, 0.4, 0.5});
  const auto l = log_grid(0.01, 0.5, 7);
  CHECK(l.front() == 0.01);
  CHECK(l.back() == 0.5);
  const auto m = merge_grids({u, {0.2, 0.25}});
  CHECK(m == std::vector<double>{0.1, 0.2, 0.25, 0.30000000000000004, 0.4, 0.5});
}
