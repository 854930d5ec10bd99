#pragma once
// Fits of the functional forms SPH codes evaluate, by GSL nonlinear least squares in log space
// (gsl_multifit_nlinear, trust region), with parameter covariances and the residual rms of ln q.
//
// Sirono/Geretshauser compressive strength as miluphcuda evaluates it (src/porosity.cu,
// calculateCompressiveStrength, read at commit eea2c5e), phi = rho / rho_s:
//   phi <= 0.125:          Sigma = alpha * 31.45166 Pa                     (hard-coded plateau)
//   0.125 < phi < 0.58:    Sigma = alpha * pm * ((phimax - phi0)/(phimax - phi) - 1)^(delta * 2.302585)
//   phi >= 0.58:           Sigma = DBL_MAX                                  (hard-coded cut-off phi_cut)
// (phimax - phi0)/(phimax - phi) - 1 = (phi - phi0)/(phimax - phi), so phi0 < phi < phimax is needed for a
// real result; 2.302585 is miluphcuda's literal for ln 10. Tensile strength in miluphcuda is
// T = -10^(2.8 + 1.48 phi) Pa, hard-coded, with no key.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

namespace sirono {
inline constexpr double plateau_pa = 31.45166;       ///< miluphcuda's hard-coded plateau [Pa]
inline constexpr double phi_plateau = 0.125;         ///< plateau below/at this phi [1]
inline constexpr double phi_cut = 0.58;              ///< Sigma = DBL_MAX at and above [1]
inline constexpr double ln10_literal = 2.302585;     ///< the exponent factor as written in porosity.cu
inline constexpr double k_floor_pa = 2000.0;         ///< K floor on plastic yield (src/pressure.cu) [Pa]
inline constexpr double tensile_c1 = 2.8, tensile_c2 = 1.48;  ///< |T| = 10^(c1 + c2 phi) Pa

/// Compressive-strength parameters (miluphcuda keys porsirono_pm, _phi0, _phimax, _delta, _alpha).
struct StrengthParams {
  double pm = 0;      ///< [Pa]
  double phi0 = 0;    ///< phi_1 [1]
  double phimax = 0;  ///< phi_2 [1]
  double delta = 0;   ///< Delta [1]
  double alpha = 1;   ///< multiplier [1]
};
/// The power-law branch alone (any phi); NaN where (phi - phi0)/(phimax - phi) < 0.
double branch(const StrengthParams& p, double phi);
/// Sigma(phi) exactly as miluphcuda evaluates it (plateau, branch, DBL_MAX above phi_cut) [Pa].
double miluphcuda_strength(const StrengthParams& p, double phi);
/// Sigma just above phi = 0.125 minus the plateau alpha*31.45166 Pa [Pa] (0 for a continuous set).
double jump_at_plateau(const StrengthParams& p);
/// |T(phi)| = 10^(2.8 + 1.48 phi) Pa, miluphcuda's fixed tensile strength magnitude.
double miluphcuda_tensile(double phi);
}  // namespace sirono

/// miluphcuda's P-alpha crush curves (Jutzi et al. 2008), as miluphcuda consumes them: dalpha/dp per particle in
/// src/pressure.cu (calculatePressure, the PALPHA_POROSITY block, `crushcurve_style`), alpha advanced in time by
/// dalphadt (src/internal_forces.cu, never positive). P is the porous material's pressure p_solid / alpha, alpha the
/// distention 1/phi. With X = (p_t - p)/(p_t - p_e), Y = (p_s - p)/(p_s - p_e), F = (alpha_0 - 1)/(alpha_e - 1):
///   style 0 (quadratic):    dalpha/dp = -2 (alpha_0 - 1)(p_s - p)/(p_s - p_e)^2              for p_e < p < p_s
///   style 1 (two power laws): dalpha/dp = -F [(alpha_e - alpha_t) n1 X^(n1-1)/(p_t - p_e)     (p_e < p < p_t only)
///                                           + (alpha_t - 1) n2 Y^(n2-1)/(p_s - p_e)]          for p_e < p < p_s
///   0 for p <= p_e (dalphadp_elastic = 0 in the code) and for p >= p_s.
/// Integrated from alpha_0 at p_e (the state a particle starts in: alpha_jutzi = alpha_0, p <= p_e):
///   style 0: alpha(p) = 1 + (alpha_0 - 1) Y^2
///   style 1: alpha(p) = 1 + F [(alpha_e - alpha_t) X^n1 (p < p_t) + (alpha_t - 1) Y^n2]
/// Keys porjutzi_p_elastic, _p_transition, _p_compacted, _alpha_0, _alpha_e, _alpha_t, _n1, _n2 (src/config_parameter.cu).
namespace palpha {
struct CrushCurve {
  int style = 1;          ///< crushcurve_style: 0 quadratic, 1 Jutzi 2008's two power laws
  double p_e = 0;         ///< porjutzi_p_elastic [Pa]
  double p_t = 0;         ///< porjutzi_p_transition [Pa] (style 1)
  double p_s = 0;         ///< porjutzi_p_compacted [Pa]
  double alpha_0 = 1;     ///< porjutzi_alpha_0 [1]: the distention at p_e
  double alpha_e = 1;     ///< porjutzi_alpha_e [1] (style 1; the fits set alpha_e = alpha_0, so F = 1)
  double alpha_t = 1;     ///< porjutzi_alpha_t [1] (style 1)
  double n1 = 0, n2 = 0;  ///< porjutzi_n1, _n2 [1] (style 1)
};
/// miluphcuda evaluates style 1 as pow(p_t - p, n1 - 1)/pow(p_t - p_e, n1) (and the same with p_s, n2): a power of
/// a pressure in Pa overflows (inf/inf = NaN dalphadp) or underflows (0/0) once n |ln(p - p_e)| passes ~708. The
/// fits keep n1 |ln(p_t - p_e)| and n2 |ln(p_s - p_e)| below 700 (n1 <= n1_limit, n2 <= n2_limit); the emitter
/// refuses a set beyond 708 (miluphcuda_pow_safe).
inline constexpr double pow_exponent_limit = 700.0;
inline double n1_limit(const CrushCurve& c) { return pow_exponent_limit / std::max(1e-3, std::fabs(std::log(c.p_t - c.p_e))); }
inline double n2_limit(const CrushCurve& c) { return pow_exponent_limit / std::max(1e-3, std::fabs(std::log(c.p_s - c.p_e))); }
/// Both powers finite in miluphcuda's arithmetic, n |ln(p - p_e)| < 708 (style 0: always).
bool miluphcuda_pow_safe(const CrushCurve& c);
/// alpha(p) on the crush curve (alpha_0 below p_e, 1 above p_s).
double alpha(const CrushCurve& c, double p);
/// dalpha/dp exactly as miluphcuda computes it [1/Pa].
double dalpha_dp(const CrushCurve& c, double p);
/// The crush curve read backwards: the pressure on it at distention a [Pa] (p_e for a >= alpha_0, p_s for a <= 1),
/// by bisection in ln p to the last bit. Sigma(phi) of the P-alpha model is pressure(c, 1/phi).
double pressure(const CrushCurve& c, double a);
}  // namespace palpha

struct FitOptions {
  int max_iterations = 200;
  /// Per-point 1-sigma of ln q (relative errors). Empty: unweighted, and the covariance is scaled by the
  /// residual variance chi^2 / (n - p).
  std::vector<double> sigma_ln;
  /// Sirono fit only: keep phi0 below this (NaN: below min(phi) only). miluphcuda needs phi0 < 0.125, else
  /// pow(negative) = NaN for 0.125 < phi < phi0.
  double phi0_max = std::numeric_limits<double>::quiet_NaN();
  /// Sirono fit only: keep phimax above this (NaN: above max(phi) only). miluphcuda needs phimax > 0.58
  /// (phi_cut), else NaN for phimax < phi < 0.58.
  double phimax_min = std::numeric_limits<double>::quiet_NaN();
  /// Sirono fit only: make the branch meet miluphcuda's plateau, alpha*31.45166 Pa at phi = 0.125, so that
  /// Sigma(phi) as miluphcuda evaluates it is continuous and non-decreasing there. pm is then no free parameter
  /// (pm = plateau / ((0.125 - phi0)/(phimax - 0.125))^(delta*2.302585)) and only samples with phi > 0.125 (where
  /// miluphcuda uses the branch) are fitted; needs phi0 < 0.125 (phi0_max is lowered to 0.125 if larger).
  bool plateau_continuous = false;
};
/// FitOptions for a parameter set miluphcuda can evaluate everywhere (phi0 < 0.125, phimax > 0.58).
FitOptions miluphcuda_safe_fit_options();
/// miluphcuda_safe_fit_options() with plateau_continuous: the set the miluphcuda snippet is written from.
FitOptions miluphcuda_plateau_fit_options();

/// Fits pm, phi0, phimax, delta (alpha fixed to 1: it is degenerate with pm) to Sigma samples [Pa].
/// Constraints kept by construction: phi0 < min(phi), max(phi) < phimax < 1, pm > 0, delta > 0 (recorded in each
/// FitParameter's lower/upper). Record name "sirono_geretshauser", parameters pm [Pa], phi0, phimax, delta, alpha
/// (fixed), extra numbers jump_at_phi_0p125 [Pa], plateau [Pa], phi_cut, iterations, and plateau_continuous (1 when
/// opt.plateau_continuous: pm then carries the covariance propagated from the other three). Throws InputError for
/// < 5 points (>= 5 above 0.125 with plateau_continuous) or bad data.
FitRecord fit_sirono_strength(const std::vector<double>& phi, const std::vector<double>& sigma_pa,
                              const FitOptions& opt = {});
sirono::StrengthParams strength_params(const FitRecord& sirono_fit);

/// Fits miluphcuda's P-alpha crush curve to Sigma samples [Pa] read as the crush curve, P = Sigma(phi) at
/// alpha = 1/phi: residuals ln P(alpha_i) - ln Sigma_i weighted by opt.sigma_ln (the Sirono fits' figure). alpha_0 =
/// alpha_e = 1/min(phi) are fixed (the crush curve starts at the lowest density fitted: a run's particles start
/// there, alpha_jutzi = alpha_0, below p_e); free: p_elastic, p_compacted and, for style 1, p_transition, alpha_t,
/// n1, n2 (bounds p_e > 0, p_e < p_t < p_s, 1 < alpha_t < alpha_e, 0 < n1 < n1_limit, 0 < n2 < n2_limit -- where
/// miluphcuda's powers stay finite --, recorded in each FitParameter). Start:
/// the best of a coarse grid, then trust-region least squares. Record name "palpha_jutzi", parameters p_elastic,
/// p_transition, p_compacted [Pa], alpha_0, alpha_e (fixed), alpha_t, n1, n2 (style 0: p_transition = p_compacted,
/// alpha_t = alpha_0, n1 = 0, n2 = 2, all fixed: style 1 with those values is style 0), extra crushcurve_style, iterations. InputError for < 5 points, bad
/// data, or a style other than 0 and 1.
FitRecord fit_palpha_crush_curve(const std::vector<double>& phi, const std::vector<double>& sigma_pa, int style = 1,
                                 const FitOptions& opt = {});
palpha::CrushCurve crush_curve(const FitRecord& palpha_fit);

/// Power law q = a (phi / phi_ref)^n (the low-density form; also K(rho) = K_0 (rho/rho_0)^gamma_K with
/// K_0 = a, rho_0 = phi_ref rho_s, gamma_K = n), fitted in log space; phi_ref fixed (default: geometric
/// mean of phi, which decorrelates a and n). Record parameters a [unit], n [1], phi_ref [1] (fixed).
FitRecord fit_power_law(const std::vector<double>& phi, const std::vector<double>& q, const std::string& name,
                        const std::string& quantity, const std::string& unit, double phi_ref = 0,
                        const FitOptions& opt = {});
/// a (phi / phi_ref)^n of a power-law record.
double power_law_value(const FitRecord& f, double phi);

/// Value of a fit record's model at phi: Sirono branch for "sirono_geretshauser" or any record with pm, phi0,
/// phimax, delta (e.g. table build's "sirono_geretshauser_free"), the P-alpha crush curve's pressure at alpha =
/// 1/phi for a record with p_elastic and p_compacted ("palpha_jutzi"), a (phi/phi_ref)^n for
/// power-law records (any record with a, n, phi_ref). Throws InputError for other models.
double fit_value(const FitRecord& f, double phi);
/// 1-sigma of the fitted model at phi from the parameter covariance: sqrt(g^T C g), g = d q / d p by
/// central differences (relative step 1e-6). The uncertainty band of a fitted curve.
double fit_sigma(const FitRecord& f, double phi);

/// Tabulates a fit on a grid: values fit_value, sigma fit_sigma, flags `model` inside the fitted phi range
/// and `extrapolated` outside; valid_phi = the fitted range. The quick way from samples to a Quantity:
///   auto fit = fit_sirono_strength(phi, sigma);  t.add(quantity_from_fit(t.phi, fit, "compressive_strength",
///   "Pa", "Sigma", "N-body compression, Sirono fit"));  t.fits.push_back(fit);
Quantity quantity_from_fit(const std::vector<double>& grid, const FitRecord& f, const std::string& name,
                           const std::string& unit, const std::string& symbol, const std::string& method,
                           RangePolicy below = RangePolicy::clamp, RangePolicy above = RangePolicy::extrapolate_loglog);

}  // namespace dustcake::tables
