#pragma once
// Helpers shared by `table build` and `table show|check|miluphcuda`: a fit as JSON and the miluphcuda Sirono
// snippet from a table's fits, written once for both commands.
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/tables/fits.hpp"
#include "dustcake/tables/miluphcuda.hpp"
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

/// The miluphcuda Sirono snippet (eos.type = 10) of a table's sirono_geretshauser fit and power-law bulk-modulus fit.
inline std::string miluphcuda_snippet(const tables::Table& t, const tables::FitRecord& sf, const tables::FitRecord& kf,
                                      const tables::MiluphcudaOptions& o, tables::SironoParameters* out = nullptr) {
  const auto sp = tables::sirono_parameters(sf, kf, t.material.matrix_density);
  if (out) *out = sp;
  return tables::miluphcuda_sirono_cfg(sp, o, &sf, &kf);
}

}  // namespace dustcake::cli
