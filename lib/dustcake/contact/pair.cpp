#include "dustcake/contact/pair.hpp"

#include <cmath>
#include <string>

#include "dustcake/core/error.hpp"

namespace dustcake::contact {

std::string_view to_string(Geometry g) { return g == Geometry::sphere_sphere ? "sphere-sphere" : "sphere-flat"; }
Geometry parse_geometry(std::string_view s) {
  if (s == "sphere-sphere") return Geometry::sphere_sphere;
  if (s == "sphere-flat") return Geometry::sphere_flat;
  throw InputError("geometry", std::string(s), "sphere-sphere or sphere-flat");
}

PairProperties pair_properties(const Material& m1, double r1, const Material& m2, double r2, const PairOptions& opt) {
  require_in_range("radius", r1, 0.0, 1e-2, "m");
  if (!std::isinf(r2)) require_in_range("radius of the second grain", r2, 0.0, 1e-2, "m");
  PairProperties p;
  p.options = opt;
  const bool same = m1.name == m2.name;
  const double R = reduced_radius(r1, r2);
  const double E_star = same ? m1.pair_effective_modulus()
                             : effective_modulus(m1.youngs_modulus, m1.poisson_ratio, m2.youngs_modulus,
                                                 m2.poisson_ratio);
  const double gamma = same ? m1.surface_energy : std::sqrt(m1.surface_energy * m2.surface_energy);
  p.jkr = Jkr::make(gamma, R, E_star);
  const double mass1 = sphere_mass(r1, m1.density);
  if (std::isinf(r2)) {
    p.mu = mass1;
  } else {
    const double mass2 = sphere_mass(r2, m2.density);
    p.mu = mass1 * mass2 / (mass1 + mass2);
  }
  p.nu = 0.5 * (m1.poisson_ratio + m2.poisson_ratio);
  p.G_star = effective_shear_modulus(m1.youngs_modulus, m1.poisson_ratio, m2.youngs_modulus, m2.poisson_ratio);
  p.G_twist = twisting_modulus(opt.twisting_modulus, m1.youngs_modulus, m1.poisson_ratio, m2.youngs_modulus,
                               m2.poisson_ratio);
  const double roll_mult = 0.5 * (m1.rolling_multiplier + m2.rolling_multiplier);
  const double slide_mult = 0.5 * (m1.sliding_multiplier + m2.sliding_multiplier);
  const double twist_mult = 0.5 * (m1.twisting_multiplier + m2.twisting_multiplier);
  p.k_r = roll_mult * rolling_stiffness(p.jkr.Fc, R);
  p.k_s = slide_mult * sliding_stiffness(p.G_star, p.jkr.a0);
  p.k_t = twist_mult * twisting_stiffness(p.G_twist, p.jkr.a0);
  p.xi_roll = opt.rolling_critical == RollingCritical::material ? 0.5 * (m1.xi_crit + m2.xi_crit) : p.jkr.a0 / 12.0;
  p.xi_slide = sliding_critical_displacement(p.nu, p.jkr.a0);
  p.phi_twist = twisting_critical_angle();
  p.E_roll = roll_mult * rolling_energy(gamma, R, p.xi_roll);  // = (pi/2) k_r R xi_crit
  p.E_break = p.jkr.breaking_energy();
  p.E_cycle = p.jkr.cycle_energy();
  p.asperity_epsilon = 0.5 * (m1.asperity_epsilon + m2.asperity_epsilon);
  p.period = vibration_period(p.mu, p.jkr.k_n);
  p.t_c = std::sqrt(mass1 * p.jkr.delta_c / p.jkr.Fc);
  p.viscoelastic_time = 0.5 * (m1.viscoelastic_time + m2.viscoelastic_time);
  return p;
}

PairProperties pair_properties(const Material& m, double r0, Geometry g, const PairOptions& opt) {
  return pair_properties(m, r0, m, g == Geometry::sphere_sphere ? r0 : std::numeric_limits<double>::infinity(), opt);
}

CoulombCoefficients coulomb_coefficients(const PairProperties& p) {
  CoulombCoefficients c;
  c.mu_s = p.k_s * p.xi_slide / (2.0 * p.jkr.Fc);
  c.mu_roll = p.k_r * p.xi_roll / (2.0 * p.jkr.Fc);
  c.mu_twist = p.k_t * p.phi_twist / (2.0 * p.jkr.Fc);
  return c;
}

}  // namespace dustcake::contact
