#pragma once
// Helpers shared by the `table` subcommands (cmd_table.cpp, cmd_table_build.cpp): a fit as JSON (parameters,
// quality figures) and the lookup of a fit by name, written once for all of them.
#include <cmath>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/quality.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::cli {


/// {name: {value, sigma, unit, fixed}} of a fit's parameters.
inline Json fit_parameters_json(const tables::FitRecord& f) {
  Json ps = Json::object();
  for (const auto& par : f.parameters) {
    Json pj = Json::object();
    pj["value"] = par.value;
    pj["sigma"] = f.sigma(par.name);
    pj["unit"] = par.unit;
    pj["fixed"] = par.fixed;
    ps[par.name] = pj;
  }
  return ps;
}

/// The fit named `name` of a table, or nullptr.
inline const tables::FitRecord* find_fit(const tables::Table& t, const std::string& name) {
  for (const auto& f : t.fits)
    if (f.name == name) return &f;
  return nullptr;
}

/// The quality figures of a fit as JSON: {chi2_dof, max_relative_error, band_coverage, parameters_at_bound,
/// degenerate, summary}, or null when the record has none (files that predate them).
inline Json fit_quality_json(const tables::FitRecord& f) {
  const auto q = tables::stored_quality(f);
  if (!q) return Json(nullptr);
  Json j = Json::object();
  j["chi2_dof"] = std::isfinite(q->chi2_dof) ? Json(q->chi2_dof) : Json(nullptr);
  j["max_relative_error"] = q->max_relative_error;
  j["band_coverage"] = q->band_coverage;
  j["parameters_at_bound"] = tables::extra_number(f, "parameters_at_bound").value_or(0.0);
  j["degenerate"] = q->degenerate;
  j["summary"] = q->summary();
  return j;
}

}  // namespace dustcake::cli
