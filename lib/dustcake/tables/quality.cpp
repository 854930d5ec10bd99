#include "dustcake/tables/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/tables/fits.hpp"

namespace dustcake::tables {

namespace {

std::string pct(double x) {
  std::ostringstream os;
  os.precision(3);
  os << 100.0 * x << " %";
  return os.str();
}

}  // namespace

std::optional<double> extra_number(const FitRecord& f, const std::string& key) {
  for (const auto& [k, v] : f.extra_numbers)
    if (k == key) return v;
  return std::nullopt;
}
std::optional<std::string> extra_text(const FitRecord& f, const std::string& key) {
  for (const auto& [k, v] : f.extra_text)
    if (k == key) return v;
  return std::nullopt;
}
void set_extra_number(FitRecord& f, const std::string& key, double v) {
  for (auto& [k, x] : f.extra_numbers)
    if (k == key) {
      x = v;
      return;
    }
  f.extra_numbers.emplace_back(key, v);
}
void set_extra_text(FitRecord& f, const std::string& key, const std::string& v) {
  for (auto& [k, x] : f.extra_text)
    if (k == key) {
      x = v;
      return;
    }
  f.extra_text.emplace_back(key, v);
}

std::string FitQuality::summary() const {
  if (!stored_summary.empty()) return stored_summary;
  std::ostringstream os;
  os.precision(3);
  if (degenerate) {
    os << "DEGENERATE (";
    for (std::size_t i = 0; i < reasons.size(); ++i) os << (i ? "; " : "") << reasons[i];
    os << "): ";
  } else {
    os << "ok: ";
  }
  os << "chi2/dof = " << chi2_dof << " (" << dof << " dof), max relative error " << pct(max_relative_error)
     << (worst_parameter.empty() ? "" : " (" + worst_parameter + ")") << ", band covers " << pct(band_coverage)
     << " of the points";
  if (!at_bound.empty()) {
    os << ", at a bound: ";
    for (std::size_t i = 0; i < at_bound.size(); ++i) os << (i ? ", " : "") << at_bound[i];
  }
  return os.str();
}

FitQuality assess_fit(const FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q,
                      const std::vector<double>& sl, const FitQualityRules& rules) {
  if (phi.size() != q.size() || phi.size() != sl.size())
    throw InputError("fit quality sample sizes", std::to_string(q.size()) + ", " + std::to_string(sl.size()),
                     std::to_string(phi.size()) + " each");
  FitQuality out;
  int free_p = 0;
  for (const auto& p : f.parameters)
    if (!p.fixed) ++free_p;
  double chi2 = 0;
  int covered = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double v = fit_value(f, phi[i]);
    const double r = std::log(v) - std::log(q[i]);
    chi2 += (r / sl[i]) * (r / sl[i]);
    const double bf = fit_sigma(f, phi[i]) / v;
    if (std::fabs(r) <= std::sqrt(sl[i] * sl[i] + bf * bf)) ++covered;
  }
  out.dof = static_cast<int>(phi.size()) - free_p;
  out.chi2_dof = out.dof > 0 ? chi2 / out.dof : std::numeric_limits<double>::quiet_NaN();
  out.band_coverage = phi.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(phi.size());
  for (const auto& p : f.parameters) {
    if (p.fixed) continue;
    const double s = f.sigma(p.name);
    const double rel = std::fabs(p.value) > 0 ? s / std::fabs(p.value) : (s > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (!(rel <= out.max_relative_error)) {
      out.max_relative_error = rel;
      out.worst_parameter = p.name;
    }
    const double width = std::isfinite(p.lower) && std::isfinite(p.upper) ? p.upper - p.lower : 0.0;
    for (int side = 0; side < 2; ++side) {
      const double b = side == 0 ? p.lower : p.upper;
      if (!std::isfinite(b)) continue;
      const double scale = std::max({std::fabs(p.value), std::fabs(b), width});
      if (std::fabs(p.value - b) <= rules.bound_tolerance * scale) {
        std::ostringstream os;
        os.precision(17);
        os << p.name << " = " << p.value << " at its " << (side == 0 ? "lower" : "upper") << " bound " << b;
        out.at_bound.push_back(os.str());
      }
    }
  }
  std::ostringstream why;
  why.precision(3);
  if (!out.at_bound.empty())
    for (const auto& a : out.at_bound) out.reasons.push_back(a);
  if (out.max_relative_error > rules.max_relative_error) {
    why << out.worst_parameter << " relative error " << pct(out.max_relative_error) << " > " << pct(rules.max_relative_error);
    out.reasons.push_back(why.str());
    why.str("");
  }
  if (std::isfinite(out.chi2_dof) && out.chi2_dof > rules.max_chi2_dof) {
    why << "chi2/dof = " << out.chi2_dof << " > " << rules.max_chi2_dof;
    out.reasons.push_back(why.str());
  }
  out.degenerate = !out.reasons.empty();
  return out;
}

/// Chi^2/dof of a fit against points with relative errors, and the covariance scaled by max(1, chi2/dof): the band
/// then covers both the seed scatter and the misfit of the functional form.
void scale_covariance(FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q, const std::vector<double>& sl) {
  double chi2 = 0;
  int free_p = 0;
  for (const auto& par : f.parameters)
    if (!par.fixed) ++free_p;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double r = (std::log(fit_value(f, phi[i])) - std::log(q[i])) / sl[i];
    chi2 += r * r;
  }
  const int dof = static_cast<int>(phi.size()) - free_p;
  const double s = std::max(1.0, dof > 0 ? chi2 / dof : 1.0);
  for (double& v : f.covariance) v *= s;
  set_extra_number(f, "covariance_scale_chi2_reduced", s);
}

void store_quality(FitRecord& f, const FitQuality& q) {
  set_extra_number(f, "chi2_dof", std::isfinite(q.chi2_dof) ? q.chi2_dof : -1.0);
  set_extra_number(f, "max_relative_error", std::isfinite(q.max_relative_error) ? q.max_relative_error : 1e300);
  set_extra_number(f, "band_coverage", q.band_coverage);
  set_extra_number(f, "parameters_at_bound", static_cast<double>(q.at_bound.size()));
  set_extra_number(f, "degenerate", q.degenerate ? 1.0 : 0.0);
  set_extra_text(f, "quality", q.summary());
}

std::optional<FitQuality> stored_quality(const FitRecord& f) {
  const auto d = extra_number(f, "degenerate");
  if (!d) return std::nullopt;
  FitQuality q;
  q.degenerate = *d != 0;
  q.chi2_dof = extra_number(f, "chi2_dof").value_or(std::numeric_limits<double>::quiet_NaN());
  if (q.chi2_dof < 0) q.chi2_dof = std::numeric_limits<double>::quiet_NaN();
  q.max_relative_error = extra_number(f, "max_relative_error").value_or(std::numeric_limits<double>::quiet_NaN());
  q.band_coverage = extra_number(f, "band_coverage").value_or(std::numeric_limits<double>::quiet_NaN());
  if (const auto t = extra_text(f, "quality")) q.stored_summary = *t;
  return q;
}

bool flagged_degenerate(const FitRecord& f) {
  const auto q = stored_quality(f);
  return q && q->degenerate;
}

}  // namespace dustcake::tables
