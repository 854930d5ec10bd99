#pragma once
// Tangential contact springs of Dominik & Tielens 1997 and Wada et al. 2007 ("Wada07"): rolling, sliding,
// twisting stiffnesses, their critical displacements, and the rolling energy. SI units.
#include <string>
#include <string_view>

namespace dustcake::contact {

/// Which shear modulus enters the twisting stiffness k_t = (16/3) G_t a0^3.
enum class TwistingModulus {
  half_shear,  ///< G_t = series of the two half-spaces, G/2 for one material (Lumajord update; default)
  effective,   ///< G_t = G* = G/(2(2-nu)) (Seizinger's original code)
};
/// How the critical rolling displacement is chosen.
enum class RollingCritical {
  material,    ///< xi_crit from the material (PD08: 20 A)
  krijt2014,   ///< xi_crit = a0/12 (Krijt, Dominik & Tielens 2014)
};

std::string_view to_string(TwistingModulus);
std::string_view to_string(RollingCritical);
TwistingModulus parse_twisting_modulus(std::string_view);   ///< "half-shear" | "effective"
RollingCritical parse_rolling_critical(std::string_view);   ///< "material" | "krijt2014"

/// Rolling stiffness k_r = 4 Fc / R = 12 pi gamma [N/m] (Wada07; torque magnitude k_r R xi).
double rolling_stiffness(double Fc, double R);
/// Sliding stiffness k_s = 8 G* a0 [N/m] (Wada07).
double sliding_stiffness(double G_star, double a0);
/// Twisting stiffness k_t = (16/3) G_t a0^3 [N m] (Wada07).
double twisting_stiffness(double G_t, double a0);
/// Twisting modulus G_t for two materials: G1 G2/(G1 + G2) (= G/2) or G*.
double twisting_modulus(TwistingModulus conv, double E1, double nu1, double E2, double nu2);
/// Critical sliding displacement xi_s,crit = (2 - nu) a0 / (16 pi) [m] (Wada07).
double sliding_critical_displacement(double nu, double a0);
/// Critical twisting angle phi_crit = 1/(16 pi) [rad] (Wada07).
double twisting_critical_angle();
/// Energy to roll a grain over pi/2: E_roll = 6 pi^2 gamma R xi_crit = (pi/2) 4 Fc xi_crit [J]
/// (Dominik & Tielens 1997; PD08 introduction).
double rolling_energy(double gamma, double R, double xi_crit);
/// Elastic energy of the rolling spring at threshold, 1/2 k_r xi_crit^2 [J]; this is PD08's
/// eq. 4.2 "e_roll = 6 pi gamma xi^2" (with k_r = 12 pi gamma), not E_roll.
double rolling_spring_energy_at_threshold(double k_r, double xi_crit);

}  // namespace dustcake::contact
