#include "dustcake/tables/demo.hpp"

#include <cmath>
#include <random>

#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/grid.hpp"
#include "dustcake/tables/quality.hpp"

namespace dustcake::tables {

Table synthetic_demo_table(std::uint64_t seed, const std::string& command_line) {
  MaterialInfo m;
  m.name = "synthetic-demo";
  m.monomer_radius = 6e-7;
  m.matrix_density = 2000;
  m.surface_energy = 0.02;
  m.youngs_modulus = 5.4e10;
  m.poisson_ratio = 0.17;
  m.xi_crit_rolling = 2e-10;
  m.preparation = "synthetic";
  m.references = {"synthetic test data, no reference"};
  // Made-up Sirono parameters (miluphcuda form); phi0 < 0.125 and phimax > 0.58 so miluphcuda is real.
  const sirono::StrengthParams sp{1000.0, 0.02, 0.62, 0.8, 1.0};
  auto sigma = [&](double phi) { return sirono::branch(sp, phi); };
  GridOptions go;
  go.max_dlogq = 0.1;
  go.max_dphi = 0.02;
  Table t = make_table(m, refined_grid(sigma, 0.03, 0.59, go), command_line);
  t.spacing = "refined: |d ln Sigma| <= 0.1, dphi <= 0.02";
  t.provenance.seeds = {seed};
  t.provenance.input = "synthetic_demo_table(seed)";
  const double lo = 0.1, hi = 0.5;  // pretend the "simulations" covered this range
  auto flags_for = [&](double phi) {
    return static_cast<std::uint8_t>(phi < lo || phi > hi ? PointFlag::extrapolated : PointFlag::model);
  };
  auto make = [&](const std::string& name, const std::string& unit, const std::string& sym, auto fn, RangePolicy above) {
    Quantity q;
    q.name = name;
    q.unit = unit;
    q.symbol = sym;
    q.method = "synthetic (made-up model curve for reader tests)";
    q.valid_phi_min = lo;
    q.valid_phi_max = hi;
    q.below = RangePolicy::clamp;
    q.above = above;
    for (double phi : t.phi) {
      q.values.push_back(fn(phi));
      q.sigma.push_back(0.1 * fn(phi));
      q.flags.push_back(flags_for(phi));
    }
    return q;
  };
  t.add(make("compressive_strength", "Pa", "Sigma", sigma, RangePolicy::inf));
  Quantity tens = make("tensile_strength", "Pa", "T", [](double phi) { return sirono::miluphcuda_tensile(phi); },
                       RangePolicy::extrapolate_loglog);
  tens.sign_convention = "positive magnitude; tension is negative in miluphcuda";
  t.add(tens);
  auto K = [](double phi) { return 1e5 * std::pow(phi / 0.3, 3.0); };
  t.add(make("bulk_modulus", "Pa", "K", K, RangePolicy::extrapolate_loglog));
  t.add(make("sound_speed", "m s-1", "c_s", [&](double phi) { return std::sqrt(K(phi) / (phi * m.matrix_density)); },
             RangePolicy::extrapolate_loglog));
  // Noisy samples (5 % log-normal scatter, fixed seed) and fits to them, as a build would record them.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  SampleSet ss{"compressive_strength", {}, {}, {}, {}}, sk{"bulk_modulus", {}, {}, {}, {}};
  for (int i = 0; i < 24; ++i) {
    const double phi = lo + (hi - lo) * i / 23.0;
    ss.phi.push_back(phi);
    ss.value.push_back(sigma(phi) * std::exp(noise(rng)));
    ss.seed.push_back(seed + static_cast<std::uint64_t>(i));
    sk.phi.push_back(phi);
    sk.value.push_back(K(phi) * std::exp(noise(rng)));
    sk.seed.push_back(seed + static_cast<std::uint64_t>(i));
  }
  t.fits.push_back(fit_sirono_strength(ss.phi, ss.value, miluphcuda_safe_fit_options()));
  t.fits.push_back(fit_power_law(sk.phi, sk.value, "bulk_modulus_power_law", "bulk_modulus", "Pa"));
  // Quality figures as a build stores them (the samples' known 5 % scatter as their relative error).
  store_quality(t.fits[0], assess_fit(t.fits[0], ss.phi, ss.value, std::vector<double>(ss.phi.size(), 0.05)));
  store_quality(t.fits[1], assess_fit(t.fits[1], sk.phi, sk.value, std::vector<double>(sk.phi.size(), 0.05)));
  // The tensile strength above the "simulated" range is marked a lower bound (a reader test of <q>_bound).
  if (Quantity* q = t.find("tensile_strength")) {
    q->bounds.assign(t.phi.size(), 0);
    for (std::size_t i = 0; i < t.phi.size(); ++i)
      if (t.phi[i] > hi) q->bounds[i] = static_cast<std::uint8_t>(BoundFlag::lower);
  }
  t.provenance.samples = {ss, sk};
  return t;
}

}  // namespace dustcake::tables
