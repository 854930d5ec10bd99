#pragma once
// Quality figures of a fit and the degenerate-fit rule (docs/tables.md "Fits and their quality").
//
// A fit is stored beside the table with
//   chi2_dof            sum of ((ln q_fit - ln q_i) / sigma_ln,i)^2 over (n - free parameters);
//   max_relative_error  the largest sigma/|value| of the free parameters (sigma from the stored covariance);
//   band_coverage       the fraction of points with |ln q_fit - ln q_i| <= sqrt(sigma_ln,i^2 + sigma_fit,ln^2), i.e.
//                       where the fit's 1-sigma band and the point's overlap;
//   parameters_at_bound the free parameters that ended on a bound of their allowed range (FitParameter::lower/upper).
// A fit is DEGENERATE when a parameter sits on its bound, a relative error exceeds 100 %, or chi2/dof > 10. A
// degenerate fit is flagged in the file, printed as a warning, and no miluphcuda snippet is written from it unless
// forced (the brief: a fit on a bound, or with an error larger than its value, is not a result).
#include <optional>
#include <string>
#include <vector>

#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

struct FitQualityRules {
  double max_chi2_dof = 10.0;         ///< above: degenerate
  double max_relative_error = 1.0;    ///< sigma/|value| above: degenerate
  /// A parameter is at a bound when its distance to the bound is below this fraction of its scale
  /// (max(|value|, |bound|, the width of the allowed range where finite)).
  double bound_tolerance = 1e-4;
};

struct FitQuality {
  double chi2_dof = 0;                ///< NaN when dof <= 0
  int dof = 0;
  double max_relative_error = 0;      ///< over the free parameters
  std::string worst_parameter;        ///< the one with max_relative_error
  double band_coverage = 0;           ///< [0, 1]
  std::vector<std::string> at_bound;  ///< "phimax = 0.99999999999999867 at its upper bound 1"
  bool degenerate = false;
  std::vector<std::string> reasons;   ///< why it is degenerate (empty when not)
  std::string stored_summary;         ///< read back from a file (stored_quality): summary() returns it
  /// One line: "ok: chi2/dof = 1.3, max relative error 12 % (pm), band covers 38/41 points" or
  /// "DEGENERATE (phimax at its upper bound 1; chi2/dof = 21 > 10): ...".
  std::string summary() const;
};

/// Quality of `f` against the points (phi_i, q_i) with relative errors sigma_ln (all > 0, same sizes; q_i > 0).
/// The fit's own band is fit_sigma(f, phi)/fit_value(f, phi). Throws InputError for mismatched sizes.
FitQuality assess_fit(const FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q,
                      const std::vector<double>& sigma_ln, const FitQualityRules& rules = {});

/// Scales the record's covariance by max(1, chi2/dof) of the fit against the points (relative errors sl), so that its
/// band covers both the seed scatter and the misfit of the functional form; records covariance_scale_chi2_reduced.
/// Every stored fit goes through it before assess_fit (table build, and the fits `table miluphcuda` makes).
void scale_covariance(FitRecord& f, const std::vector<double>& phi, const std::vector<double>& q, const std::vector<double>& sl);

/// Writes the figures into the record: extra numbers chi2_dof, max_relative_error, band_coverage,
/// parameters_at_bound (count), degenerate (0/1); extra text quality (summary()). Replaces earlier figures.
void store_quality(FitRecord& f, const FitQuality& q);
/// The stored figures (from store_quality, also after reading a file); nullopt when the record has none (files
/// written before the figures existed).
std::optional<FitQuality> stored_quality(const FitRecord& f);
/// stored_quality says degenerate.
bool flagged_degenerate(const FitRecord& f);

/// Value of an extra number of a record, or nullopt.
std::optional<double> extra_number(const FitRecord& f, const std::string& key);
/// Sets (adds or replaces) an extra number / text.
void set_extra_number(FitRecord& f, const std::string& key, double v);
void set_extra_text(FitRecord& f, const std::string& key, const std::string& v);
std::optional<std::string> extra_text(const FitRecord& f, const std::string& key);

}  // namespace dustcake::tables
