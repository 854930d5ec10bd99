#pragma once
// Table grids in the filling factor phi: strictly increasing, inside (0,1), dense where a curve is steep.
#include <functional>
#include <vector>

namespace dustcake::tables {

struct GridOptions {
  double max_dlogq = 0.05;  ///< largest |ln q(phi_{i+1}) - ln q(phi_i)| wanted between neighbours [1]
  double max_dphi = 0.02;   ///< largest step [1] (the floor on resolution where q is flat)
  double min_dphi = 1e-5;   ///< smallest step [1]; steps stop shrinking here (q diverging)
  int max_points = 4000;    ///< safety limit; exceeded -> InputError
};

/// Grid on [phi_lo, phi_hi] (both included) whose steps are the largest power-of-two fraction of
/// max_dphi that keeps |d ln q| <= max_dlogq, i.e. equal steps in ln q where q rises steeply and equal
/// steps in phi where it is flat. q must be finite and > 0 on the range. Throws InputError for a bad
/// range (0 < phi_lo < phi_hi < 1 required) or options.
std::vector<double> refined_grid(const std::function<double(double)>& q, double phi_lo, double phi_hi,
                                 const GridOptions& opt = {});

/// n points equally spaced in phi (n >= 2).
std::vector<double> uniform_grid(double phi_lo, double phi_hi, int n);
/// n points equally spaced in ln phi (n >= 2).
std::vector<double> log_grid(double phi_lo, double phi_hi, int n);
/// Union of grids, sorted, with points closer than `tol` merged (the first kept).
std::vector<double> merge_grids(const std::vector<std::vector<double>>& grids, double tol = 1e-12);

}  // namespace dustcake::tables
