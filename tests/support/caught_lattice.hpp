#pragma once
// The compression set-up that catches a periodic simple-cubic lattice at its contact distance: shared by the
// live-moduli tests and the campaign-forks test of `table build` (one builder, two callers).
#include <cmath>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/contact/jkr.hpp"
#include "dustcake/experiments/isotropic.hpp"

namespace dustcake::test {

/// The sc lattice `agg` (`cells` grains per edge, radius r0, bonds of the JKR pair `j`) compressed slowly and caught
/// at its first sample, a linear strain of ~1e-12: the bonds at delta0 (JKR + Wada springs, no damping: an affine sc
/// deformation turns no bond). The probe phi is listed (an expansion probe of 1e-5); the forks are left to the caller.
inline experiments::IsotropicSetup caught_lattice_setup(const aggregate::Aggregate& agg, int cells, double r0,
                                                        const contact::Jkr& j) {
  experiments::IsotropicSetup s;
  s.model = nbody::ModelConfig{};
  s.edge_speed = 1e-4;
  s.sample_steps = 10;
  s.max_filling_factor = 0.6;
  const double a = 2 * r0 - j.delta0;
  const double phi0 = static_cast<double>(agg.size()) * 4.0 / 3.0 * M_PI * r0 * r0 * r0 / std::pow(cells * a, 3);
  s.probe_phi = {phi0 * (1 + 1e-13)};
  s.probe.max_strain = 1e-5;
  s.probe.modulus_strain = 1e-6;
  s.probe.sample_steps = 1;
  s.probe.smoothing_strain = 0;
  return s;
}

}  // namespace dustcake::test
