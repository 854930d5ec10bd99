#include "dustcake/contact/jkr.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dustcake/core/error.hpp"

namespace dustcake::contact {

using std::numbers::pi;

double reduced_radius(double r1, double r2) {
  if (std::isinf(r2)) return r1;
  if (std::isinf(r1)) return r2;
  return r1 * r2 / (r1 + r2);
}

double effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

double shear_modulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

double effective_shear_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((2.0 - nu1) / shear_modulus(E1, nu1) + (2.0 - nu2) / shear_modulus(E2, nu2));
}

double pull_off_force(double gamma, double R) { return 3.0 * pi * gamma * R; }

double equilibrium_contact_radius(double gamma, double R, double E_star) {
  return std::cbrt(9.0 * pi * gamma * R * R / E_star);
}

double equilibrium_overlap(double a0, double R) { return a0 * a0 / (3.0 * R); }

double critical_overlap(double a0, double R) { return a0 * a0 / (2.0 * std::cbrt(6.0) * R); }

double normal_stiffness(double a0, double E_star) { return 1.2 * E_star * a0; }

double force_of_radius(double a, double a0, double Fc) {
  const double x = a / a0;
  return 4.0 * Fc * (x * x * x - x * std::sqrt(x));
}

double overlap_of_radius(double a, double a0, double R) {
  const double x = a / a0;
  return a0 * a0 / R * (x * x - (2.0 / 3.0) * std::sqrt(x));
}

double doverlap_dradius(double a, double a0, double R) {
  const double x = a / a0;
  return a0 / R * (2.0 * x - 1.0 / (3.0 * std::sqrt(x)));
}

namespace {

// Largest real root of y^3 + q y - r = 0 with r > 0 (the resolvent cubic of s^4 - p s - q = 0).
double largest_cubic_root(double q, double r) {
  const double D = 0.25 * r * r + q * q * q / 27.0;
  double y;
  if (D >= 0.0) {
    const double sd = std::sqrt(D);
    y = std::cbrt(0.5 * r + sd) + std::cbrt(0.5 * r - sd);
  } else {
    // Three real roots (q < 0): trigonometric form, k = 0 gives the largest.
    const double m = std::sqrt(-q / 3.0);
    double c = (-1.5 * r / q) / m;  // = (3 q'/(2 p)) sqrt(-3/p) with p = q, q' = -r
    c = std::clamp(c, -1.0, 1.0);
    y = 2.0 * m * std::cos(std::acos(c) / 3.0);
  }
  // One Newton step on the cubic removes Cardano's cancellation error.
  const double f = y * y * y + q * y - r, df = 3.0 * y * y + q;
  if (df > 0.0) y -= f / df;
  return y;
}

}  // namespace

double radius_of_overlap(double delta, double a0, double R) {
  const double s = root_radius_of_overlap(delta, a0, R);
  return s * s;
}

double root_radius_of_overlap(double delta, double a0, double R) {
  const double dc = critical_overlap(a0, R);
  const double s_rupt = std::sqrt(a0 * x_rupture());
  if (delta < -dc) {
    // Round-off right at the rupture point is tolerated; anything beyond is outside the stable branch.
    if (delta >= -dc * (1.0 + 1e-9)) return std::sqrt(a0 * x_rupture());
    throw DomainError("JKR radius_of_overlap: overlap " + format_number(delta) + " m is beyond rupture (-delta_c = " +
                      format_number(-dc) + " m)");
  }
  // s = sqrt(a) solves s^4 - p s - q = 0 with p = (2/3) a0^(3/2), q = R delta.
  const double p = (2.0 / 3.0) * a0 * std::sqrt(a0);
  const double q = R * delta;
  const double y = largest_cubic_root(q, p * p / 8.0);
  const double sy = std::sqrt(2.0 * y);
  // Inner root clamped at 0: it vanishes at the rupture point (double root).
  const double inner = std::max(0.0, 2.0 * p / sy - 2.0 * y);
  double s = 0.5 * (sy + std::sqrt(inner));
  if (!(s >= s_rupt)) s = s_rupt;
  // Newton polish on f(s) = s^4 - p s - q. f is convex and increasing on the stable branch (s >= s_rupt),
  // so a step from above converges monotonically; near the double root f' -> 0 and we stop instead.
  for (int it = 0; it < 4; ++it) {
    const double f = s * s * s * s - p * s - q;
    const double df = 4.0 * s * s * s - p;
    if (df <= 1e-8 * p) break;  // at the rupture point: the closed form is already exact there
    const double step = f / df;
    const double s_new = s - step;
    if (!(s_new >= s_rupt)) break;
    s = s_new;
    if (std::abs(step) <= 4e-16 * s) break;
  }
  return s;
}

JkrCurve JkrCurve::of(const Jkr& j) {
  JkrCurve c;
  c.a0 = j.a0;
  c.R = j.R;
  c.Fc = j.Fc;
  const double a0_32 = j.a0 * std::sqrt(j.a0);
  c.p = (2.0 / 3.0) * a0_32;
  c.inv_a0_32 = 1.0 / a0_32;
  // f'(s) = 4 s^3 - p >= p/2 for s^3 >= (3/8) p = a0^(3/2)/4, i.e. x >= 4^(-2/3) = 0.397.
  c.s_safe = std::sqrt(j.a0 * std::pow(0.25, 2.0 / 3.0));
  return c;
}

double JkrCurve::root(double delta, double s) const {
  // Halley's method on f(s) = s^4 - p s - q (cubic convergence): s -= f f' / (f'^2 - f f''/2). Near the
  // equilibrium the relative error after a step is ~2 e^3 (e the error before it; at most ~17 e^3 above
  // s_safe), so a step below 1e-6 s leaves an error below 2e-17 s: then s is converged to round-off. A step
  // from one time step to the next starts within ~1e-2 and needs two iterations.
  if (s >= s_safe) {
    const double q = R * delta;
    for (int it = 0; it < kMaxSteps; ++it) {
      const double step = halley_step(s, q);
      s -= step;
      if (!(s >= s_safe)) break;  // left the well-conditioned part (or NaN): closed form
      if (std::abs(step) <= kConverged * s) return s;
    }
  }
  return root_radius_of_overlap(delta, a0, R);
}

double radius_of_overlap_newton(double delta, double a0, double R, double a_guess) {
  const double dc = critical_overlap(a0, R);
  if (delta < -dc * (1.0 + 1e-9)) {
    throw DomainError("JKR radius_of_overlap_newton: overlap beyond rupture");
  }
  const double p = (2.0 / 3.0) * a0 * std::sqrt(a0);
  const double q = R * delta;
  const double s_rupt = std::sqrt(a0 * x_rupture());
  double s = std::max(std::sqrt(a_guess), s_rupt);
  // Start from above the root so that the convex iteration converges monotonically.
  while (s * s * s * s - p * s - q < 0.0) s *= 1.5;
  for (int it = 0; it < 200; ++it) {
    const double f = s * s * s * s - p * s - q;
    const double df = 4.0 * s * s * s - p;
    if (df <= 0.0) break;
    const double step = f / df;
    s -= step;
    if (s < s_rupt) {
      s = s_rupt;
      break;
    }
    if (std::abs(step) <= 1e-16 * s) break;
  }
  return s * s;
}

double elastic_energy(double a, double a0, double R, double Fc) {
  const double x = a / a0;
  const double x2 = x * x;
  return 4.0 * Fc * a0 * a0 / R * (0.4 * x2 * x2 * x - (2.0 / 3.0) * x2 * x * std::sqrt(x) + x2 / 6.0);
}

Jkr Jkr::make(double gamma, double R, double E_star) {
  require_positive("surface energy", gamma, "J m^-2");
  require_positive("reduced radius", R, "m");
  require_positive("effective modulus", E_star, "Pa");
  Jkr j;
  j.R = R;
  j.E_star = E_star;
  j.gamma = gamma;
  j.Fc = pull_off_force(gamma, R);
  j.a0 = equilibrium_contact_radius(gamma, R, E_star);
  j.delta0 = equilibrium_overlap(j.a0, R);
  j.delta_c = critical_overlap(j.a0, R);
  j.k_n = normal_stiffness(j.a0, E_star);
  return j;
}

double Jkr::force(double delta) const { return force_of_radius(contact_radius(delta), a0, Fc); }

double Jkr::stiffness(double delta) const {
  const double x = contact_radius(delta) / a0;
  const double rx = std::sqrt(x);
  const double dF = 4.0 * Fc * (3.0 * x * x - 1.5 * rx);
  const double dd = (a0 * a0 / R) * (2.0 * x - 1.0 / (3.0 * rx));
  return dF / dd;
}

double Jkr::energy(double delta) const { return elastic_energy(contact_radius(delta), a0, R, Fc); }

double Jkr::breaking_energy() const {
  return elastic_energy(a0 * x_rupture(), a0, R, Fc) - elastic_energy(a0, a0, R, Fc);
}

double Jkr::cycle_energy() const {
  return elastic_energy(a0 * x_rupture(), a0, R, Fc) - elastic_energy(a0 * x_snap_in(), a0, R, Fc);
}

double pulloff_overlap_load_controlled(const Jkr& j) {
  return -overlap_of_radius(j.a0 * x_max_tension(), j.a0, j.R);
}

double breaking_energy_load_controlled(const Jkr& j) {
  return elastic_energy(j.a0 * x_max_tension(), j.a0, j.R, j.Fc) - elastic_energy(j.a0, j.a0, j.R, j.Fc);
}

double cycle_energy_load_controlled(const Jkr& j) {
  return elastic_energy(j.a0 * x_max_tension(), j.a0, j.R, j.Fc) - elastic_energy(j.a0 * x_snap_in(), j.a0, j.R, j.Fc);
}

double loaded_contact_radius(double F, double gamma, double R, double E_star) {
  const double w = 6.0 * pi * gamma * R;  // 3 pi (2 gamma) R
  const double disc = w * w + 2.0 * w * F;  // (6 pi gamma R)^2 + 12 pi gamma R F
  if (disc < 0.0) {
    throw DomainError("JKR loaded_contact_radius: load " + format_number(F) + " N is below the pull-off force -" +
                      format_number(pull_off_force(gamma, R)) + " N");
  }
  return std::cbrt(3.0 * R / (4.0 * E_star) * (F + w + std::sqrt(disc)));
}

double Jkr::loaded_contact_radius(double F) const { return contact::loaded_contact_radius(F, gamma, R, E_star); }

double contact_pressure(double r, double a, double a0, double Fc) {
  const double u = 1.0 - (r * r) / (a * a);
  if (!(u > 0.0)) throw DomainError("contact_pressure: r must lie inside the contact (r < a)");
  const double s = std::sqrt(u);
  const double x = a / a0;
  return (6.0 * Fc / (pi * a0 * a0)) * x * s - (2.0 * Fc / (pi * a0 * a0)) / std::sqrt(x) / s;
}

double Jkr::pressure(double r, double a) const { return contact_pressure(r, a, a0, Fc); }

}  // namespace dustcake::contact
