#include "dustcake/contact/sticking.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "dustcake/core/error.hpp"

namespace dustcake::contact {

using std::numbers::pi;

namespace {
double v_crit_form(double pref, double gamma, double E_star, double R, double rho) {
  return pref * std::pow(gamma, 5.0 / 6.0) / (std::cbrt(E_star) * std::pow(R, 5.0 / 6.0) * std::sqrt(rho));
}
}  // namespace

double v_crit_dominik_tielens(double gamma, double E_star, double R, double rho) {
  return v_crit_form(1.07, gamma, E_star, R, rho);
}
double v_crit_chokshi(double gamma, double E_star, double R, double rho) {
  return v_crit_form(3.86, gamma, E_star, R, rho);
}
double v_crit_energy(double E, double mu) { return std::sqrt(2.0 * E / mu); }

std::string_view to_string(HertzPrefactor p) { return p == HertzPrefactor::hertz ? "hertz" : "pd08-printed"; }
HertzPrefactor parse_hertz_prefactor(std::string_view s) {
  if (s == "hertz") return HertzPrefactor::hertz;
  if (s == "pd08-printed") return HertzPrefactor::pd08_printed;
  throw InputError("Hertz prefactor (eq. 4.9)", std::string(s), "hertz or pd08-printed");
}
double hertz_prefactor(HertzPrefactor p) {
  return p == HertzPrefactor::hertz ? 4.0 / 3.0 * std::pow(15.0 / 8.0, 0.6) : std::pow(2.5, 0.6);
}

std::string_view to_string(StickingEnergy e) {
  return e == StickingEnergy::hysteresis_cycle ? "hysteresis-cycle" : "breaking";
}
StickingEnergy parse_sticking_energy(std::string_view s) {
  if (s == "hysteresis-cycle") return StickingEnergy::hysteresis_cycle;
  if (s == "breaking") return StickingEnergy::breaking;
  throw InputError("sticking energy criterion", std::string(s), "hysteresis-cycle or breaking");
}
double sticking_energy(const Jkr& jkr, StickingEnergy which) {
  return which == StickingEnergy::hysteresis_cycle ? jkr.cycle_energy() : jkr.breaking_energy();
}

double impact_peak_force(double E_kin, const Jkr& jkr, HertzPrefactor pref) {
  return hertz_prefactor(pref) * std::pow(E_kin, 0.6) * std::pow(jkr.R, 0.2) * std::pow(jkr.E_star, 0.4);
}

double impact_max_contact_radius(double E_kin, const Jkr& jkr, HertzPrefactor pref) {
  return jkr.loaded_contact_radius(impact_peak_force(E_kin, jkr, pref));
}

double asperity_energy(double E_kin, double eps, const Jkr& jkr, HertzPrefactor pref) {
  if (eps == 0.0) return 0.0;
  const double a = impact_max_contact_radius(E_kin, jkr, pref);
  return eps * pi * a * a;
}

double calibrate_asperity_epsilon(double v, double mu, const Jkr& jkr, StickingEnergy energy, HertzPrefactor pref) {
  require_positive("calibration velocity", v, "m/s");
  require_positive("reduced mass", mu, "kg");
  const double E_kin = 0.5 * mu * v * v;
  const double E_jkr = sticking_energy(jkr, energy);
  if (E_kin <= E_jkr) {
    throw DomainError("asperity calibration: the kinetic energy at " + format_number(v) + " m/s (" +
                      format_number(E_kin) + " J) is below the JKR threshold (" + format_number(E_jkr) +
                      " J); no positive asperity parameter reproduces it");
  }
  const double a = impact_max_contact_radius(E_kin, jkr, pref);
  return (E_kin - E_jkr) / (pi * a * a);
}

namespace {
struct RootCtx {
  double eps, mu;
  const Jkr* jkr;
  double E_jkr;
  HertzPrefactor pref;
};
// Residual in units of the JKR energy, as a function of v.
double residual(double v, void* p) {
  const auto* c = static_cast<const RootCtx*>(p);
  const double E = 0.5 * c->mu * v * v;
  return (E - asperity_energy(E, c->eps, *c->jkr, c->pref) - c->E_jkr) / c->E_jkr;
}
}  // namespace

double v_crit_asperity(double eps, double mu, const Jkr& jkr, StickingEnergy energy, HertzPrefactor pref) {
  require_in_range("asperity_epsilon", eps, 0.0, 1e4, "J m^-2", true, false);
  RootCtx ctx{eps, mu, &jkr, sticking_energy(jkr, energy), pref};
  const double v_lo = v_crit_energy(ctx.E_jkr, mu);  // residual <= 0 here (asperities only add dissipation)
  if (eps == 0.0) return v_lo;
  double v_hi = 2.0 * v_lo;
  int grow = 0;
  while (residual(v_hi, &ctx) <= 0.0) {
    v_hi *= 2.0;
    if (++grow > 200) throw DomainError("v_crit_asperity: no sign change found for the sticking threshold");
  }
  gsl_function F{&residual, &ctx};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_set_error_handler_off();
  gsl_root_fsolver_set(s, &F, v_lo, v_hi);
  double root = v_lo;
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; ++it) {
    gsl_root_fsolver_iterate(s);
    root = gsl_root_fsolver_root(s);
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0.0, 1e-13);
  }
  gsl_root_fsolver_free(s);
  if (status != GSL_SUCCESS) throw DomainError("v_crit_asperity: root finder did not converge");
  return root;
}

}  // namespace dustcake::contact
