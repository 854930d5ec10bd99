#pragma once
// Small geometric helpers shared by the closed-form checks and the aggregate statistics. SI units.
#include <numbers>

namespace dustcake::geometry {

/// Volume of a cylinder of diameter d and height h [m^3].
inline double cylinder_volume(double d, double h) { return std::numbers::pi * 0.25 * d * d * h; }
/// Filling factor of n spheres of radius r0 inside volume V: n (4/3) pi r0^3 / V [1].
inline double filling_factor(double n, double r0, double V) {
  return n * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0 / V;
}

}  // namespace dustcake::geometry
