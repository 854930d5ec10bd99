#pragma once
// The aggregate builders' random numbers: std::mt19937_64 (whose output sequence the C++ standard fixes) with
// our own transforms to doubles, directions and rotations, because the std:: distributions are
// implementation-defined. Builders are single-threaded and draw in a fixed order, so one seed gives a
// bit-identical aggregate for any OpenMP thread count (and on any platform with the same libm).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace dustcake::aggregate {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : m_gen(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one 64-bit draw.
  double uniform() { return static_cast<double>(m_gen() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform unit vector on the sphere (Archimedes: z uniform in [-1, 1], azimuth uniform).
  Eigen::Vector3d direction() {
    const double z = 2.0 * uniform() - 1.0;
    const double phi = 2.0 * std::numbers::pi * uniform();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  /// Uniform random rotation (Shoemake 1992, uniform unit quaternion from three uniforms).
  Eigen::Matrix3d rotation() {
    const double u1 = uniform(), u2 = uniform(), u3 = uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
    Eigen::Quaterniond q(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3));
    return q.normalized().toRotationMatrix();
  }

 private:
  std::mt19937_64 m_gen;
};

/// Two unit vectors e1, e2 completing the unit vector u to a right-handed orthonormal basis.
inline void orthonormal_basis(const Eigen::Vector3d& u, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a = std::abs(u.x()) < 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
  e1 = u.cross(a).normalized();
  e2 = u.cross(e1);
}

}  // namespace dustcake::aggregate
