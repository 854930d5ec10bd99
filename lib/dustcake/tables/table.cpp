#include "dustcake/tables/table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <ctime>

#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/reader/evaluator.hpp"

namespace dustcake::tables {

// The enums share their numbering with the reader's C constants (evaluate() passes them through).
static_assert(static_cast<int>(Interpolation::pchip_loglog) == DUSTCAKE_INTERP_PCHIP_LOGLOG);
static_assert(static_cast<int>(Interpolation::linear_loglog) == DUSTCAKE_INTERP_LINEAR_LOGLOG);
static_assert(static_cast<int>(Interpolation::pchip_linear) == DUSTCAKE_INTERP_PCHIP_LINEAR);
static_assert(static_cast<int>(Interpolation::linear) == DUSTCAKE_INTERP_LINEAR);
static_assert(static_cast<int>(RangePolicy::clamp) == DUSTCAKE_POLICY_CLAMP);
static_assert(static_cast<int>(RangePolicy::extrapolate_loglog) == DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG);
static_assert(static_cast<int>(RangePolicy::inf) == DUSTCAKE_POLICY_INF);
static_assert(static_cast<int>(RangePolicy::error) == DUSTCAKE_POLICY_ERROR);

std::string to_string(RangePolicy p) {
  switch (p) {
    case RangePolicy::clamp: return "clamp";
    case RangePolicy::extrapolate_loglog: return "extrapolate_loglog";
    case RangePolicy::inf: return "inf";
    case RangePolicy::error: return "error";
  }
  return "?";
}
std::string to_string(Interpolation i) {
  switch (i) {
    case Interpolation::pchip_loglog: return "pchip_loglog";
    case Interpolation::linear_loglog: return "linear_loglog";
    case Interpolation::pchip_linear: return "pchip_linear";
    case Interpolation::linear: return "linear";
  }
  return "?";
}
RangePolicy parse_range_policy(const std::string& s, const std::string& parameter) {
  for (auto p : {RangePolicy::clamp, RangePolicy::extrapolate_loglog, RangePolicy::inf, RangePolicy::error})
    if (to_string(p) == s) return p;
  throw InputError(parameter, s, "clamp, extrapolate_loglog, inf, error");
}
Interpolation parse_interpolation(const std::string& s, const std::string& parameter) {
  for (auto i : {Interpolation::pchip_loglog, Interpolation::linear_loglog, Interpolation::pchip_linear, Interpolation::linear})
    if (to_string(i) == s) return i;
  throw InputError(parameter, s, "pchip_loglog, linear_loglog, pchip_linear, linear");
}

std::string to_string(BoundFlag b) {
  switch (b) {
    case BoundFlag::value: return "value";
    case BoundFlag::lower: return "lower bound";
    case BoundFlag::upper: return "upper bound";
  }
  return "?";
}

bool Quantity::any_bound() const {
  for (auto b : bounds)
    if (b != 0) return true;
  return false;
}

const std::vector<std::string>& initial_structures() {
  static const std::vector<std::string> v{"rbd", "bpca", "bcca"};
  return v;
}

int schema_major_of(const std::string& v) {
  char* end = nullptr;
  const long major = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || end == v.c_str() || *end != '.' || major < 0 || major > 1000) return -1;
  return static_cast<int>(major);
}

void migrate_from_schema1(Table& t) {
  if (schema_major_of(t.schema_version_read) != 1) return;
  // 1.x tensile_strength: max of -P over the isotropic expansion probe; 1.x shear_strength: sqrt(T Sigma).
  const std::pair<const char*, const char*> renames[] = {{"tensile_strength", "tensile_strength_isotropic"},
                                                         {"shear_strength", "shear_strength_von_mises"}};
  for (const auto& [from, to] : renames) {
    if (t.find(to)) continue;
    if (Quantity* q = t.find(from)) {
      q->name = to;
      q->method += std::string(q->method.empty() ? "" : "; ") + "named " + from + " in the schema " + t.schema_version_read +
                   " file (renamed on reading)";
    }
    for (auto& s : t.provenance.samples)
      if (s.quantity == from) s.quantity = to;
    for (auto& f : t.fits) {
      if (f.quantity == from) f.quantity = to;
      const std::string pre = std::string(from) + "_";
      if (f.name.rfind(pre, 0) == 0) f.name = std::string(to) + "_" + f.name.substr(pre.size());
    }
  }
  if (t.initial.structure.empty()) {
    std::string p;
    for (char c : t.material.preparation) p += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& k : initial_structures())
      if (p == k) {
        t.initial.structure = k;
        t.initial.protocol = "taken from /material preparation '" + t.material.preparation + "' of a schema " +
                             t.schema_version_read + " file";
      }
  }
}

const FitParameter* FitRecord::find(const std::string& p) const {
  for (const auto& x : parameters)
    if (x.name == p) return &x;
  return nullptr;
}
double FitRecord::value(const std::string& p) const {
  const auto* x = find(p);
  if (!x) throw InputError("fit " + name + " parameter", p, "one of the fitted parameters");
  return x->value;
}
double FitRecord::sigma(const std::string& p) const {
  for (size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == p) {
      const size_t n = parameters.size();
      if (covariance.size() != n * n) return 0.0;
      return std::sqrt(std::max(0.0, covariance[i * n + i]));
    }
  throw InputError("fit " + name + " parameter", p, "one of the fitted parameters");
}

std::vector<double> Table::rho() const {
  std::vector<double> r(phi.size());
  for (size_t i = 0; i < phi.size(); ++i) r[i] = phi[i] * material.matrix_density;
  return r;
}
std::vector<double> Table::alpha() const {
  std::vector<double> a(phi.size());
  for (size_t i = 0; i < phi.size(); ++i) a[i] = 1.0 / phi[i];
  return a;
}
const Quantity* Table::find(const std::string& name) const {
  for (const auto& q : quantities)
    if (q.name == name) return &q;
  return nullptr;
}
Quantity* Table::find(const std::string& name) {
  for (auto& q : quantities)
    if (q.name == name) return &q;
  return nullptr;
}
const Quantity& Table::at(const std::string& name) const {
  if (const auto* q = find(name)) return *q;
  std::string names;
  for (const auto& q : quantities) names += (names.empty() ? "" : ", ") + q.name;
  throw InputError("quantity", name, names.empty() ? "(the table has no quantities)" : names);
}
void Table::add(Quantity q) {
  if (auto* old = find(q.name)) {
    *old = std::move(q);
  } else {
    quantities.push_back(std::move(q));
  }
}

namespace {

bool positive_required(const Quantity& q) {
  const bool lg = q.interpolation == Interpolation::pchip_loglog || q.interpolation == Interpolation::linear_loglog;
  return lg || q.name == "compressive_strength" || q.name == "bulk_modulus" || q.name.rfind("sound_speed", 0) == 0 ||
         q.below == RangePolicy::extrapolate_loglog || q.above == RangePolicy::extrapolate_loglog;
}

bool identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool valid_name(const std::string& s) {
  if (!identifier(s)) return false;
  auto ends = [&](const char* suf) {
    const std::string t = suf;
    return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
  };
  return !ends("_sigma") && !ends("_flag") && !ends("_bound") && s != "phi" && s != "rho" && s != "alpha";
}

void require_finite(const std::string& what, const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw InputError(what + "[" + std::to_string(i) + "]", format_number(v[i]), "finite");
}

}  // namespace

void Table::validate() const {
  const auto& m = material;
  if (m.name.empty()) throw InputError("material.name", "\"\"", "a non-empty name");
  require_positive("material.matrix_density", m.matrix_density, "kg m-3");
  for (auto [n, v] : {std::pair{"material.monomer_radius", m.monomer_radius}, {"material.surface_energy", m.surface_energy},
                      {"material.youngs_modulus", m.youngs_modulus}, {"material.xi_crit_rolling", m.xi_crit_rolling}})
    if (!(std::isfinite(v) && v >= 0)) throw InputError(n, format_number(v), ">= 0 and finite (0 = not given)");
  if (!(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5))
    throw InputError("material.poisson_ratio", format_number(m.poisson_ratio), "0 <= nu < 0.5");
  const size_t n = phi.size();
  if (n < 2) throw InputError("grid phi size", std::to_string(n), ">= 2 points");
  require_finite("grid phi", phi);
  for (size_t i = 0; i < n; ++i) {
    if (!(phi[i] > 0 && phi[i] < 1))
      throw InputError("grid phi[" + std::to_string(i) + "]", format_number(phi[i]), "0 < phi < 1");
    if (i > 0 && !(phi[i] > phi[i - 1]))
      throw InputError("grid phi[" + std::to_string(i) + "]", format_number(phi[i]),
                       "> phi[" + std::to_string(i - 1) + "] = " + format_number(phi[i - 1]) + " (strictly increasing)");
  }
  if (quantities.empty()) throw InputError("quantities", "none", "at least one quantity");
  for (size_t k = 0; k < quantities.size(); ++k) {
    const Quantity& q = quantities[k];
    const std::string w = "quantity " + q.name;
    if (!valid_name(q.name))
      throw InputError("quantity name", "\"" + q.name + "\"",
                       "[a-z0-9_]+, not phi/rho/alpha and not ending in _sigma, _flag or _bound");
    for (size_t j = 0; j < k; ++j)
      if (quantities[j].name == q.name) throw InputError("quantity name", q.name, "unique (defined twice)");
    if (q.unit.empty()) throw InputError(w + " unit", "\"\"", "a UDUNITS unit (\"1\" for dimensionless)");
    if (q.values.size() != n)
      throw InputError(w + " size", std::to_string(q.values.size()), std::to_string(n) + " (the grid size)");
    require_finite(w, q.values);
    if (!(q.valid_phi_min > 0 && q.valid_phi_min < q.valid_phi_max && q.valid_phi_max < 1))
      throw InputError(w + " valid_phi", "[" + format_number(q.valid_phi_min) + ", " + format_number(q.valid_phi_max) + "]",
                       "0 < lo < hi < 1");
    if (positive_required(q))
      for (size_t i = 0; i < n; ++i)
        if (!(q.values[i] > 0))
          throw InputError(w + "[" + std::to_string(i) + "]", format_number(q.values[i]),
                           "> 0 (log-log interpolation, power-law extrapolation or a strength/modulus/sound speed)");
    if (q.name == "compressive_strength")
      for (size_t i = 1; i < n; ++i)
        if (q.values[i] < q.values[i - 1])
          throw InputError(w + "[" + std::to_string(i) + "]", format_number(q.values[i]),
                           ">= the previous value " + format_number(q.values[i - 1]) + " (Sigma non-decreasing)");
    if (!q.sigma.empty()) {
      if (q.sigma.size() != n) throw InputError(w + "_sigma size", std::to_string(q.sigma.size()), std::to_string(n));
      require_finite(w + "_sigma", q.sigma);
      for (size_t i = 0; i < n; ++i)
        if (q.sigma[i] < 0) throw InputError(w + "_sigma[" + std::to_string(i) + "]", format_number(q.sigma[i]), ">= 0");
    }
    if (!q.flags.empty()) {
      if (q.flags.size() != n) throw InputError(w + "_flag size", std::to_string(q.flags.size()), std::to_string(n));
      for (size_t i = 0; i < n; ++i)
        if (q.flags[i] > 3) throw InputError(w + "_flag[" + std::to_string(i) + "]", std::to_string(q.flags[i]), "0..3");
    }
    if (!q.bounds.empty()) {
      if (q.bounds.size() != n) throw InputError(w + "_bound size", std::to_string(q.bounds.size()), std::to_string(n));
      for (size_t i = 0; i < n; ++i)
        if (q.bounds[i] > 2)
          throw InputError(w + "_bound[" + std::to_string(i) + "]", std::to_string(q.bounds[i]), "0 (value), 1 (lower bound), 2 (upper bound)");
    }
  }
  if (!initial.structure.empty()) {
    const auto& ks = initial_structures();
    if (std::find(ks.begin(), ks.end(), initial.structure) == ks.end())
      throw InputError("initial.structure", "\"" + initial.structure + "\"", "rbd, bpca, bcca (or empty: not recorded)");
  }
  if (!(std::isfinite(initial.grains) && initial.grains >= 0))
    throw InputError("initial.grains", format_number(initial.grains), ">= 0 and finite (0 = not recorded)");
  for (const auto& f : fits) {
    const std::string w = "fit " + f.name;
    if (!identifier(f.name)) throw InputError("fit name", "\"" + f.name + "\"", "[a-z0-9_]+");
    for (const auto& p : f.parameters)
      if (!std::isfinite(p.value) || !identifier(p.name)) throw InputError(w + " parameter " + p.name, format_number(p.value), "finite, name [a-z0-9_]+");
    const size_t p = f.parameters.size();
    if (!f.covariance.empty() && f.covariance.size() != p * p)
      throw InputError(w + " covariance size", std::to_string(f.covariance.size()), std::to_string(p * p));
    require_finite(w + " covariance", f.covariance);
    if (!(std::isfinite(f.rms_dlog) && f.rms_dlog >= 0)) throw InputError(w + " rms_dlog", format_number(f.rms_dlog), ">= 0");
  }
  for (const auto& s : provenance.samples) {
    const std::string w = "samples of " + s.quantity;
    if (!valid_name(s.quantity)) throw InputError("sample quantity", "\"" + s.quantity + "\"", "[a-z0-9_]+");
    if (s.phi.size() != s.value.size()) throw InputError(w + " size", std::to_string(s.value.size()), std::to_string(s.phi.size()) + " (phi size)");
    if (!s.seed.empty() && s.seed.size() != s.phi.size()) throw InputError(w + " seed size", std::to_string(s.seed.size()), std::to_string(s.phi.size()));
    if (!s.bound.empty() && s.bound.size() != s.phi.size()) throw InputError(w + " bound size", std::to_string(s.bound.size()), std::to_string(s.phi.size()));
    for (auto b : s.bound)
      if (b > 2) throw InputError(w + " bound", std::to_string(b), "0 (value), 1 (lower bound), 2 (upper bound)");
    require_finite(w + " phi", s.phi);
    require_finite(w + " value", s.value);
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

Table make_table(MaterialInfo material, std::vector<double> phi, std::string command_line) {
  Table t;
  t.material = std::move(material);
  t.phi = std::move(phi);
  t.provenance.dustcake_version = version_string;
  t.provenance.git_sha = git_sha;
  t.provenance.generator = std::string("dustcake ") + version_string + " " + git_sha;
  t.provenance.created_utc = utc_now();
  t.provenance.command_line = std::move(command_line);
  return t;
}

Evaluation evaluate(const Table& t, const Quantity& q, double phi) {
  if (!(phi > 0) || !std::isfinite(phi)) throw InputError("phi", format_number(phi), "> 0 and finite");
  const size_t n = t.phi.size();
  if (n < 2 || q.values.size() != n) throw InputError("quantity " + q.name + " size", std::to_string(q.values.size()), std::to_string(n));
  const bool lg = q.interpolation == Interpolation::pchip_loglog || q.interpolation == Interpolation::linear_loglog;
  // Same layout and arithmetic as the reader's loader (lib/dustcake/reader/dustcake_table.cpp).
  std::vector<double> x(n), y(n), d(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = lg ? std::log(t.phi[i]) : t.phi[i];
    y[i] = lg ? std::log(q.values[i]) : q.values[i];
  }
  reader::pchip_slopes(x.data(), y.data(), n, d.data());
  reader::QuantityView v;
  v.phi = t.phi.data();
  v.x = x.data();
  v.q = q.values.data();
  v.y = y.data();
  v.d = d.data();
  v.sigma = q.sigma.empty() ? nullptr : q.sigma.data();
  v.n = static_cast<int>(n);
  v.interp = static_cast<int>(q.interpolation);
  v.below = static_cast<int>(q.below);
  v.above = static_cast<int>(q.above);
  v.valid_lo = q.valid_phi_min;
  v.valid_hi = q.valid_phi_max;
  reader::Result r{};
  const int rc = v.eval(phi, r);
  if (rc == DUSTCAKE_ERR_OUT_OF_RANGE)
    throw DomainError("quantity " + q.name + " at phi = " + format_number(phi) + ": outside the table grid [" +
                      format_number(t.phi.front()) + ", " + format_number(t.phi.back()) + "] and its range policy is 'error'");
  if (rc < 0) throw DomainError("quantity " + q.name + ": evaluation failed (reader code " + std::to_string(rc) + ")");
  Evaluation e;
  e.value = r.value;
  e.dvalue = r.dvalue;
  e.flags = rc | reader::bound_flags(t.phi.data(), q.bounds.empty() ? nullptr : q.bounds.data(), static_cast<int>(n), phi);
  if (v.sigma) {
    e.has_sigma = true;
    e.sigma = v.sigma_at(phi);
  }
  return e;
}

}  // namespace dustcake::tables
