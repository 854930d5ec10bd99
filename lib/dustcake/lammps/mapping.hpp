#pragma once
// Mapping of a dustcake contact pair (Dominik & Tielens 1997 / Wada et al. 2007 / PD08, as computed by
// contact::pair_properties) onto LAMMPS `pair_style granular` coefficients of the version dustcake targets:
// LAMMPS 29 Sep 2021 - Update 2 (the Debian `lmp`). Every number is taken from contact::PairProperties or a
// contact:: function; this file only re-expresses them in LAMMPS's parametrisation (see docs/lammps.md,
// "Mapping"). SI units throughout (LAMMPS `units si`).
//
//   jkr E eta_n0 nu gamma        E passed as 2 (1 - nu^2) E*  so that LAMMPS's E* = E/(2(1-nu^2)) equals ours;
//                                on walls 2 (1 - nu) E*, since fix wall/gran forms E* = E/(2(1-nu)) (measured)
//   damping velocity             F = -eta_n0 v_n, eta_n0 = c = mu ln20 / (100 T)      (PD08 eq. 4.11)
//   tangential linear_history    k_t = k_s = 8 G* a0,  x_gamma_t = 0,  mu_s = k_s xi_s,crit / (2 Fc)
//   rolling sds                  k_roll = k_r = 12 pi gamma, gamma_roll = 0, mu_roll = k_r xi_crit / (2 Fc)
//   twisting sds                 k_twist = k_t(Wada), gamma_twist = 0, mu_twist = k_twist phi_crit / (2 Fc)
// LAMMPS caps all three tangential springs at mu * |F_ne + 2 Fc| (load dependent); the mu above make the
// caps equal to Wada's k xi_crit at zero load (F_ne = 0) only, hence "approximate".
#include <string>
#include <string_view>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/material.hpp"

namespace dustcake::lammps {

/// How faithfully one dustcake parameter is carried over.
enum class MapStatus { exact, approximate, not_mappable };
std::string_view to_string(MapStatus);

/// Damping of the exported deck.
enum class Damping {
  pd08,          ///< PD08 weak damping F = -c v_n: `damping velocity`, eta_n0 = c (default; exact)
  none,          ///< eta_n0 = 0 (undamped; for probes)
  viscoelastic,  ///< Krijt et al. 2013, `damping viscoelastic`, eta_n0 = 2 T_vis E*/(nu^2 m_eff)
};
std::string_view to_string(Damping);
Damping parse_damping(std::string_view);  ///< "pd08" | "none" | "viscoelastic"

/// LAMMPS twisting model.
enum class Twisting {
  sds,       ///< `twisting sds k mu`: Wada's k_t exactly, cap approximate (default)
  marshall,  ///< `twisting marshall`: k = 0.5 k_t a^2 from the sliding spring (4 G* a0^3 at zero load)
  none,      ///< no twisting resistance
};
std::string_view to_string(Twisting);
Twisting parse_twisting(std::string_view);  ///< "sds" | "marshall" | "none"

struct MappingOptions {
  contact::PairOptions pair;          ///< dustcake conventions (twisting modulus, rolling xi_crit, ...)
  Damping damping = Damping::pd08;
  double damping_decay = 0.95;        ///< PD08 eq. 4.11: energy fraction gone ...
  double damping_periods = 100.0;     ///< ... after this many periods
  Twisting twisting = Twisting::sds;
};

/// One row of the mapping report.
struct MappedParameter {
  std::string quantity;   ///< dustcake quantity, e.g. "k_s = 8 G* a0"
  std::string lammps;     ///< LAMMPS input it becomes, e.g. "tangential linear_history k_t"
  double value = 0;       ///< the value written (NaN when not mappable)
  std::string unit;       ///< SI unit of `value`
  MapStatus status = MapStatus::exact;
  std::string note;       ///< why approximate / not mappable, or how it is derived
};

/// The `pair_style granular` coefficients of one type pair (or of a wall: sphere-flat).
struct GranularCoefficients {
  contact::PairProperties pair;  ///< the dustcake pair these came from
  double E = 0;            ///< Young's modulus passed to `jkr` [Pa] (= 2 (1 - nu^2) E*; wall: 2 (1 - nu) E*)
  double nu = 0;           ///< Poisson ratio passed to `jkr` [1]
  double gamma = 0;        ///< surface energy per surface [J m^-2]
  Damping damping = Damping::pd08;
  double eta_n0 = 0;       ///< normal damping coefficient [kg/s] (pd08) or [1/s] (viscoelastic: per a m_eff)
  double k_t = 0;          ///< tangential linear_history stiffness [N/m]
  double x_gamma_t = 0;    ///< tangential damping ratio (0: PD08 damps only the normal motion; trap 7)
  double mu_s = 0;         ///< sliding Coulomb coefficient [1]
  double k_roll = 0;       ///< rolling sds stiffness [N/m]
  double gamma_roll = 0;   ///< rolling damping [kg/s]
  double mu_roll = 0;      ///< rolling Coulomb coefficient [1]
  Twisting twisting = Twisting::sds;
  double k_twist = 0;      ///< twisting sds stiffness [N m / rad]
  double gamma_twist = 0;  ///< twisting damping [N m s]
  double mu_twist = 0;     ///< twisting Coulomb coefficient [m] (M_crit = mu_twist |F_ne + 2 Fc|)
  /// LAMMPS's pull-off (rupture) distance beyond touching, delta_p = a_p^2/(3R), a_p = (9 pi gamma R^2/(4 E*))^(1/3)
  double delta_pulloff = 0;  ///< [m]
  double E_break_lammps = 0; ///< energy to separate a resting contact when rupture is at delta_p [J]
  std::vector<MappedParameter> table;  ///< per-parameter mapping status
  std::vector<std::string> warnings;   ///< what cannot be carried over

  /// Arguments after "pair_coeff I J" (or after "granular" in fix wall/gran), full precision:
  /// "jkr E eta nu gamma damping velocity tangential linear_history k_t 0 mu_s rolling sds ... twisting ...".
  std::string coefficient_args() const;
};

/// Maps a sphere-sphere pair (r2 finite) or a grain on a flat wall of material m2 (r2 = +inf).
/// Throws InputError for an invalid option (e.g. viscoelastic damping without T_vis).
GranularCoefficients map_pair(const Material& m1, double r1, const Material& m2, double r2,
                              const MappingOptions& opt = {});

/// The mapping report as comment lines ("# ...") for a deck header.
std::string mapping_comment(const GranularCoefficients& c, const std::string& title);

}  // namespace dustcake::lammps
