#include "dustcake/contact/tangential.hpp"

#include <numbers>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/core/error.hpp"

namespace dustcake::contact {

using std::numbers::pi;

std::string_view to_string(TwistingModulus c) { return c == TwistingModulus::half_shear ? "half-shear" : "effective"; }
std::string_view to_string(RollingCritical c) { return c == RollingCritical::material ? "material" : "krijt2014"; }

TwistingModulus parse_twisting_modulus(std::string_view s) {
  if (s == "half-shear" || s == "G/2") return TwistingModulus::half_shear;
  if (s == "effective" || s == "G*") return TwistingModulus::effective;
  throw InputError("twisting modulus", std::string(s), "half-shear (G/2) or effective (G*)");
}

RollingCritical parse_rolling_critical(std::string_view s) {
  if (s == "material") return RollingCritical::material;
  if (s == "krijt2014" || s == "a0/12") return RollingCritical::krijt2014;
  throw InputError("rolling critical displacement", std::string(s), "material or krijt2014 (a0/12)");
}

double rolling_stiffness(double Fc, double R) { return 4.0 * Fc / R; }
double sliding_stiffness(double G_star, double a0) { return 8.0 * G_star * a0; }
double twisting_stiffness(double G_t, double a0) { return 16.0 / 3.0 * G_t * a0 * a0 * a0; }

double twisting_modulus(TwistingModulus conv, double E1, double nu1, double E2, double nu2) {
  if (conv == TwistingModulus::effective) return effective_shear_modulus(E1, nu1, E2, nu2);
  const double G1 = shear_modulus(E1, nu1), G2 = shear_modulus(E2, nu2);
  return G1 * G2 / (G1 + G2);
}

double sliding_critical_displacement(double nu, double a0) { return (2.0 - nu) * a0 / (16.0 * pi); }
double twisting_critical_angle() { return 1.0 / (16.0 * pi); }
double rolling_energy(double gamma, double R, double xi_crit) { return 6.0 * pi * pi * gamma * R * xi_crit; }
double rolling_spring_energy_at_threshold(double k_r, double xi_crit) { return 0.5 * k_r * xi_crit * xi_crit; }

}  // namespace dustcake::contact
