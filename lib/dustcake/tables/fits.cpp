#include "dustcake/tables/fits.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "dustcake/core/error.hpp"

namespace dustcake::tables {

namespace sirono {
double branch(const StrengthParams& p, double phi) {
  // ((phimax - phi0)/(phimax - phi) - 1)^(delta ln10), written as miluphcuda writes it.
  const double base = (p.phimax - p.phi0) / (p.phimax - phi) - 1.0;
  if (!(base >= 0)) return std::numeric_limits<double>::quiet_NaN();
  return p.alpha * p.pm * std::pow(base, p.delta * ln10_literal);
}
double miluphcuda_strength(const StrengthParams& p, double phi) {
  if (phi <= phi_plateau) return p.alpha * plateau_pa;
  if (phi < phi_cut) return p.alpha * p.pm * std::pow((p.phimax - p.phi0) / (p.phimax - phi) - 1.0, p.delta * ln10_literal);
  return DBL_MAX;
}
double jump_at_plateau(const StrengthParams& p) {
  return branch(p, phi_plateau) - p.alpha * plateau_pa;
}
double miluphcuda_tensile(double phi) { return std::pow(10.0, tensile_c1 + tensile_c2 * phi); }
}  // namespace sirono

namespace palpha {
namespace {
/// The crush curve's formula without the elastic branch (any p < p_s; X, Y > 1 below p_e): smooth in every
/// parameter, for derivatives at a fixed pressure.
double alpha_formula(const CrushCurve& c, double p) {
  if (p >= c.p_s) return 1.0;
  const double Y = (c.p_s - p) / (c.p_s - c.p_e);
  if (c.style == 0) return 1.0 + (c.alpha_0 - 1.0) * Y * Y;
  const double F = (c.alpha_0 - 1.0) / (c.alpha_e - 1.0);
  const double first = p < c.p_t ? (c.alpha_e - c.alpha_t) * std::pow((c.p_t - p) / (c.p_t - c.p_e), c.n1) : 0.0;
  return 1.0 + F * (first + (c.alpha_t - 1.0) * std::pow(Y, c.n2));
}
double dalpha_dp_formula(const CrushCurve& c, double p) {
  if (p >= c.p_s) return 0.0;
  if (c.style == 0) return -2.0 * (c.alpha_0 - 1.0) * (c.p_s - p) / ((c.p_s - c.p_e) * (c.p_s - c.p_e));
  // As ratios X^(n-1)/(p_t - p_e): miluphcuda's pow(p_t - p, n1 - 1)/pow(p_t - p_e, n1) is the same number where
  // both powers are finite (miluphcuda_pow_safe).
  const double F = (c.alpha_0 - 1.0) / (c.alpha_e - 1.0);
  double d = -F * (c.alpha_t - 1.0) * c.n2 * std::pow((c.p_s - p) / (c.p_s - c.p_e), c.n2 - 1.0) / (c.p_s - c.p_e);
  if (p < c.p_t)
    d -= F * (c.alpha_e - c.alpha_t) * c.n1 * std::pow((c.p_t - p) / (c.p_t - c.p_e), c.n1 - 1.0) / (c.p_t - c.p_e);
  return d;
}
}  // namespace

bool miluphcuda_pow_safe(const CrushCurve& c) {
  if (c.style == 0) return true;
  // ln(DBL_MAX) = 709.78 (and the smallest normal's -708.4): the powers are finite below 708 either way.
  return c.n1 * std::fabs(std::log(c.p_t - c.p_e)) < 708.0 && c.n2 * std::fabs(std::log(c.p_s - c.p_e)) < 708.0;
}

double alpha(const CrushCurve& c, double p) {
  if (p <= c.p_e) return c.alpha_0;
  return alpha_formula(c, p);
}
double dalpha_dp(const CrushCurve& c, double p) {
  if (p <= c.p_e) return 0.0;  // dalphadp_elastic = 0 (pressure.cu)
  return dalpha_dp_formula(c, p);
}
double pressure(const CrushCurve& c, double a) {
  if (a >= c.alpha_0) return c.p_e;
  if (a <= 1.0) return c.p_s;
  // alpha falls monotonically from alpha_0 at p_e to 1 at p_s: bisection in ln p until the interval stops shrinking.
  double lo = std::log(c.p_e), hi = std::log(c.p_s);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    if (alpha_formula(c, std::exp(mid)) > a) lo = mid;
    else hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}
}  // namespace palpha

namespace {

/// Generic log-space least squares: residual_i = w_i (model(u, x_i) - ln q_i), Jacobian supplied.
struct Problem {
  const std::vector<double>* x;
  const std::vector<double>* lnq;
  std::vector<double> w;
  std::function<double(const double* u, double x, double* grad)> model;  // returns ln q; fills d/du
  size_t p;
};

int f_cb(const gsl_vector* u, void* data, gsl_vector* f) {
  auto* P = static_cast<Problem*>(data);
  std::vector<double> g(P->p);
  for (size_t i = 0; i < P->x->size(); ++i) {
    const double m = P->model(u->data, (*P->x)[i], g.data());
    if (!std::isfinite(m)) return GSL_EDOM;
    gsl_vector_set(f, i, P->w[i] * (m - (*P->lnq)[i]));
  }
  return GSL_SUCCESS;
}
int df_cb(const gsl_vector* u, void* data, gsl_matrix* J) {
  auto* P = static_cast<Problem*>(data);
  std::vector<double> g(P->p);
  for (size_t i = 0; i < P->x->size(); ++i) {
    P->model(u->data, (*P->x)[i], g.data());
    for (size_t k = 0; k < P->p; ++k) gsl_matrix_set(J, i, k, P->w[i] * g[k]);
  }
  return GSL_SUCCESS;
}

struct Solution {
  std::vector<double> u, cov_u;  // cov_u p x p
  double chi2 = 0;
  int iterations = 0;
};

Solution solve(Problem& P, std::vector<double> u0, int max_iter, bool scale_cov) {
  const size_t n = P.x->size(), p = P.p;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = f_cb;
  fdf.df = df_cb;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &P;
  gsl_vector_view x0 = gsl_vector_view_array(u0.data(), p);
  Solution s;
  int info = 0;
  int status = gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
  if (status == GSL_SUCCESS) status = gsl_multifit_nlinear_driver(static_cast<size_t>(max_iter), 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  if (status != GSL_SUCCESS && status != GSL_EMAXITER) {
    gsl_multifit_nlinear_free(w);
    gsl_set_error_handler(old);
    throw DomainError(std::string("least-squares fit failed: ") + gsl_strerror(status));
  }
  const gsl_vector* u = gsl_multifit_nlinear_position(w);
  s.u.assign(u->data, u->data + p);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  gsl_blas_ddot(f, f, &s.chi2);
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
  const double scale = scale_cov && n > p ? s.chi2 / static_cast<double>(n - p) : 1.0;
  s.cov_u.resize(p * p);
  for (size_t i = 0; i < p; ++i)
    for (size_t j = 0; j < p; ++j) s.cov_u[i * p + j] = gsl_matrix_get(cov, i, j) * scale;
  s.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  gsl_set_error_handler(old);
  return s;
}

void check_samples(const std::vector<double>& x, const std::vector<double>& q, size_t min_n, const std::string& what,
                   const FitOptions& opt) {
  if (x.size() != q.size()) throw InputError(what + " sample sizes", std::to_string(q.size()), std::to_string(x.size()) + " (as many values as phi)");
  if (x.size() < min_n) throw InputError(what + " samples", std::to_string(x.size()), ">= " + std::to_string(min_n));
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(std::isfinite(x[i]) && x[i] > 0)) throw InputError(what + " x[" + std::to_string(i) + "]", format_number(x[i]), "> 0 and finite");
    if (!(std::isfinite(q[i]) && q[i] > 0)) throw InputError(what + " value[" + std::to_string(i) + "]", format_number(q[i]), "> 0 and finite (log-space fit)");
  }
  if (!opt.sigma_ln.empty()) {
    if (opt.sigma_ln.size() != x.size()) throw InputError(what + " sigma_ln size", std::to_string(opt.sigma_ln.size()), std::to_string(x.size()));
    for (double s : opt.sigma_ln)
      if (!(s > 0 && std::isfinite(s))) throw InputError(what + " sigma_ln", format_number(s), "> 0 and finite");
  }
}

std::optional<double> extra_number_of(const FitRecord& f, const std::string& key) {
  for (const auto& [k, v] : f.extra_numbers)
    if (k == key) return v;
  return std::nullopt;
}

std::vector<double> weights(size_t n, const FitOptions& opt) {
  std::vector<double> w(n, 1.0);
  for (size_t i = 0; i < opt.sigma_ln.size(); ++i) w[i] = 1.0 / opt.sigma_ln[i];
  return w;
}

}  // namespace

FitRecord fit_sirono_strength(const std::vector<double>& phi_in, const std::vector<double>& sig_in, const FitOptions& opt_in) {
  check_samples(phi_in, sig_in, 5, "Sirono fit", opt_in);
  FitOptions opt = opt_in;
  std::vector<double> phi = phi_in, sig = sig_in;
  const bool plateau = opt.plateau_continuous;
  if (plateau) {
    // Only the samples where miluphcuda evaluates the branch (phi > 0.125) are fitted.
    std::vector<double> p2, s2, w2;
    for (size_t i = 0; i < phi.size(); ++i)
      if (phi[i] > sirono::phi_plateau) {
        p2.push_back(phi[i]);
        s2.push_back(sig[i]);
        if (!opt.sigma_ln.empty()) w2.push_back(opt.sigma_ln[i]);
      }
    if (p2.size() < 5)
      throw InputError("Sirono fit (plateau-continuous) samples above phi = 0.125", std::to_string(p2.size()), ">= 5");
    phi = p2;
    sig = s2;
    opt.sigma_ln = w2;
    if (!(opt.phi0_max < sirono::phi_plateau)) opt.phi0_max = sirono::phi_plateau;
  }
  for (size_t i = 0; i < phi.size(); ++i)
    if (!(phi[i] < 1)) throw InputError("Sirono fit phi[" + std::to_string(i) + "]", format_number(phi[i]), "< 1");
  const double dmin = *std::min_element(phi.begin(), phi.end()), dmax = *std::max_element(phi.begin(), phi.end());
  if (!(dmax > dmin)) throw InputError("Sirono fit phi range", format_number(dmin), "at least two distinct phi");
  // Bounds kept by construction: phi0 = pmin - e^a < pmin, pmax < phimax = pmax + (1 - pmax) s(b) < 1 with the
  // logistic s(b) = 1/(1 + e^-b): a filling factor cannot exceed 1, and miluphcuda's emitter needs phimax < 1 (an
  // unbounded phimax ran off to 1.4-1.9 on curves that do not yet diverge, docs/tables.md).
  const double pmin = std::isnan(opt.phi0_max) ? dmin : std::min(dmin, opt.phi0_max);
  const double pmax = std::isnan(opt.phimax_min) ? dmax : std::max(dmax, opt.phimax_min);
  if (!(pmax < 1)) throw InputError("Sirono fit phimax_min", format_number(pmax), "< 1");
  std::vector<double> lnq(sig.size());
  for (size_t i = 0; i < sig.size(); ++i) lnq[i] = std::log(sig[i]);
  // u = (ln pm, a, b, c): phi0 = pmin - e^a, phimax = pmax + (1 - pmax) s(b), delta = e^c.
  // ln Sigma = ln pm + delta K [ln(phi - phi0) - ln(phimax - phi)], K = 2.302585 (porosity.cu).
  // Plateau-continuous: u = (a, b, c) and ln pm = ln(plateau) - delta K [ln(0.125 - phi0) - ln(phimax - 0.125)].
  const double K = sirono::ln10_literal, xp = sirono::phi_plateau, lnplat = std::log(sirono::plateau_pa);
  Problem P;
  P.x = &phi;
  P.lnq = &lnq;
  P.w = weights(phi.size(), opt);
  P.p = plateau ? 3 : 4;
  if (!plateau) {
    P.model = [=](const double* u, double x, double* g) {
      const double ea = std::exp(u[1]), sb = 1.0 / (1.0 + std::exp(-u[2])), dK = std::exp(u[3]) * K;
      const double phi0 = pmin - ea, phimax = pmax + (1.0 - pmax) * sb;
      const double L = std::log(x - phi0) - std::log(phimax - x);
      g[0] = 1.0;
      g[1] = dK * ea / (x - phi0);
      g[2] = -dK * (1.0 - pmax) * sb * (1.0 - sb) / (phimax - x);
      g[3] = dK * L;
      return u[0] + dK * L;
    };
  } else {
    P.model = [=](const double* u, double x, double* g) {
      const double ea = std::exp(u[0]), sb = 1.0 / (1.0 + std::exp(-u[1])), dK = std::exp(u[2]) * K;
      const double phi0 = pmin - ea, phimax = pmax + (1.0 - pmax) * sb;
      const double L = std::log(x - phi0) - std::log(phimax - x) - std::log(xp - phi0) + std::log(phimax - xp);
      g[0] = dK * (1.0 / (x - phi0) - 1.0 / (xp - phi0)) * ea;
      g[1] = dK * (-1.0 / (phimax - x) + 1.0 / (phimax - xp)) * (1.0 - pmax) * sb * (1.0 - sb);
      g[2] = dK * L;
      return lnplat + dK * L;
    };
  }
  // Start: coarse scan over (phi0, phimax), linear least squares for (ln pm, delta) at each (plateau: delta only).
  const double span = dmax - dmin;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> u0(P.p, 0.0);
  for (int ia = 0; ia < 24; ++ia) {
    const double ea = span * std::pow(10.0, -3.0 + 3.5 * ia / 23.0);
    for (int ib = 0; ib < 24; ++ib) {
      const double eb = span * std::pow(10.0, -3.0 + 3.5 * ib / 23.0);
      if (pmax + eb >= 1.0) continue;
      const double f0 = pmin - ea, f2 = pmax + eb;
      const double Lp = plateau ? K * (std::log(xp - f0) - std::log(f2 - xp)) : 0.0;
      double s1 = 0, sL = 0, sLL = 0, sy = 0, sLy = 0;
      for (size_t i = 0; i < phi.size(); ++i) {
        const double w2 = P.w[i] * P.w[i];
        const double L = K * (std::log(phi[i] - f0) - std::log(f2 - phi[i])) - Lp;
        const double y = lnq[i] - (plateau ? lnplat : 0.0);
        s1 += w2; sL += w2 * L; sLL += w2 * L * L; sy += w2 * y; sLy += w2 * L * y;
      }
      double delta = 0, lpm = 0;
      if (plateau) {
        if (!(sLL > 0)) continue;
        delta = sLy / sLL;
      } else {
        const double det = s1 * sLL - sL * sL;
        if (!(std::fabs(det) > 0)) continue;
        delta = (s1 * sLy - sL * sy) / det;
        lpm = (sy - delta * sL) / s1;
      }
      if (!(delta > 0)) continue;
      double chi2 = 0;
      for (size_t i = 0; i < phi.size(); ++i) {
        const double L = K * (std::log(phi[i] - f0) - std::log(f2 - phi[i])) - Lp;
        const double r = P.w[i] * ((plateau ? lnplat : lpm) + delta * L - lnq[i]);
        chi2 += r * r;
      }
      if (chi2 < best) {
        best = chi2;
        const double b = std::log(eb / (1.0 - pmax - eb));
        if (plateau) u0 = {std::log(ea), b, std::log(delta)};
        else u0 = {lpm, std::log(ea), b, std::log(delta)};
      }
    }
  }
  if (!std::isfinite(best)) throw DomainError("Sirono fit: no starting point with delta > 0 (is Sigma increasing with phi?)");
  const Solution s = solve(P, u0, opt.max_iterations, opt.sigma_ln.empty());
  const int o = plateau ? -1 : 0;  // index shift of (a, b, c) in u
  const double ea = std::exp(s.u[static_cast<size_t>(1 + o)]), delta = std::exp(s.u[static_cast<size_t>(3 + o)]);
  const double sb = 1.0 / (1.0 + std::exp(-s.u[static_cast<size_t>(2 + o)])), eb = (1.0 - pmax) * sb;
  const double phi0 = pmin - ea, phimax = pmax + eb;
  double pm = 0;
  // Jacobian of (pm, phi0, phimax, delta) with respect to u (4 x p).
  std::vector<double> J(4 * P.p, 0.0);
  auto Jat = [&](int r, int c) -> double& { return J[static_cast<size_t>(r) * P.p + static_cast<size_t>(c)]; };
  if (!plateau) {
    pm = std::exp(s.u[0]);
    Jat(0, 0) = pm;
  } else {
    const double Lp = std::log(xp - phi0) - std::log(phimax - xp);
    pm = sirono::plateau_pa * std::exp(-delta * K * Lp);
    // d ln pm / d phi0 = delta K / (xp - phi0); d ln pm / d phimax = delta K / (phimax - xp); d ln pm / d ln delta = -delta K Lp
    Jat(0, 0) = pm * delta * K / (xp - phi0) * (-ea);
    Jat(0, 1) = pm * delta * K / (phimax - xp) * ((1.0 - pmax) * sb * (1.0 - sb));
    Jat(0, 2) = pm * (-delta * K * Lp);
  }
  Jat(1, 1 + o) = -ea;
  Jat(2, 2 + o) = (1.0 - pmax) * sb * (1.0 - sb);
  Jat(3, 3 + o) = delta;
  FitRecord f;
  f.name = "sirono_geretshauser";
  f.quantity = "compressive_strength";
  f.model = "Sigma = alpha*pm*((phimax - phi0)/(phimax - phi) - 1)^(delta*2.302585) for 0.125 < phi < 0.58; "
            "alpha*31.45166 Pa at phi <= 0.125; DBL_MAX at phi >= 0.58 (miluphcuda src/porosity.cu)";
  if (plateau) f.model += "; pm set so that the branch meets the plateau at phi = 0.125";
  const double inf = std::numeric_limits<double>::infinity();
  f.parameters = {{"pm", "Pa", pm, false, 0.0, inf},
                  {"phi0", "1", phi0, false, -inf, pmin},
                  {"phimax", "1", phimax, false, pmax, 1.0},
                  {"delta", "1", delta, false, 0.0, inf},
                  {"alpha", "1", 1.0, true}};
  f.covariance.assign(25, 0.0);
  const size_t np = P.p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double c = 0;
      for (size_t k = 0; k < np; ++k)
        for (size_t l = 0; l < np; ++l) c += Jat(i, static_cast<int>(k)) * s.cov_u[k * np + l] * Jat(j, static_cast<int>(l));
      f.covariance[static_cast<size_t>(i * 5 + j)] = c;
    }
  f.phi_min = dmin;
  f.phi_max = dmax;
  f.n_points = static_cast<int>(phi.size());
  double ss = 0;
  const sirono::StrengthParams sp{pm, phi0, phimax, delta, 1.0};
  for (size_t i = 0; i < phi.size(); ++i) {
    const double r = lnq[i] - std::log(sirono::branch(sp, phi[i]));
    ss += r * r;
  }
  f.rms_dlog = std::sqrt(ss / static_cast<double>(phi.size()));
  f.extra_numbers = {{"jump_at_phi_0p125", sirono::jump_at_plateau(sp)},
                     {"plateau", sirono::plateau_pa},
                     {"phi_cut", sirono::phi_cut},
                     {"iterations", static_cast<double>(s.iterations)},
                     {"plateau_continuous", plateau ? 1.0 : 0.0}};
  return f;
}

FitOptions miluphcuda_safe_fit_options() {
  FitOptions o;
  o.phi0_max = sirono::phi_plateau;
  o.phimax_min = sirono::phi_cut;
  return o;
}

FitOptions miluphcuda_plateau_fit_options() {
  FitOptions o = miluphcuda_safe_fit_options();
  o.plateau_continuous = true;
  return o;
}

sirono::StrengthParams strength_params(const FitRecord& f) {
  sirono::StrengthParams p;
  p.pm = f.value("pm");
  p.phi0 = f.value("phi0");
  p.phimax = f.value("phimax");
  p.delta = f.value("delta");
  p.alpha = f.find("alpha") ? f.value("alpha") : 1.0;
  return p;
}

namespace {
/// u -> the crush curve: p_e = e^u0; style 1: p_t = p_e + e^u1, p_s = p_t + e^u2, alpha_t = 1 + (alpha_0 - 1) s(u3),
/// n1 = e^u4, n2 = e^u5; style 0: p_s = p_e + e^u1.
palpha::CrushCurve curve_from_u(const double* u, int style, double a0) {
  palpha::CrushCurve c;
  c.style = style;
  c.alpha_0 = c.alpha_e = a0;
  c.p_e = std::exp(u[0]);
  if (style == 0) {
    c.p_s = c.p_t = c.p_e + std::exp(u[1]);
    c.alpha_t = a0;
    c.n1 = 0.0;
    c.n2 = 2.0;
    return c;
  }
  c.p_t = c.p_e + std::exp(u[1]);
  c.p_s = c.p_t + std::exp(u[2]);
  c.alpha_t = 1.0 + (a0 - 1.0) / (1.0 + std::exp(-u[3]));
  const double n1max = palpha::n1_limit(c), n2max = palpha::n2_limit(c);
  c.n1 = n1max / (1.0 + std::exp(-u[4]));
  c.n2 = n2max / (1.0 + std::exp(-u[5]));
  return c;
}
}  // namespace

FitRecord fit_palpha_crush_curve(const std::vector<double>& phi, const std::vector<double>& sig, int style,
                                 const FitOptions& opt) {
  if (style != 0 && style != 1) throw InputError("crushcurve_style", std::to_string(style), "0 (quadratic) or 1 (two power laws)");
  check_samples(phi, sig, 5, "P-alpha fit", opt);
  for (size_t i = 0; i < phi.size(); ++i)
    if (!(phi[i] < 1)) throw InputError("P-alpha fit phi[" + std::to_string(i) + "]", format_number(phi[i]), "< 1");
  const double dmin = *std::min_element(phi.begin(), phi.end()), dmax = *std::max_element(phi.begin(), phi.end());
  if (!(dmax > dmin)) throw InputError("P-alpha fit phi range", format_number(dmin), "at least two distinct phi");
  const double a0 = 1.0 / dmin;
  std::vector<double> lnq(sig.size());
  for (size_t i = 0; i < sig.size(); ++i) lnq[i] = std::log(sig[i]);
  Problem P;
  P.x = &phi;
  P.lnq = &lnq;
  P.w = weights(phi.size(), opt);
  P.p = style == 0 ? 2 : 6;
  const size_t np = P.p;
  // ln P(alpha = 1/phi) and its gradient by implicit differentiation of alpha(P; u) = 1/phi at fixed alpha:
  // d ln P / du_k = -(d alpha/du_k at fixed P) / (P d alpha/dP); d alpha/du_k by central differences of the formula.
  P.model = [=](const double* u, double x, double* g) {
    const palpha::CrushCurve c = curve_from_u(u, style, a0);
    const double p = palpha::pressure(c, 1.0 / x);
    const double dadp = palpha::dalpha_dp_formula(c, p);
    std::vector<double> v(u, u + np);
    for (size_t k = 0; k < np; ++k) {
      const double h = 1e-6 * std::max(1.0, std::fabs(u[k]));
      v[k] = u[k] + h;
      const double ap = palpha::alpha_formula(curve_from_u(v.data(), style, a0), p);
      v[k] = u[k] - h;
      const double am = palpha::alpha_formula(curve_from_u(v.data(), style, a0), p);
      v[k] = u[k];
      g[k] = dadp < 0 ? -((ap - am) / (2 * h)) / (p * dadp) : 0.0;
    }
    return std::log(p);
  };
  auto chi2_of = [&](const std::vector<double>& u) {
    const palpha::CrushCurve c = curve_from_u(u.data(), style, a0);
    double s = 0;
    for (size_t i = 0; i < phi.size(); ++i) {
      const double r = P.w[i] * (std::log(palpha::pressure(c, 1.0 / phi[i])) - lnq[i]);
      s += r * r;
    }
    return std::isfinite(s) ? s : std::numeric_limits<double>::infinity();
  };
  // Start: a coarse grid over the crush curve's shape (the ends from the data: p_e near the first point, p_s above
  // the last), the best few refined.
  const double s_lo = sig[static_cast<size_t>(std::min_element(phi.begin(), phi.end()) - phi.begin())];
  const double s_hi = *std::max_element(sig.begin(), sig.end());
  std::vector<std::pair<double, std::vector<double>>> starts;
  const double ps_f[] = {1.05, 1.5, 3.0, 10.0, 100.0};
  for (double fe : {0.5, 0.9, 0.999})
    for (double fs : ps_f) {
      const double pe = fe * s_lo, ps = fs * s_hi;
      if (style == 0) {
        std::vector<double> u{std::log(pe), std::log(ps - pe)};
        starts.emplace_back(chi2_of(u), u);
        continue;
      }
      for (int it = 0; it < 8; ++it) {
        const double pt = pe * std::pow(ps / pe, (it + 0.5) / 8.0);
        for (double st : {-2.0, 0.0, 2.0})
          for (double n1 : {1.0, 3.0, 10.0, 30.0})
            for (double n2 : {1.0, 3.0, 10.0}) {
              palpha::CrushCurve g;
              g.p_e = pe;
              g.p_t = pt;
              g.p_s = ps;
              const double f1 = std::min(0.9, n1 / palpha::n1_limit(g)), f2 = std::min(0.9, n2 / palpha::n2_limit(g));
              std::vector<double> u{std::log(pe), std::log(pt - pe), std::log(ps - pt), st, std::log(f1 / (1 - f1)),
                                    std::log(f2 / (1 - f2))};
              starts.emplace_back(chi2_of(u), u);
            }
      }
    }
  std::sort(starts.begin(), starts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (starts.empty() || !std::isfinite(starts.front().first)) throw DomainError("P-alpha fit: no finite starting point");
  Solution best;
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < std::min<size_t>(3, starts.size()); ++k) {
    try {
      Solution s = solve(P, starts[k].second, opt.max_iterations, opt.sigma_ln.empty());
      const double c2 = chi2_of(s.u);
      if (c2 < best_chi2) {
        best_chi2 = c2;
        best = s;
      }
    } catch (const DomainError&) {
    }
  }
  if (!std::isfinite(best_chi2)) throw DomainError("P-alpha fit: the least-squares fit failed from every start");
  const palpha::CrushCurve c = curve_from_u(best.u.data(), style, a0);
  // Jacobian d theta / d u, theta = (p_elastic, p_transition, p_compacted, alpha_0, alpha_e, alpha_t, n1, n2), by
  // central differences of the parametrisation (the n limits depend on the pressures).
  constexpr size_t nt = 8;
  std::vector<double> J(nt * np, 0.0);
  auto Jat = [&](size_t r, size_t col) -> double& { return J[r * np + col]; };
  auto theta = [&](const std::vector<double>& u) {
    const palpha::CrushCurve k = curve_from_u(u.data(), style, a0);
    return std::array<double, nt>{k.p_e, k.p_t, k.p_s, k.alpha_0, k.alpha_e, k.alpha_t, k.n1, k.n2};
  };
  for (size_t k = 0; k < np; ++k) {
    std::vector<double> up = best.u, um = best.u;
    const double h = 1e-6 * std::max(1.0, std::fabs(best.u[k]));
    up[k] += h;
    um[k] -= h;
    const auto tp = theta(up), tm = theta(um);
    for (size_t i = 0; i < nt; ++i) Jat(i, k) = style == 0 && i != 0 && i != 2 ? 0.0 : (tp[i] - tm[i]) / (2 * h);
  }
  FitRecord f;
  f.name = "palpha_jutzi";
  f.quantity = "compressive_strength";
  f.model = style == 0
                ? "P-alpha crush curve, miluphcuda crushcurve_style 0 (src/pressure.cu): alpha(P) = 1 + (alpha_0 - 1)((p_s - P)/(p_s - "
                  "p_e))^2 for p_e < P < p_s; Sigma(phi) = P at alpha = 1/phi"
                : "P-alpha crush curve, miluphcuda crushcurve_style 1 (Jutzi et al. 2008; src/pressure.cu): alpha(P) = 1 + (alpha_0 - "
                  "1)/(alpha_e - 1) [(alpha_e - alpha_t)((p_t - P)/(p_t - p_e))^n1 (P < p_t) + (alpha_t - 1)((p_s - P)/(p_s - "
                  "p_e))^n2] for p_e < P < p_s; Sigma(phi) = P at alpha = 1/phi";
  const double inf = std::numeric_limits<double>::infinity();
  const bool fx = style == 0;
  f.parameters = {{"p_elastic", "Pa", c.p_e, false, 0.0, inf},
                  {"p_transition", "Pa", c.p_t, fx, fx ? -inf : c.p_e, inf},
                  {"p_compacted", "Pa", c.p_s, false, fx ? c.p_e : c.p_t, inf},
                  {"alpha_0", "1", c.alpha_0, true},
                  {"alpha_e", "1", c.alpha_e, true},
                  {"alpha_t", "1", c.alpha_t, fx, fx ? -inf : 1.0, fx ? inf : a0},
                  {"n1", "1", c.n1, fx, fx ? -inf : 0.0, fx ? inf : palpha::n1_limit(c)},
                  {"n2", "1", c.n2, fx, fx ? -inf : 0.0, fx ? inf : palpha::n2_limit(c)}};
  f.covariance.assign(nt * nt, 0.0);
  for (size_t i = 0; i < nt; ++i)
    for (size_t j = 0; j < nt; ++j) {
      double v = 0;
      for (size_t k = 0; k < np; ++k)
        for (size_t l = 0; l < np; ++l) v += Jat(i, k) * best.cov_u[k * np + l] * Jat(j, l);
      f.covariance[i * nt + j] = v;
    }
  f.phi_min = dmin;
  f.phi_max = dmax;
  f.n_points = static_cast<int>(phi.size());
  double ss = 0;
  for (size_t i = 0; i < phi.size(); ++i) {
    const double r = lnq[i] - std::log(palpha::pressure(c, 1.0 / phi[i]));
    ss += r * r;
  }
  f.rms_dlog = std::sqrt(ss / static_cast<double>(phi.size()));
  f.extra_numbers = {{"crushcurve_style", static_cast<double>(style)}, {"iterations", static_cast<double>(best.iterations)}};
  return f;
}

palpha::CrushCurve crush_curve(const FitRecord& f) {
  palpha::CrushCurve c;
  const auto st = extra_number_of(f, "crushcurve_style");
  c.style = st ? static_cast<int>(*st) : 1;
  c.p_e = f.value("p_elastic");
  c.p_s = f.value("p_compacted");
  c.p_t = f.find("p_transition") ? f.value("p_transition") : c.p_s;
  c.alpha_0 = f.value("alpha_0");
  c.alpha_e = f.find("alpha_e") ? f.value("alpha_e") : c.alpha_0;
  c.alpha_t = f.find("alpha_t") ? f.value("alpha_t") : c.alpha_0;
  c.n1 = f.find("n1") ? f.value("n1") : 0.0;
  c.n2 = f.find("n2") ? f.value("n2") : 2.0;
  return c;
}

FitRecord fit_power_law(const std::vector<double>& x, const std::vector<double>& q, const std::string& name,
                        const std::string& quantity, const std::string& unit, double x_ref, const FitOptions& opt) {
  check_samples(x, q, 3, "power-law fit", opt);
  for (size_t i = 0; i < x.size(); ++i)
    if (!(x[i] < 1)) throw InputError("power-law fit phi[" + std::to_string(i) + "]", format_number(x[i]), "< 1");
  if (x_ref <= 0) {
    double sl = 0;
    for (double v : x) sl += std::log(v);
    x_ref = std::exp(sl / static_cast<double>(x.size()));
  }
  std::vector<double> lnq(q.size());
  for (size_t i = 0; i < q.size(); ++i) lnq[i] = std::log(q[i]);
  Problem P;
  P.x = &x;
  P.lnq = &lnq;
  P.w = weights(x.size(), opt);
  P.p = 2;
  const double lref = std::log(x_ref);
  P.model = [=](const double* u, double xx, double* g) {
    const double l = std::log(xx) - lref;
    g[0] = 1.0;
    g[1] = l;
    return u[0] + u[1] * l;
  };
  double mean = 0;
  for (double v : lnq) mean += v;
  const Solution s = solve(P, {mean / static_cast<double>(lnq.size()), 1.0}, opt.max_iterations, opt.sigma_ln.empty());
  const double A = std::exp(s.u[0]);
  FitRecord f;
  f.name = name;
  f.quantity = quantity;
  f.model = quantity + " = a*(phi/phi_ref)^n";
  const double inf = std::numeric_limits<double>::infinity();
  f.parameters = {{"a", unit, A, false, 0.0, inf}, {"n", "1", s.u[1], false, -inf, inf}, {"phi_ref", "1", x_ref, true}};
  // cov(A, n): dA/du0 = A.
  f.covariance = {A * A * s.cov_u[0], A * s.cov_u[1], 0, A * s.cov_u[2], s.cov_u[3], 0, 0, 0, 0};
  f.phi_min = *std::min_element(x.begin(), x.end());
  f.phi_max = *std::max_element(x.begin(), x.end());
  f.n_points = static_cast<int>(x.size());
  double ss = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double r = lnq[i] - std::log(A * std::pow(x[i] / x_ref, s.u[1]));
    ss += r * r;
  }
  f.rms_dlog = std::sqrt(ss / static_cast<double>(x.size()));
  return f;
}

double power_law_value(const FitRecord& f, double x) {
  return f.value("a") * std::pow(x / f.value("phi_ref"), f.value("n"));
}

double fit_value(const FitRecord& f, double phi) {
  if (f.name == "sirono_geretshauser" || (f.find("pm") && f.find("phi0") && f.find("phimax") && f.find("delta")))
    return sirono::branch(strength_params(f), phi);
  if (f.find("p_elastic") && f.find("p_compacted")) return palpha::pressure(crush_curve(f), 1.0 / phi);
  if (f.find("a") && f.find("n") && f.find("phi_ref")) return power_law_value(f, phi);
  throw InputError("fit model", f.name, "sirono_geretshauser, palpha_jutzi or a power law (a, n, phi_ref)");
}

double fit_sigma(const FitRecord& f, double phi) {
  const size_t p = f.parameters.size();
  if (f.covariance.size() != p * p) return 0.0;
  std::vector<double> g(p, 0.0);
  for (size_t i = 0; i < p; ++i) {
    if (f.parameters[i].fixed) continue;
    const double v = f.parameters[i].value, h = 1e-6 * (std::fabs(v) > 0 ? std::fabs(v) : 1.0);
    FitRecord a = f, b = f;
    a.parameters[i].value = v + h;
    b.parameters[i].value = v - h;
    g[i] = (fit_value(a, phi) - fit_value(b, phi)) / (2 * h);
  }
  double var = 0;
  for (size_t i = 0; i < p; ++i)
    for (size_t j = 0; j < p; ++j) var += g[i] * f.covariance[i * p + j] * g[j];
  return std::sqrt(std::max(0.0, var));
}

Quantity quantity_from_fit(const std::vector<double>& grid, const FitRecord& f, const std::string& name,
                           const std::string& unit, const std::string& symbol, const std::string& method,
                           RangePolicy below, RangePolicy above) {
  Quantity q;
  q.name = name;
  q.unit = unit;
  q.symbol = symbol;
  q.method = method;
  q.valid_phi_min = f.phi_min;
  q.valid_phi_max = f.phi_max;
  q.below = below;
  q.above = above;
  for (double phi : grid) {
    q.values.push_back(fit_value(f, phi));
    q.sigma.push_back(fit_sigma(f, phi));
    q.flags.push_back(static_cast<std::uint8_t>(phi < f.phi_min || phi > f.phi_max ? PointFlag::extrapolated : PointFlag::model));
  }
  return q;
}

}  // namespace dustcake::tables
