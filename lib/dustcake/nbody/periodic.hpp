#pragma once
// Periodic boundaries for the N-body engine (docs/experiments.md "Periodic box"). In each periodic direction
// pair separations use the minimum image and positions are wrapped into [lo, hi). The box can be rescaled
// affinely about its centre (isotropic compression). The box must be larger than twice the largest
// interaction range (2 r_max + skin) in every periodic direction. SI units.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "dustcake/nbody/formulas.hpp"

namespace dustcake::nbody {

struct PeriodicBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  ///< [m]
  std::array<bool, 3> periodic{false, false, false};

  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
  Eigen::Vector3d length() const { return hi - lo; }
  double volume() const { return (hi - lo).prod(); }  ///< [m^3]
  /// Minimum image of a separation vector whose components are below 1.5 L in magnitude (positions are kept
  /// wrapped into the box, so their differences are below L): one image shift of L where |d| > L/2. The engine's
  /// vectorised kernels use the same compare-and-select (formulas.hpp, fm::min_image), so both agree bitwise.
  Eigen::Vector3d min_image(Eigen::Vector3d d) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[static_cast<std::size_t>(k)]) {
        const double L = hi[k] - lo[k], h = 0.5 * L;
        d[k] = d[k] > h ? d[k] - L : (d[k] < -h ? d[k] + L : d[k]);
      }
    return d;
  }
  /// min_image(b - a) as three doubles, the same bits. The hot loops use it: it keeps the components in
  /// registers, where min_image's Eigen result is written component by component and then read as one 16-byte
  /// packet (its dot products and norms), a load the store forwarding cannot serve (a stall of ~10 cycles).
  DUSTCAKE_INLINE fm::V3<double> image_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    fm::V3<double> d{b.x() - a.x(), b.y() - a.y(), b.z() - a.z()};
    if (periodic[0]) d.x = fm::min_image(d.x, hi[0] - lo[0]);
    if (periodic[1]) d.y = fm::min_image(d.y, hi[1] - lo[1]);
    if (periodic[2]) d.z = fm::min_image(d.z, hi[2] - lo[2]);
    return d;
  }
  /// Position wrapped into [lo, hi) in the periodic directions.
  Eigen::Vector3d wrap(Eigen::Vector3d x) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[static_cast<std::size_t>(k)]) x[k] = wrap1(x[k], lo[k], hi[k]);
    return x;
  }
  /// One component of wrap(): x - L floor((x - lo) / L), then one L off where round-off left x at hi. A grain
  /// inside the box (0 <= x - lo < L, every grain but the few that crossed an edge this step) has floor(...) = 0
  /// (x - lo < L gives a quotient below 1 after rounding), so it is returned as it is without the division:
  /// the same bits as the full formula.
  static double wrap1(double x, double lo, double hi) {
    const double L = hi - lo, u = x - lo;
    if (u >= 0.0 && u < L) return x;
    x -= L * std::floor(u / L);
    if (x >= hi) x -= L;  // round-off at the upper edge
    return x;
  }
};

using PairList = std::vector<std::pair<int, int>>;
/// O(N^2) with the minimum image (the oracle for the tests).
PairList find_pairs_brute_force_periodic(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                                         double skin, const PeriodicBox& box);
/// Cell list with periodic wrap of the cell indices (falls back to brute force when a periodic direction
/// holds fewer than 3 cells). Sorted by (i, j).
PairList find_pairs_periodic(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, double skin,
                             const PeriodicBox& box);

}  // namespace dustcake::nbody
