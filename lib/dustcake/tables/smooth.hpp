#pragma once
// Monotone smoothing of binned simulation means in log-log: how a table follows its data inside the simulated
// range (docs/tables.md "From samples to the table").
//
// The points (phi_i, y_i) with relative 1-sigma errors s_i (the seed scatter of bin means) are smoothed in
// (x, u) = (ln phi, ln y) by a penalised least-squares (Whittaker-Henderson) smoother,
//     minimise  sum_i ((u_i - v_i)/s_i)^2 + lambda sum_j c_j (second divided difference of v at j)^2,
// followed by a weighted isotonic regression (pool-adjacent-violators, weights 1/s_i^2) that makes v
// non-decreasing. The penalty acts on the curvature in log-log, so a power law is never bent, and lambda is the
// LARGEST value of a decreasing ladder for which the result stays inside the data's band:
//     every |v_i - u_i| <= band_z s_i   and   mean((v_i - u_i)/s_i)^2 <= max_chi2_per_point.
// lambda = 0 (the last rung) is the isotonic regression of the data alone. Why this and not a fitted model: the
// table must follow the data where there are data, so the smoother only removes the seed noise the band allows;
// the isotonic step keeps Sigma (and every strength or modulus) non-decreasing in phi, as the load rules and the
// physics of compaction require; a monotone PCHIP in (ln phi, ln q) through the smoothed nodes -- the reader's
// interpolation -- then stays monotone between them (Fritsch & Carlson 1980).
#include <string>
#include <vector>

namespace dustcake::tables {

struct SmoothOptions {
  double band_z = 2.0;               ///< every smoothed point within band_z sigma of its datum [1]
  double max_chi2_per_point = 1.0;   ///< mean squared pull allowed [1]
};

struct SmoothResult {
  std::vector<double> value;   ///< smoothed values at the input phis (same unit as the input), non-decreasing
  double lambda = 0;           ///< the chosen penalty, in units of the weight scale (0: isotonic regression only)
  double chi2_per_point = 0;   ///< mean of ((ln v - ln y)/s)^2
  double max_pull = 0;         ///< max |ln v - ln y| / s
  int outside_band = 0;        ///< points with a pull > band_z (only when even lambda = 0 cannot avoid it: the
                               ///< data themselves fall by more than the band allows)
  std::string method;          ///< one line for the quantity's method text
};

/// phi strictly increasing and > 0, value > 0, sigma_ln > 0 (same sizes, n >= 1). Throws InputError otherwise.
SmoothResult monotone_smooth(const std::vector<double>& phi, const std::vector<double>& value,
                             const std::vector<double>& sigma_ln, const SmoothOptions& opt = {});

/// Weighted isotonic (non-decreasing) regression of y with weights w > 0 (pool adjacent violators): the
/// non-decreasing sequence closest to y in the weighted least-squares sense.
std::vector<double> isotonic_regression(const std::vector<double>& y, const std::vector<double>& w);

}  // namespace dustcake::tables
