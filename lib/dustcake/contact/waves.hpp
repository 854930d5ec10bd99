#pragma once
// Linear-chain and rolling sound speeds (PD08 eqs. 4.29, 4.33), vibration period and the PD08 weak
// damping constant (eq. 4.11). SI units.
#include <string_view>

namespace dustcake::contact {

/// Spring bookkeeping of a chain of n grains of length L = (n-1)(2 r0 - delta0).
enum class ChainSprings {
  pd08,         ///< PD08 eq. 4.29: L = (n-1)(2 r0 - delta0), k_L = k/n, factor (1 - 1/n) (default)
  n_minus_one,  ///< n - 1 springs in series: factor sqrt((n-1)/n)
};
/// Rolling spring constant used for the rolling sound speed (PD08 eq. 4.31-4.33 and physics.md section 3).
enum class RollingSpring {
  pd08,     ///< k = 6 pi gamma (PD08 eq. 4.31; reproduces its 16.5 m/s) (default)
  no_slip,  ///< k = 3 pi gamma (no-slip rolling of equal spheres moves the centre by 2 xi)
  wada,     ///< k = 12 pi gamma = 4 Fc / R (Wada et al. 2007 rolling stiffness)
};
std::string_view to_string(ChainSprings);
std::string_view to_string(RollingSpring);
ChainSprings parse_chain_springs(std::string_view);   ///< "pd08" | "n-minus-one"
RollingSpring parse_rolling_spring(std::string_view); ///< "pd08" | "no-slip" | "wada"
double rolling_spring_constant(RollingSpring conv, double gamma);  ///< [N/m]

/// Chain sound speed c = f(n) (2 r0 - delta0) sqrt(k/m) [m/s] (PD08 eq. 4.29), where f = 1 - 1/n (pd08)
/// or sqrt((n-1)/n); n = 0 means an infinite chain (f = 1). k is the spring constant between neighbours.
double chain_sound_speed(int n, double r0, double delta0, double k, double m, ChainSprings conv = ChainSprings::pd08);

/// Vibration period T = 2 pi sqrt(mu / k) [s].
double vibration_period(double mu, double k);
/// PD08 eq. 4.11 damping constant c for F = -c v_n, chosen so that a fraction `decay` of the vibration
/// energy is gone after `periods` periods: E ~ exp(-c t / mu)  =>  c = mu ln(1/(1-decay)) / (periods T) [kg/s].
double weak_damping_constant(double mu, double k, double decay = 0.95, double periods = 100.0);

/// Viscoelastic damping constant c_vis = 2 T_vis E* / nu^2 of F = -c_vis a d delta/dt (Krijt et al. 2013, as
/// in the public DustSimulation code) [kg m^-1 s^-1]; T_vis the viscoelastic time [s], nu the Poisson ratio.
double viscoelastic_damping_constant(double T_vis, double E_star, double nu);

/// Mass of a sphere of radius r and density rho [kg].
double sphere_mass(double r, double rho);
/// Volume of a sphere [m^3].
double sphere_volume(double r);

}  // namespace dustcake::contact
