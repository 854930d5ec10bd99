#pragma once
// Separations x_j - x_i with the periodic box's minimum image, one pair or four pairs in four lanes: the one gather
// and image rule of the hot loops that need separations outside the contact blocks (the onset test of the candidate
// pairs, kernels.cpp; the virial's contact sums, periodic.cpp). Included only by those two files.
#include <Eigen/Core>

#include "dustcake/nbody/formulas.hpp"
#include "dustcake/nbody/simd.hpp"

namespace dustcake::nbody::sep {

/// The box as the loops hold it: the edge lengths and which axes are periodic.
struct Image {
  double L[3];
  bool per[3];
};

template <class T>
DUSTCAKE_INLINE void min_image(fm::V3<T>& d, const Image& b) {
  if (b.per[0]) d.x = fm::min_image(d.x, b.L[0]);
  if (b.per[1]) d.y = fm::min_image(d.y, b.L[1]);
  if (b.per[2]) d.z = fm::min_image(d.z, b.L[2]);
}

/// x[j] - x[i], minimum image.
template <class Unused = void>
DUSTCAKE_INLINE fm::V3<double> separation(const Eigen::Vector3d* x, int i, int j, const Image& b) {
  const Eigen::Vector3d &xi = x[static_cast<std::size_t>(i)], &xj = x[static_cast<std::size_t>(j)];
  fm::V3<double> d{xj.x() - xi.x(), xj.y() - xi.y(), xj.z() - xi.z()};
  min_image(d, b);
  return d;
}

/// x[j[l]] - x[i[l]] in lane l = 0..3, minimum image.
template <class Unused = void>
DUSTCAKE_INLINE fm::V3<simd::Vd4> separations4(const Eigen::Vector3d* x, const int* i, const int* j, const Image& b) {
  using simd::Vd4;
  const double* xi[4];
  const double* xj[4];
  for (std::size_t l = 0; l < 4; ++l) {
    xi[l] = x[static_cast<std::size_t>(i[l])].data();
    xj[l] = x[static_cast<std::size_t>(j[l])].data();
  }
  fm::V3<Vd4> d{Vd4{xj[0][0], xj[1][0], xj[2][0], xj[3][0]} - Vd4{xi[0][0], xi[1][0], xi[2][0], xi[3][0]},
                Vd4{xj[0][1], xj[1][1], xj[2][1], xj[3][1]} - Vd4{xi[0][1], xi[1][1], xi[2][1], xi[3][1]},
                Vd4{xj[0][2], xj[1][2], xj[2][2], xj[3][2]} - Vd4{xi[0][2], xi[1][2], xi[2][2], xi[3][2]}};
  min_image(d, b);
  return d;
}

}  // namespace dustcake::nbody::sep
