// CSV writer and reader of Table. Layout (docs/table-format.md sec. 3):
//   # schema: porous-aggregate-table 2.0.0
//   # key[unit]: value            (one per line: provenance, material.*, grid.*, quantity.<q>.*, fit.<f>.*)
//   phi,rho[kg m-3],alpha,<q>[unit],<q>_sigma[unit],<q>_flag,<q>_bound,...
//   rows of %.17g numbers
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/tables/io.hpp"

namespace dustcake::tables {

std::string format_exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

namespace {

/// Metadata values must stay on one line.
std::string one_line(const std::string& s) {
  std::string r;
  for (char c : s) r += (c == '\n') ? std::string("\\n") : (c == '\\') ? std::string("\\\\") : std::string(1, c);
  return r;
}
std::string unescape(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      r += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      r += s[i];
    }
  }
  return r;
}
std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}
std::pair<std::string, std::string> split_unit(const std::string& col) {
  const auto lb = col.find('[');
  if (lb == std::string::npos || col.empty() || col.back() != ']') return {trim(col), ""};
  return {trim(col.substr(0, lb)), col.substr(lb + 1, col.size() - lb - 2)};
}
bool ends_with(const std::string& s, const std::string& suf) {
  return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

}  // namespace

std::string to_csv(const Table& t) {
  t.validate();
  std::ostringstream o;
  auto kv = [&](const std::string& k, const std::string& v) { o << "# " << k << ": " << one_line(v) << "\n"; };
  auto kn = [&](const std::string& k, double v) { o << "# " << k << ": " << format_exact(v) << "\n"; };
  const auto& p = t.provenance;
  const auto& m = t.material;
  kv("schema", std::string(schema_name) + " " + schema_version);
  kv("generator", p.generator);
  kv("dustcake_version", p.dustcake_version);
  kv("git_sha", p.git_sha);
  kv("created_utc", p.created_utc);
  kv("command_line", p.command_line);
  kv("units_system", "SI");
  kv("primary_axis", "filling_factor");
  std::string seeds;
  for (auto s : p.seeds) {
    if (!seeds.empty()) seeds += ' ';
    seeds += std::to_string(s);
  }
  kv("seeds", seeds);
  kv("material.name", m.name);
  kn("material.monomer_radius[m]", m.monomer_radius);
  kn("material.matrix_density[kg m-3]", m.matrix_density);
  kn("material.surface_energy[J m-2]", m.surface_energy);
  kn("material.youngs_modulus[Pa]", m.youngs_modulus);
  kn("material.poisson_ratio[1]", m.poisson_ratio);
  kn("material.xi_crit_rolling[m]", m.xi_crit_rolling);
  kv("material.preparation", m.preparation);
  if (!m.description.empty()) kv("material.description", m.description);
  for (const auto& r : m.references) kv("material.reference", r);
  kv("grid.spacing", t.spacing);
  if (!t.initial.structure.empty()) {
    kv("initial.structure", t.initial.structure);
    kv("initial.protocol", t.initial.protocol);
    kn("initial.grains", t.initial.grains);
    for (const auto& r : t.initial.references) kv("initial.reference", r);
  }
  for (const auto& q : t.quantities) {
    const std::string b = "quantity." + q.name + ".";
    kv(b + "symbol", q.symbol);
    kv(b + "method", q.method);
    kv(b + "interpolation", to_string(q.interpolation));
    kv(b + "valid_phi", format_exact(q.valid_phi_min) + " " + format_exact(q.valid_phi_max));
    kv(b + "below_range", to_string(q.below));
    kv(b + "above_range", to_string(q.above));
    if (!q.sign_convention.empty()) kv(b + "sign_convention", q.sign_convention);
  }
  for (const auto& f : t.fits) {
    const std::string b = "fit." + f.name + ".";
    kv(b + "model", f.model);
    kv(b + "quantity", f.quantity);
    for (size_t i = 0; i < f.parameters.size(); ++i) {
      const auto& par = f.parameters[i];
      o << "# " << b << "param." << par.name << "[" << par.unit << "]: " << format_exact(par.value) << " +- "
        << format_exact(f.covariance.empty() ? 0.0 : f.sigma(par.name)) << (par.fixed ? " fixed" : "") << "\n";
    }
    kv(b + "fit_phi_range", format_exact(f.phi_min) + " " + format_exact(f.phi_max));
    kn(b + "rms_dlog", f.rms_dlog);
    kv(b + "n_points", std::to_string(f.n_points));
    for (const auto& [k, v] : f.extra_numbers) kn(b + "number." + k, v);
    for (const auto& [k, v] : f.extra_text) kv(b + "text." + k, v);
  }
  o << "phi,rho[kg m-3],alpha";
  for (const auto& q : t.quantities) {
    o << "," << q.name << "[" << q.unit << "]";
    if (!q.sigma.empty()) o << "," << q.name << "_sigma[" << q.unit << "]";
    if (!q.flags.empty()) o << "," << q.name << "_flag";
    if (!q.bounds.empty()) o << "," << q.name << "_bound";
  }
  o << "\n";
  const auto rho = t.rho(), alpha = t.alpha();
  for (size_t i = 0; i < t.phi.size(); ++i) {
    o << format_exact(t.phi[i]) << "," << format_exact(rho[i]) << "," << format_exact(alpha[i]);
    for (const auto& q : t.quantities) {
      o << "," << format_exact(q.values[i]);
      if (!q.sigma.empty()) o << "," << format_exact(q.sigma[i]);
      if (!q.flags.empty()) o << "," << static_cast<int>(q.flags[i]);
      if (!q.bounds.empty()) o << "," << static_cast<int>(q.bounds[i]);
    }
    o << "\n";
  }
  return o.str();
}

void write_csv(const Table& t, const std::string& path) { io::write_file_atomic(path, to_csv(t)); }

Table from_csv(const std::string& text, const std::string& source) {
  Table t;
  t.provenance = {};
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<double>> cols;
  size_t lineno = 0;
  bool have_schema = false;
  auto bad = [&](const std::string& what) -> IoError { return IoError(source + ":" + std::to_string(lineno) + ": " + what); };
  auto number = [&](const std::string& s, const std::string& what) {
    const std::string v = trim(s);
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw bad(what + ": '" + v + "' is not a number");
    return d;
  };
  auto quantity = [&](const std::string& name) -> Quantity& {
    if (auto* q = t.find(name)) return *q;
    t.quantities.push_back(Quantity{});
    t.quantities.back().name = name;
    return t.quantities.back();
  };
  auto fit = [&](const std::string& name) -> FitRecord& {
    for (auto& f : t.fits)
      if (f.name == name) return f;
    t.fits.push_back(FitRecord{});
    t.fits.back().name = name;
    return t.fits.back();
  };
  std::vector<std::vector<double>> fit_sigmas;  // per fit, per parameter
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    if (line[0] == '#') {
      const std::string body = line.substr(1);
      const auto colon = body.find(": ");
      const std::string rawkey = trim(colon == std::string::npos ? body : body.substr(0, colon));
      const std::string val = colon == std::string::npos ? "" : unescape(trim(body.substr(colon + 2)));
      if (colon == std::string::npos && !ends_with(rawkey, ":")) continue;  // free comment
      const auto [key, unit] = split_unit(ends_with(rawkey, ":") ? rawkey.substr(0, rawkey.size() - 1) : rawkey);
      auto& p = t.provenance;
      auto& m = t.material;
      if (key == "schema") {
        const auto sp = val.rfind(' ');
        const std::string name = sp == std::string::npos ? val : val.substr(0, sp);
        const std::string ver = sp == std::string::npos ? "" : val.substr(sp + 1);
        if (name != schema_name) throw bad("schema is '" + name + "', expected '" + schema_name + "'");
        const int major = schema_major_of(ver);
        if (major < schema_major_min || major > schema_major)
          throw bad("schema_version '" + ver + "' is not supported (expected " + std::to_string(schema_major_min) + ".x.y .. " +
                    std::to_string(schema_major) + ".x.y)");
        t.schema_version_read = ver;
        have_schema = true;
      } else if (key == "generator") p.generator = val;
      else if (key == "dustcake_version") p.dustcake_version = val;
      else if (key == "git_sha") p.git_sha = val;
      else if (key == "created_utc") p.created_utc = val;
      else if (key == "command_line") p.command_line = val;
      else if (key == "units_system") {
        if (val != "SI") throw bad("units_system '" + val + "'; only SI is defined");
      } else if (key == "seeds") {
        std::istringstream ss(val);
        std::string tok;
        while (ss >> tok) {
          char* end = nullptr;
          const unsigned long long s = std::strtoull(tok.c_str(), &end, 10);
          if (*end != '\0') throw bad("seed '" + tok + "' is not an unsigned integer");
          p.seeds.push_back(s);
        }
      } else if (key == "material.name") m.name = val;
      else if (key == "material.monomer_radius") m.monomer_radius = number(val, key);
      else if (key == "material.matrix_density") m.matrix_density = number(val, key);
      else if (key == "material.surface_energy") m.surface_energy = number(val, key);
      else if (key == "material.youngs_modulus") m.youngs_modulus = number(val, key);
      else if (key == "material.poisson_ratio") m.poisson_ratio = number(val, key);
      else if (key == "material.xi_crit_rolling") m.xi_crit_rolling = number(val, key);
      else if (key == "material.preparation") m.preparation = val;
      else if (key == "material.description") m.description = val;
      else if (key == "material.reference") m.references.push_back(val);
      else if (key == "grid.spacing") t.spacing = val;
      else if (key == "initial.structure") t.initial.structure = val;
      else if (key == "initial.protocol") t.initial.protocol = val;
      else if (key == "initial.grains") t.initial.grains = number(val, key);
      else if (key == "initial.reference") t.initial.references.push_back(val);
      else if (key.rfind("quantity.", 0) == 0) {
        const std::string rest = key.substr(9);
        const auto dot = rest.rfind('.');
        if (dot == std::string::npos) throw bad("metadata key '" + key + "' has no attribute");
        Quantity& q = quantity(rest.substr(0, dot));
        const std::string a = rest.substr(dot + 1);
        try {
          if (a == "symbol") q.symbol = val;
          else if (a == "method") q.method = val;
          else if (a == "interpolation") q.interpolation = parse_interpolation(val, key);
          else if (a == "below_range") q.below = parse_range_policy(val, key);
          else if (a == "above_range") q.above = parse_range_policy(val, key);
          else if (a == "sign_convention") q.sign_convention = val;
          else if (a == "valid_phi") {
            std::istringstream ss(val);
            std::string lo, hi;
            ss >> lo >> hi;
            q.valid_phi_min = number(lo, key);
            q.valid_phi_max = number(hi, key);
          } else {
            throw bad("unknown quantity attribute '" + a + "'");
          }
        } catch (const InputError& e) {
          throw bad(e.what());
        }
      } else if (key.rfind("fit.", 0) == 0) {
        const std::string rest = key.substr(4);
        const auto dot = rest.find('.');
        if (dot == std::string::npos) throw bad("metadata key '" + key + "' has no attribute");
        FitRecord& f = fit(rest.substr(0, dot));
        const size_t fi = static_cast<size_t>(&f - t.fits.data());
        if (fit_sigmas.size() <= fi) fit_sigmas.resize(fi + 1);
        const std::string a = rest.substr(dot + 1);
        if (a == "model") f.model = val;
        else if (a == "quantity") f.quantity = val;
        else if (a.rfind("param.", 0) == 0) {
          FitParameter par;
          par.name = a.substr(6);
          par.unit = unit;
          std::istringstream ss(val);
          std::string v, pm, s, fixed;
          ss >> v >> pm >> s >> fixed;
          if (pm != "+-") throw bad("fit parameter line must read 'value +- sigma'");
          par.value = number(v, key);
          par.fixed = fixed == "fixed";
          fit_sigmas[fi].push_back(number(s, key));
          f.parameters.push_back(par);
        } else if (a == "fit_phi_range") {
          std::istringstream ss(val);
          std::string lo, hi;
          ss >> lo >> hi;
          f.phi_min = number(lo, key);
          f.phi_max = number(hi, key);
        } else if (a == "rms_dlog") f.rms_dlog = number(val, key);
        else if (a == "n_points") f.n_points = static_cast<int>(number(val, key));
        else if (a.rfind("number.", 0) == 0) f.extra_numbers.emplace_back(a.substr(7), number(val, key));
        else if (a.rfind("text.", 0) == 0) f.extra_text.emplace_back(a.substr(5), val);
        else throw bad("unknown fit attribute '" + a + "'");
      }
      // other keys are informative (ignored on read)
      continue;
    }
    if (!have_schema) throw bad("no '# schema:' line before the data");
    std::vector<std::string> fields;
    {
      std::string f;
      std::istringstream ls(line);
      while (std::getline(ls, f, ',')) fields.push_back(trim(f));
      if (line.back() == ',') fields.emplace_back();
    }
    if (header.empty()) {
      header = fields;
      cols.assign(header.size(), {});
      continue;
    }
    if (fields.size() != header.size())
      throw bad(std::to_string(fields.size()) + " fields, the header has " + std::to_string(header.size()) + " (truncated file?)");
    for (size_t c = 0; c < fields.size(); ++c) cols[c].push_back(number(fields[c], "column " + header[c]));
  }
  if (!have_schema) throw IoError(source + ": not a dustcake table (no '# schema:' line)");
  if (header.empty()) throw IoError(source + ": no header line");
  std::vector<double> rho, alpha;
  bool have_phi = false;
  for (size_t c = 0; c < header.size(); ++c) {
    const auto [name, unit] = split_unit(header[c]);
    if (name == "phi") {
      t.phi = cols[c];
      have_phi = true;
    } else if (name == "rho") rho = cols[c];
    else if (name == "alpha") alpha = cols[c];
    else if (ends_with(name, "_sigma")) quantity(name.substr(0, name.size() - 6)).sigma = cols[c];
    else if (ends_with(name, "_flag")) {
      auto& q = quantity(name.substr(0, name.size() - 5));
      for (double v : cols[c]) {
        if (!(v >= 0 && v <= 3 && v == std::floor(v))) throw IoError(source + ": column " + name + " value " + format_exact(v) + "; allowed: 0..3");
        q.flags.push_back(static_cast<std::uint8_t>(v));
      }
    } else if (schema_major_of(t.schema_version_read) >= 2 && ends_with(name, "_bound")) {
      auto& q = quantity(name.substr(0, name.size() - 6));
      for (double v : cols[c]) {
        if (!(v >= 0 && v <= 2 && v == std::floor(v))) throw IoError(source + ": column " + name + " value " + format_exact(v) + "; allowed: 0..2");
        q.bounds.push_back(static_cast<std::uint8_t>(v));
      }
    } else {
      auto& q = quantity(name);
      q.values = cols[c];
      q.unit = unit;
    }
  }
  if (!have_phi) throw IoError(source + ": no phi column");
  if (rho.size() != t.phi.size() || alpha.size() != t.phi.size()) throw IoError(source + ": rho and alpha columns are required");
  for (const auto& q : t.quantities)
    if (q.values.empty()) throw IoError(source + ": quantity " + q.name + " has metadata but no column");
  // Covariance: the CSV carries only the diagonal (sigma^2).
  for (size_t fi = 0; fi < t.fits.size(); ++fi) {
    auto& f = t.fits[fi];
    const size_t n = f.parameters.size();
    f.covariance.assign(n * n, 0.0);
    for (size_t i = 0; i < n && fi < fit_sigmas.size() && i < fit_sigmas[fi].size(); ++i)
      f.covariance[i * n + i] = fit_sigmas[fi][i] * fit_sigmas[fi][i];
  }
  migrate_from_schema1(t);
  t.validate();
  // rho and alpha are redundant; they must agree with phi (checked after phi itself is known good).
  for (size_t i = 0; i < t.phi.size(); ++i) {
    const double rr = t.phi[i] * t.material.matrix_density, aa = 1.0 / t.phi[i];
    if (!(std::fabs(rho[i] - rr) <= 1e-12 * std::fabs(rr)))
      throw InputError("rho[" + std::to_string(i) + "]", format_number(rho[i]), "phi * matrix_density = " + format_number(rr));
    if (!(std::fabs(alpha[i] - aa) <= 1e-12 * std::fabs(aa)))
      throw InputError("alpha[" + std::to_string(i) + "]", format_number(alpha[i]), "1 / phi = " + format_number(aa));
  }
  return t;
}

Table read_csv(const std::string& path) { return from_csv(io::read_file(path), path); }

}  // namespace dustcake::tables
