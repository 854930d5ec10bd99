#pragma once
// Header-only evaluator of dustcake tables over flat arrays (C++17, no dependencies).
//
// A quantity q(phi) is stored at N grid nodes phi_i with ordinates y_i (ln q_i for the log kinds) over
// abscissae x_i (ln phi_i) and PCHIP slopes d_i = dy/dx, computed once at load by pchip_slopes().
// eval() is one binary search plus one cubic Hermite polynomial; it allocates nothing, throws nothing,
// touches no globals and is marked DUSTCAKE_HOST_DEVICE, so it runs on a GPU over a copied buffer.
//
// PCHIP: Fritsch & Carlson, SIAM J. Numer. Anal. 17 (1980) 238, with the weighted harmonic mean of
// Fritsch & Butland, SIAM J. Sci. Stat. Comput. 5 (1984) 300, and the shape-preserving one-sided end
// formula (Moler, Numerical Computing with MATLAB, sec. 3.6). It is monotone wherever the data are, so
// Sigma(phi) stays monotone and positive with a continuous dSigma/dphi.
#include <math.h>
#include <stddef.h>

#include "dustcake/reader/dustcake_table.h"

#if defined(__CUDACC__) || defined(__HIPCC__)
#define DUSTCAKE_HOST_DEVICE __host__ __device__
#else
#define DUSTCAKE_HOST_DEVICE
#endif

namespace dustcake::reader {

/// Value and derivative dq/dphi [unit of q per unit phi] of one evaluation.
struct Result {
  double value;
  double dvalue;
};

namespace detail {
DUSTCAKE_HOST_DEVICE inline double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }
DUSTCAKE_HOST_DEVICE inline double fabs_(double v) { return v < 0.0 ? -v : v; }
DUSTCAKE_HOST_DEVICE inline bool is_log(int interp) {
  return interp == DUSTCAKE_INTERP_PCHIP_LOGLOG || interp == DUSTCAKE_INTERP_LINEAR_LOGLOG;
}
DUSTCAKE_HOST_DEVICE inline bool is_linear_segments(int interp) {
  return interp == DUSTCAKE_INTERP_LINEAR_LOGLOG || interp == DUSTCAKE_INTERP_LINEAR;
}
DUSTCAKE_HOST_DEVICE inline int bound_bits(unsigned char b) {
  return b == 1 ? DUSTCAKE_FLAG_LOWER_BOUND : (b == 2 ? DUSTCAKE_FLAG_UPPER_BOUND : 0);
}
/// One-sided shape-preserving end slope from the first two intervals (h0, d0 nearer the end).
DUSTCAKE_HOST_DEVICE inline double end_slope(double h0, double h1, double del0, double del1) {
  double d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
  if (sign(d) != sign(del0)) {
    d = 0.0;
  } else if (sign(del0) != sign(del1) && fabs_(d) > fabs_(3.0 * del0)) {
    d = 3.0 * del0;
  }
  return d;
}
}  // namespace detail

/// PCHIP node slopes d[0..n-1] of y(x); x strictly increasing, n >= 2. Writes into caller storage.
DUSTCAKE_HOST_DEVICE inline void pchip_slopes(const double* x, const double* y, size_t n, double* d) {
  if (n < 2) return;
  if (n == 2) {
    d[0] = d[1] = (y[1] - y[0]) / (x[1] - x[0]);
    return;
  }
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = x[k] - x[k - 1], h1 = x[k + 1] - x[k];
    const double del0 = (y[k] - y[k - 1]) / h0, del1 = (y[k + 1] - y[k]) / h1;
    if (del0 * del1 <= 0.0) {
      d[k] = 0.0;  // local extremum or flat piece: zero slope keeps the interpolant monotone
    } else {
      const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
      d[k] = (w1 + w2) / (w1 / del0 + w2 / del1);
    }
  }
  {
    const double h0 = x[1] - x[0], h1 = x[2] - x[1];
    d[0] = detail::end_slope(h0, h1, (y[1] - y[0]) / h0, (y[2] - y[1]) / h1);
  }
  {
    const double h0 = x[n - 1] - x[n - 2], h1 = x[n - 2] - x[n - 3];
    d[n - 1] = detail::end_slope(h0, h1, (y[n - 1] - y[n - 2]) / h0, (y[n - 2] - y[n - 3]) / h1);
  }
}

/// A non-owning view of one quantity: the five node arrays and its policies.
struct QuantityView {
  const double* phi = nullptr;    ///< grid [1]
  const double* x = nullptr;      ///< ln phi (log kinds) or phi
  const double* q = nullptr;      ///< values [unit]
  const double* y = nullptr;      ///< ln q (log kinds) or q
  const double* d = nullptr;      ///< dy/dx at the nodes
  const double* sigma = nullptr;  ///< 1-sigma [unit] or null
  int n = 0;
  int interp = DUSTCAKE_INTERP_PCHIP_LOGLOG;
  int below = DUSTCAKE_POLICY_CLAMP, above = DUSTCAKE_POLICY_CLAMP;
  double valid_lo = 0.0, valid_hi = 1.0;

  /// A view into a flat buffer as returned by dustcake_table_flat().
  DUSTCAKE_HOST_DEVICE static QuantityView from_flat(const double* buffer, const dustcake_quantity_view& v) {
    QuantityView r;
    r.phi = buffer + v.off_phi;
    r.x = buffer + v.off_x;
    r.q = buffer + v.off_q;
    r.y = buffer + v.off_y;
    r.d = buffer + v.off_d;
    r.sigma = v.has_sigma ? buffer + v.off_sigma : nullptr;
    r.n = v.n;
    r.interp = v.interp;
    r.below = v.below;
    r.above = v.above;
    r.valid_lo = v.valid_lo;
    r.valid_hi = v.valid_hi;
    return r;
  }

  /// Index k with phi[k] <= p < phi[k+1] (p inside the grid; the top node maps to the last interval).
  DUSTCAKE_HOST_DEVICE int interval(double p) const {
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      if (phi[mid] <= p) lo = mid; else hi = mid;
    }
    return lo;
  }

  /// Interpolant inside [phi[0], phi[n-1]]: value and dq/dphi.
  DUSTCAKE_HOST_DEVICE Result inside(double p) const {
    const int k = interval(p);
    const bool lg = detail::is_log(interp);
    const double h = x[k + 1] - x[k];
    // Nodes return the stored value exactly (no exp(log(q)) round-off).
    if (p == phi[k] || p == phi[k + 1]) {
      const int i = (p == phi[k]) ? k : k + 1;
      const double dydx = detail::is_linear_segments(interp) ? (y[k + 1] - y[k]) / h : d[i];
      return {q[i], lg ? q[i] * dydx / phi[i] : dydx};
    }
    const double xp = lg ? log(p) : p;
    double yv, dy;
    if (detail::is_linear_segments(interp)) {
      const double s = (y[k + 1] - y[k]) / h;
      yv = y[k] + s * (xp - x[k]);
      dy = s;
    } else {
      // Cubic Hermite on [x_k, x_k+1] with t in [0,1].
      const double t = (xp - x[k]) / h, t2 = t * t, t3 = t2 * t;
      const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t;
      const double h01 = -2.0 * t3 + 3.0 * t2, h11 = t3 - t2;
      yv = h00 * y[k] + h10 * h * d[k] + h01 * y[k + 1] + h11 * h * d[k + 1];
      dy = ((6.0 * t2 - 6.0 * t) * (y[k] - y[k + 1])) / h + (3.0 * t2 - 4.0 * t + 1.0) * d[k] +
           (3.0 * t2 - 2.0 * t) * d[k + 1];
    }
    if (lg) {
      const double v = exp(yv);
      return {v, v * dy / p};  // dq/dphi = q (d ln q / d ln phi) / phi
    }
    return {yv, dy};
  }

  /// Applies an out-of-grid policy at the end node `e` (0 or n-1). Returns the error code or 0.
  DUSTCAKE_HOST_DEVICE int outside(int policy, int e, double p, Result& r) const {
    switch (policy) {
      case DUSTCAKE_POLICY_CLAMP:
        r = {q[e], 0.0};
        return 0;
      case DUSTCAKE_POLICY_INF:
        r = {HUGE_VAL, 0.0};
        return 0;
      case DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG: {
        // Power law through the end node with the interpolant's log-log slope there.
        const Result end = inside(phi[e]);
        const double s = end.dvalue * phi[e] / q[e];
        const double v = q[e] * pow(p / phi[e], s);
        r = {v, s * v / p};
        return 0;
      }
      default:
        r = {NAN, NAN};
        return DUSTCAKE_ERR_OUT_OF_RANGE;
    }
  }

  /// q(phi) with flags (>= 0) or a negative error code; r holds NaN on error.
  DUSTCAKE_HOST_DEVICE int eval(double p, Result& r) const {
    if (!(p > 0.0) || !(p < HUGE_VAL)) {
      r = {NAN, NAN};
      return DUSTCAKE_ERR_ARGUMENT;
    }
    int flags = 0;
    if (p < valid_lo) flags |= DUSTCAKE_FLAG_BELOW_VALID;
    if (p > valid_hi) flags |= DUSTCAKE_FLAG_ABOVE_VALID;
    if (p < phi[0]) {
      const int e = outside(below, 0, p, r);
      return e < 0 ? e : flags | DUSTCAKE_FLAG_BELOW_GRID;
    }
    if (p > phi[n - 1]) {
      const int e = outside(above, n - 1, p, r);
      return e < 0 ? e : flags | DUSTCAKE_FLAG_ABOVE_GRID;
    }
    r = inside(p);
    return flags;
  }

  /// 1-sigma uncertainty: linear in phi between nodes, end values outside. Requires sigma != null.
  DUSTCAKE_HOST_DEVICE double sigma_at(double p) const {
    if (p <= phi[0]) return sigma[0];
    if (p >= phi[n - 1]) return sigma[n - 1];
    const int k = interval(p);
    const double t = (p - phi[k]) / (phi[k + 1] - phi[k]);
    return sigma[k] + t * (sigma[k + 1] - sigma[k]);
  }
};

/// DUSTCAKE_FLAG_LOWER_BOUND / _UPPER_BOUND bits at phi from per-node bound codes (0 estimate, 1 lower bound,
/// 2 upper bound; schema 2.x `<q>_bound`): a value rests on a bound when the node it equals, or either node of
/// the interval it is interpolated in, is one; outside the grid the end node counts. bound may be null (0).
DUSTCAKE_HOST_DEVICE inline int bound_flags(const double* phi, const unsigned char* bound, int n, double p) {
  if (!bound || n < 1) return 0;
  using detail::bound_bits;
  if (!(p > phi[0])) return bound_bits(bound[0]);
  if (!(p < phi[n - 1])) return bound_bits(bound[n - 1]);
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    if (phi[mid] <= p) lo = mid; else hi = mid;
  }
  if (p == phi[lo]) return bound_bits(bound[lo]);
  return bound_bits(bound[lo]) | bound_bits(bound[lo + 1]);
}

}  // namespace dustcake::reader
