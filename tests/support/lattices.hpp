#pragma once
// Periodic simple-cubic lattices shared by the experiment and seam tests (one builder, several callers).
#include <Eigen/Core>
#include <string>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/aggregate/builders.hpp"

namespace dustcake::test {

/// A periodic simple-cubic lattice of `grains` grains of radius `radius` built by aggregate::build (touching
/// grains, the builder's spacing).
inline aggregate::Aggregate periodic_sc(int grains, double radius) {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::simple_cubic;
  o.grains = grains;
  o.radius = radius;
  o.periodic = true;
  return aggregate::build(o);
}

/// An nx x ny x nz bonded cubic block at spacing d0 (aggregate::bonded_cubic_block), made periodic with a box of
/// (nx, ny, nz) d0 centred on the lattice, so every grain has its six bonds.
inline aggregate::Aggregate periodic_bonded_block(int nx, int ny, int nz, double d0, double radius,
                                                  const std::string& material) {
  auto agg = aggregate::bonded_cubic_block(nx, ny, nz, d0, radius, material);
  Eigen::Vector3d lo = agg.position[0];
  for (const auto& x : agg.position) lo = lo.cwiseMin(x);
  agg.periodic = {true, true, true};
  agg.box_lo = lo - Eigen::Vector3d::Constant(0.5 * d0);
  agg.box_hi = agg.box_lo + Eigen::Vector3d(nx * d0, ny * d0, nz * d0);
  return agg;
}
inline aggregate::Aggregate periodic_bonded_block(int n, double d0, double radius, const std::string& material) {
  return periodic_bonded_block(n, n, n, d0, radius, material);
}

}  // namespace dustcake::test
