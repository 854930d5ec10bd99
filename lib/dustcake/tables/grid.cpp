#include "dustcake/tables/grid.hpp"

#include <algorithm>
#include <cmath>

#include "dustcake/core/error.hpp"

namespace dustcake::tables {

namespace {
void check_range(double lo, double hi) {
  require_in_range("phi_lo", lo, 0.0, 1.0);
  require_in_range("phi_hi", hi, lo, 1.0);
}
double logq(const std::function<double(double)>& q, double phi) {
  const double v = q(phi);
  if (!(std::isfinite(v) && v > 0))
    throw InputError("q(phi) at phi = " + format_number(phi), format_number(v), "> 0 and finite (refined_grid needs a positive curve)");
  return std::log(v);
}
}  // namespace

std::vector<double> refined_grid(const std::function<double(double)>& q, double phi_lo, double phi_hi, const GridOptions& o) {
  check_range(phi_lo, phi_hi);
  require_positive("max_dlogq", o.max_dlogq);
  require_positive("max_dphi", o.max_dphi);
  require_in_range("min_dphi", o.min_dphi, 0.0, o.max_dphi, "", false, true);
  std::vector<double> g{phi_lo};
  double phi = phi_lo, lq = logq(q, phi_lo);
  while (phi < phi_hi) {
    double step = o.max_dphi;
    double next = std::min(phi + step, phi_hi), lnext = logq(q, next);
    while (std::fabs(lnext - lq) > o.max_dlogq && step * 0.5 >= o.min_dphi) {
      step *= 0.5;
      next = std::min(phi + step, phi_hi);
      lnext = logq(q, next);
    }
    // Avoid a sliver before the end: stretch the last step onto phi_hi when what is left is < min_dphi.
    if (phi_hi - next < o.min_dphi && next < phi_hi) {
      next = phi_hi;
      lnext = logq(q, next);
    }
    g.push_back(next);
    phi = next;
    lq = lnext;
    if (static_cast<int>(g.size()) > o.max_points)
      throw InputError("refined_grid points", "> " + std::to_string(o.max_points),
                       "<= max_points (raise max_dlogq or min_dphi, or end the range below the divergence)");
  }
  return g;
}

std::vector<double> uniform_grid(double lo, double hi, int n) {
  check_range(lo, hi);
  if (n < 2) throw InputError("grid points", std::to_string(n), ">= 2");
  std::vector<double> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  g.back() = hi;
  return g;
}

std::vector<double> log_grid(double lo, double hi, int n) {
  check_range(lo, hi);
  if (n < 2) throw InputError("grid points", std::to_string(n), ">= 2");
  std::vector<double> g(static_cast<size_t>(n));
  const double a = std::log(lo), b = std::log(hi);
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = std::exp(a + (b - a) * i / (n - 1));
  g.front() = lo;
  g.back() = hi;
  return g;
}

std::vector<double> merge_grids(const std::vector<std::vector<double>>& grids, double tol) {
  std::vector<double> all;
  for (const auto& g : grids) all.insert(all.end(), g.begin(), g.end());
  std::sort(all.begin(), all.end());
  std::vector<double> out;
  for (double v : all)
    if (out.empty() || v - out.back() > tol) out.push_back(v);
  return out;
}

}  // namespace dustcake::tables
