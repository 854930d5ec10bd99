#pragma once
// Everything the closed-form layer knows about one contact pair (two grains, or a grain on a flat),
// computed once from the materials, radii and convention options. The engine's contact sub-models
// precompute from this same struct, so "JKR in the table" and "JKR in the simulation" cannot drift.
#include <limits>
#include <string>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/tangential.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/material.hpp"

namespace dustcake::contact {

/// Conventions where the literature disagrees (see docs/physics.md, "Conventions").
struct PairOptions {
  TwistingModulus twisting_modulus = TwistingModulus::half_shear;  //!< G/2 (default) or G*
  RollingCritical rolling_critical = RollingCritical::material;    //!< xi_crit from material or a0/12
  HertzPrefactor hertz_prefactor = HertzPrefactor::hertz;          //!< eq. 4.9 prefactor
  StickingEnergy sticking_energy = StickingEnergy::hysteresis_cycle;  //!< JKR energy in the v_crit criteria
  bool operator==(const PairOptions&) const = default;
};

enum class Geometry { sphere_sphere, sphere_flat };
std::string_view to_string(Geometry);
Geometry parse_geometry(std::string_view);  ///< "sphere-sphere" | "sphere-flat"

struct PairProperties {
  Jkr jkr;                 ///< normal scales (R, E*, gamma, Fc, a0, delta0, delta_c, k_n)
  double mu = 0;           ///< reduced mass [kg] (m/2 for equal spheres, m on an immovable flat)
  double nu = 0;           ///< Poisson ratio entering xi_s,crit (mean of the two) [1]
  double G_star = 0;       ///< effective tangential modulus [Pa]
  double G_twist = 0;      ///< twisting modulus per option [Pa]
  double k_r = 0;          ///< rolling stiffness 4 Fc / R, times the material multiplier [N/m]
  double k_s = 0;          ///< sliding stiffness 8 G* a0, times multiplier [N/m]
  double k_t = 0;          ///< twisting stiffness (16/3) G_t a0^3, times multiplier [N m]
  double xi_roll = 0;      ///< critical rolling displacement [m]
  double xi_slide = 0;     ///< critical sliding displacement (2 - nu) a0 / (16 pi) [m]
  double phi_twist = 0;    ///< critical twisting angle 1/(16 pi) [rad]
  double E_roll = 0;       ///< energy to roll over pi/2, 6 pi^2 gamma R xi_crit [J]
  double E_break = 0;      ///< breaking energy of a resting contact [J]
  double E_cycle = 0;      ///< energy lost in a touch -> rupture cycle [J]
  double asperity_epsilon = 0;  ///< eps of the pair (mean of the two materials) [J m^-2]
  double period = 0;       ///< normal vibration period 2 pi sqrt(mu/k_n) [s]
  double t_c = 0;          ///< characteristic time sqrt(m delta_c / Fc) with the monomer mass m [s]
  double viscoelastic_time = 0;  ///< T_vis of the pair (mean of the two materials) [s]
  PairOptions options;
};

/// Pair of two spheres (materials m1, m2; radii r1, r2), or a sphere on a flat of material m2 (r2 = +inf).
/// Unlike surfaces use gamma = sqrt(gamma1 gamma2) (Berthelot-type combination; documented in physics.md).
PairProperties pair_properties(const Material& m1, double r1, const Material& m2, double r2,
                               const PairOptions& opt = {});
/// Convenience: equal spheres or sphere-on-flat of one material and radius r0.
PairProperties pair_properties(const Material& m, double r0, Geometry g, const PairOptions& opt = {});

/// The Coulomb coefficients of load-dependent caps mu |F_ne + 2 Fc| (LAMMPS 29 Sep 2021 `pair_style granular`)
/// that equal Wada's load-independent limits k x_crit at zero load (F_ne = 0): mu_s = k_s xi_s,crit/(2 Fc),
/// mu_roll = k_r xi_crit/(2 Fc), mu_twist = k_t phi_crit/(2 Fc) [m]. The LAMMPS mapping and the engine's
/// LAMMPS-equivalent sub-models both take them from here.
struct CoulombCoefficients {
  double mu_s = 0, mu_roll = 0, mu_twist = 0;  ///< [1], [1], [m]
};
CoulombCoefficients coulomb_coefficients(const PairProperties& p);

}  // namespace dustcake::contact
