#pragma once
// Critical sticking velocity: the published closed forms, energy criteria, and the PD08 plastic-asperity
// model (PD08 eqs. 4.7-4.10) with its single parameter eps = Y h and its calibration. SI units.
#include <string_view>

#include "dustcake/contact/jkr.hpp"

namespace dustcake::contact {

/// v_crit = 1.07 gamma^(5/6) / (E*^(1/3) R^(5/6) rho^(1/2)) [m/s] (Dominik & Tielens 1997; PD08 eq. 4.3).
/// The prefactor is dimensionless, so the form holds in any consistent unit system. R is the reduced radius.
double v_crit_dominik_tielens(double gamma, double E_star, double R, double rho);
/// Same scaling with the prefactor 3.86 of Chokshi, Tielens & Hollenbach 1993 [m/s].
double v_crit_chokshi(double gamma, double E_star, double R, double rho);
/// Energy criterion 1/2 mu v^2 = E  ->  v = sqrt(2 E / mu) [m/s].
double v_crit_energy(double E, double mu);

/// Prefactor of the Hertzian peak force of eq. 4.9, F = c E_kin^(3/5) R^(1/5) E*^(2/5).
enum class HertzPrefactor {
  hertz,         ///< c = (4/3)(15/8)^(3/5) = 1.944, Hertz theory with Johnson's E* (default; physically consistent)
  pd08_printed,  ///< c = 2.5^(3/5) = 1.733 as printed in PD08 eq. 4.9 (consistent with K = (4/3) E*)
};
std::string_view to_string(HertzPrefactor);
HertzPrefactor parse_hertz_prefactor(std::string_view);  ///< "hertz" | "pd08-printed"
double hertz_prefactor(HertzPrefactor);

/// JKR energy that the impact must overcome to bounce, matched to the contact rules.
enum class StickingEnergy {
  hysteresis_cycle,  ///< formed at delta = 0, broken at -delta_c: 0.93550 Fc delta_c (default)
  breaking,          ///< E_break = 1.54259 Fc delta_c (breaking a resting contact)
};
std::string_view to_string(StickingEnergy);
StickingEnergy parse_sticking_energy(std::string_view);  ///< "hysteresis-cycle" | "breaking"
double sticking_energy(const Jkr& jkr, StickingEnergy which);

/// Peak Hertzian force of an impact with kinetic energy E_kin (PD08 eq. 4.9, Tsai et al. 1990) [N].
double impact_peak_force(double E_kin, const Jkr& jkr, HertzPrefactor pref);
/// Maximum contact radius a_max of an impact: eq. 4.8 evaluated at the eq. 4.9 peak force [m].
double impact_max_contact_radius(double E_kin, const Jkr& jkr, HertzPrefactor pref);
/// Energy dissipated by plastic asperities: E_asp = Y V_asp = eps pi a_max^2 (PD08 eqs. 4.7, 4.10) [J].
/// E_kin is the relative kinetic energy at first contact.
double asperity_energy(double E_kin, double eps, const Jkr& jkr, HertzPrefactor pref);

/// Calibration: the eps for which an impact of relative speed v with reduced mass mu is just at the
/// sticking threshold, 1/2 mu v^2 - eps pi a_max(v)^2 = E_JKR. Linear in eps. [J m^-2]
/// Throws DomainError when the impact is below the JKR threshold already (eps would be negative).
double calibrate_asperity_epsilon(double v, double mu, const Jkr& jkr, StickingEnergy energy, HertzPrefactor pref);
/// Predicted critical velocity with asperities: root of 1/2 mu v^2 - E_asp(1/2 mu v^2) - E_JKR = 0
/// (GSL Brent solver; the left side is convex in E_kin with a negative value at 0, so the root is unique) [m/s].
double v_crit_asperity(double eps, double mu, const Jkr& jkr, StickingEnergy energy, HertzPrefactor pref);

}  // namespace dustcake::contact
