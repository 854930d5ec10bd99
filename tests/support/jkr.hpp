#pragma once
// The JKR stiffness range of a lattice bond stretched by +- d0 e around its equilibrium overlap delta0, relative to
// k_n, plus 1e-3: the tolerance of the sc lattice's moduli (to first order a +/- pair measures k_n at delta0 exactly).
// Shared by the live-moduli and relaxation tests.
#include <algorithm>

#include "dustcake/contact/jkr.hpp"

namespace dustcake::test {

inline double jkr_stiffness_tolerance(const contact::Jkr& j, double d0, double e) {
  auto k_at = [&](double delta) {
    const double h = 1e-4 * j.delta0;
    return -(j.force(delta + h) - j.force(delta - h)) / (2 * h);
  };
  const double de = d0 * e;
  const double a = k_at(j.delta0 - de), b = k_at(j.delta0 + de);
  return (std::max(a, b) - std::min(a, b)) / j.k_n + 1e-3;
}

}  // namespace dustcake::test
