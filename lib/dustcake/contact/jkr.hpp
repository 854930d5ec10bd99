#pragma once
// JKR normal contact (Johnson, Kendall & Roberts 1971) in the conventions of Dominik & Tielens 1997 and
// Paszun & Dominik 2008 ("PD08", equation numbers of the seed paper). SI units throughout.
// gamma is the surface energy per surface (work of adhesion w = 2 gamma). Overlap delta > 0 in compression
// (PD08 eq. 4.12). These free functions are the single source of the formulas: the closed-form tables and
// the N-body engine's normal sub-model call exactly these.
#include <limits>

namespace dustcake::contact {

/// Reduced radius R = (1/r1 + 1/r2)^-1 [m]. Pass r2 = +inf for a flat (then R = r1).
double reduced_radius(double r1, double r2);
/// Effective modulus 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 [Pa] (PD08 after eq. 4.5).
double effective_modulus(double E1, double nu1, double E2, double nu2);
/// Shear modulus G = E/(2(1+nu)) [Pa].
double shear_modulus(double E, double nu);
/// Effective tangential modulus 1/G* = (2-nu1)/G1 + (2-nu2)/G2 [Pa] (Wada et al. 2007).
double effective_shear_modulus(double E1, double nu1, double E2, double nu2);

/// Pull-off force Fc = 3 pi gamma R [N] (PD08 eq. 4.1).
double pull_off_force(double gamma, double R);
/// Zero-load contact radius a0 = (9 pi gamma R^2 / E*)^(1/3) [m] (PD08 eq. 4.5).
double equilibrium_contact_radius(double gamma, double R, double E_star);
/// Equilibrium overlap delta0 = a0^2/(3R) [m] (F = 0).
double equilibrium_overlap(double a0, double R);
/// Critical (rupture) overlap magnitude delta_c = a0^2 / (2 * 6^(1/3) R) [m]; the contact breaks at
/// delta = -delta_c, where d delta/da = 0 (x = 6^(-2/3)).
double critical_overlap(double a0, double R);
/// Normal stiffness at equilibrium k_n = (6/5) E* a0 = (6/5)(9 pi gamma R^2 E*^2)^(1/3) [N/m] (PD08 eq. 4.25).
double normal_stiffness(double a0, double E_star);

/// F(a) = 4 Fc [x^3 - x^(3/2)], x = a/a0 [N], positive repulsive (PD08 eq. 4.13).
double force_of_radius(double a, double a0, double Fc);
/// delta(a) = (a0^2/R) [x^2 - (2/3) x^(1/2)] [m] (PD08 eqs. 4.15, 4.20).
double overlap_of_radius(double a, double a0, double R);
/// d delta / d a [dimensionless].
double doverlap_dradius(double a, double a0, double R);
/// Contact radius on the stable branch (x >= 6^(-2/3)) for an overlap delta >= -delta_c [m].
/// Closed form (Ferrari's resolvent cubic) polished by Newton steps to machine precision.
/// Throws DomainError for delta < -delta_c (beyond rupture; no stable branch).
double radius_of_overlap(double delta, double a0, double R);
/// Same with Newton iterations only, from a starting guess a_guess (> 0); used as an independent check.
double radius_of_overlap_newton(double delta, double a0, double R, double a_guess);
/// sqrt(a) of radius_of_overlap (which returns its square): the closed form's own variable s = sqrt(a).
double root_radius_of_overlap(double delta, double a0, double R);
/// F(a) of force_of_radius in terms of s = sqrt(a): 4 Fc (t^2 - t) with t = x^(3/2) = s^3 / a0^(3/2)
/// (PD08 eq. 4.13), given inv_a0_32 = a0^(-3/2) [N]. No square root.
inline double force_of_root_radius(double s, double inv_a0_32, double Fc) {
  const double t = s * s * s * inv_a0_32;
  return 4.0 * Fc * (t * t - t);
}

/// Elastic energy stored along the JKR curve, U(a) = int F d delta, zero at a = 0 [J] (PD08 eq. 4.16):
/// U = 4 Fc (a0^2/R) [(2/5) x^5 - (2/3) x^(7/2) + (1/6) x^2].
double elastic_energy(double a, double a0, double R, double Fc);

/// Dimensionless x = a/a0 at the characteristic points.
inline constexpr double x_rupture() { return 0.30285343213869; }    ///< 6^(-2/3)
inline constexpr double x_snap_in() { return 0.7631428283688879; }    ///< (2/3)^(2/3): delta = 0 on the stable branch
inline constexpr double x_max_tension() { return 0.6299605249474366; }  ///< 4^(-1/3): F = -Fc

/// A pair's JKR scales, precomputed once (sphere-sphere or sphere-flat).
struct Jkr {
  double R = 0;        ///< reduced radius [m]
  double E_star = 0;   ///< effective modulus [Pa]
  double gamma = 0;    ///< surface energy per surface [J m^-2]
  double Fc = 0;       ///< pull-off force [N]
  double a0 = 0;       ///< zero-load contact radius [m]
  double delta0 = 0;   ///< equilibrium overlap [m]
  double delta_c = 0;  ///< rupture overlap magnitude [m]
  double k_n = 0;      ///< normal stiffness at equilibrium [N/m]

  static Jkr make(double gamma, double R, double E_star);

  double force(double delta) const;               ///< F(delta) on the stable branch [N]
  /// Tangent stiffness dF/d(delta) on the stable branch [N/m]: with x = a/a0, F = 4 Fc (x^3 - x^(3/2)) and
  /// delta = (a0^2/R)(x^2 - (2/3) x^(1/2)) (PD08 eq. 4.5, 4.7), k = 4 Fc (3x^2 - (3/2)x^(1/2)) / ((a0^2/R)(2x -
  /// (1/3)x^(-1/2))); k(delta0) = k_n = (6/5) E* a0 (eq. 4.25). Diverges at the rupture point x = 6^(-2/3).
  double stiffness(double delta) const;
  double contact_radius(double delta) const { return radius_of_overlap(delta, a0, R); }
  double energy(double delta) const;              ///< U(delta) [J]
  /// Energy to break a resting contact, U(x_rupture) - U(1) = 1.54259 Fc delta_c [J].
  double breaking_energy() const;
  /// Energy lost in one cycle formed at delta = 0 and broken at -delta_c: U(x_rupture) - U(x_snap_in)
  /// = 0.93550 Fc delta_c [J]; the undamped head-on sticking threshold.
  double cycle_energy() const;
  /// Loaded contact radius for a normal load F (PD08 eq. 4.6/4.8, Johnson's JKR with w = 2 gamma) [m].
  double loaded_contact_radius(double F) const;
  /// Contact pressure profile p(r) under a contact of radius a (PD08 eq. 4.4) [Pa]; r < a.
  double pressure(double r, double a) const;
};

/// The JKR curve of one pair in the variable s = sqrt(a), for repeated solves along a trajectory (the N-body
/// engine): delta(a) = (a0^2/R)[x^2 - (2/3) x^(1/2)] is f(s) = s^4 - p s - R delta = 0 with p = (2/3) a0^(3/2).
/// `root` solves it by Halley iterations from a nearby start (the contact's previous s), and falls back to the
/// closed form (root_radius_of_overlap) near the rupture point, where f'(s) -> 0, or when the start is far.
/// Both converge to the same root within a few ulp (tests/physics/test_jkr.cpp).
struct JkrCurve {
  double a0 = 0, R = 0, Fc = 0;
  double p = 0;          ///< (2/3) a0^(3/2) [m^(3/2)]
  double inv_a0_32 = 0;  ///< a0^(-3/2) [m^(-3/2)]
  double s_safe = 0;     ///< below this s (x < 0.4, f' < p/2) the closed form is used [m^(1/2)]
  static JkrCurve of(const Jkr& j);
  /// s = sqrt(a) on the stable branch for an overlap delta >= -delta_c, from a start s_start > 0 (e.g. the
  /// previous step's s); s_start <= 0: the closed form.
  double root(double delta, double s_start) const;
  /// F [N] at s (force_of_root_radius).
  double force(double s) const { return force_of(s); }
  /// One Halley step of root() (T: double, or a vector of doubles for the engine's vectorised kernels).
  template <class T>
  inline __attribute__((always_inline)) T halley_step(const T& s, const T& q) const {
    const T s2 = s * s;
    const T f = s2 * s2 - p * s - q;
    const T df = 4.0 * s2 * s - p;
    return f * df / (df * df - 6.0 * f * s2);
  }
  template <class T>
  inline __attribute__((always_inline)) T force_of(const T& s) const {
    const T t = s * s * s * inv_a0_32;
    return 4.0 * Fc * (t * t - t);
  }
  /// root()'s criteria: iterate while s >= s_safe; converged when |step| <= kConverged s.
  static constexpr double kConverged = 1e-6;
  static constexpr int kMaxSteps = 4;
};

/// Loaded contact radius a^3 = (3R/4E*)[F + 6 pi gamma R + sqrt((6 pi gamma R)^2 + 12 pi gamma R F)] [m]
/// (PD08 eq. 4.6/4.8). F >= -(3/2) pi gamma R.
double loaded_contact_radius(double F, double gamma, double R, double E_star);
/// Rupture at the load-controlled pull-off point (LAMMPS 29 Sep 2021 `pair_style granular jkr`): the contact
/// breaks at delta = -delta_p, delta_p = a_p^2/(3R) with a_p = a0 4^(-1/3) = a0 x_max_tension() (F = -Fc there),
/// instead of -delta_c. LAMMPS writes it as a_p = (9 pi gamma R^2/(4 E*))^(1/3), delta_p = a_p^2/R - 2 sqrt(pi gamma
/// a_p/E*), the JKR overlap at a_p; with pi gamma/E* = 4 a_p^3/(9 R^2) that is -a_p^2/(3R) [m] (magnitude).
double pulloff_overlap_load_controlled(const Jkr& jkr);
/// Energy to separate a resting contact that ruptures at -delta_p: U(a_p) - U(a0) along the JKR curve [J].
double breaking_energy_load_controlled(const Jkr& jkr);
/// Energy lost in one cycle formed at delta = 0 (x = (2/3)^(2/3)) and broken at -delta_p: U(a_p) - U(a_touch)
/// = 0.46201 Fc delta_c [J]; the undamped head-on sticking threshold of that rule.
double cycle_energy_load_controlled(const Jkr& jkr);

/// PD08 eq. 4.4: p(r) = (6Fc/pi a0^2)(a/a0)(1-r^2/a^2)^(1/2) - (2Fc/pi a0^2)(a/a0)^(-1/2)(1-r^2/a^2)^(-1/2) [Pa].
double contact_pressure(double r, double a, double a0, double Fc);

}  // namespace dustcake::contact
