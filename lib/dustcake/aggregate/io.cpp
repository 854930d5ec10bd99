// Aggregate validation and the extended-XYZ format (layout in io.hpp).
#include "dustcake/aggregate/io.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::aggregate {

void validate(const Aggregate& a, const std::string& where) {
  auto fail = [&](const std::string& what) { throw IoError(where + ": " + what); };
  const std::size_t n = a.size();
  if (a.radius.size() != n) fail(std::to_string(a.radius.size()) + " radii for " + std::to_string(n) + " grains");
  if (a.material.size() != n) fail(std::to_string(a.material.size()) + " material indices for " + std::to_string(n) + " grains");
  if (n > 0 && a.materials.empty()) fail("no material names");
  for (std::size_t i = 0; i < n; ++i) {
    if (!a.position[i].allFinite()) fail("grain " + std::to_string(i) + " has a non-finite position");
    if (!(a.radius[i] > 0) || !std::isfinite(a.radius[i]))
      fail("grain " + std::to_string(i) + " has radius " + format_number(a.radius[i]) + " m (must be > 0)");
    if (a.material[i] < 0 || static_cast<std::size_t>(a.material[i]) >= a.materials.size())
      fail("grain " + std::to_string(i) + " has material index " + std::to_string(a.material[i]) + " (have " +
           std::to_string(a.materials.size()) + " materials)");
  }
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const auto [i, j] = a.contacts[c];
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n || static_cast<std::size_t>(j) >= n || i >= j)
      fail("contact " + std::to_string(c) + " = (" + std::to_string(i) + ", " + std::to_string(j) +
           ") (need 0 <= i < j < " + std::to_string(n) + ")");
  }
  const std::size_t m = a.contacts.size();
  const bool none = a.contact_n1.empty() && a.contact_n2.empty() && a.contact_twist.empty();
  if (!none && (a.contact_n1.size() != m || a.contact_n2.size() != m || a.contact_twist.size() != m))
    fail("contact state (n1, n2, twist) must be empty or have one entry per contact (" + std::to_string(m) + ")");
  for (std::size_t c = 0; c < a.contact_n1.size(); ++c)
    if (!a.contact_n1[c].allFinite() || !a.contact_n2[c].allFinite() || !std::isfinite(a.contact_twist[c]))
      fail("contact " + std::to_string(c) + " has a non-finite state");
  for (int i : a.substrate_contacts)
    if (i < 0 || static_cast<std::size_t>(i) >= n) fail("substrate contact grain " + std::to_string(i) + " out of range");
  for (int k = 0; k < 3; ++k)
    if (a.periodic[static_cast<std::size_t>(k)] && !(a.box_hi[k] > a.box_lo[k]))
      fail("periodic axis " + std::to_string(k) + " has an empty box");
  if (!a.box_lo.allFinite() || !a.box_hi.allFinite()) fail("non-finite box");
  if (!a.cut.kind.empty() && a.cut.kind != "cylinder" && a.cut.kind != "box") fail("unknown cut kind '" + a.cut.kind + "'");
}

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Splits the XYZ header line into key=value pairs (values may be double-quoted).
std::vector<std::pair<std::string, std::string>> parse_header(const std::string& line, const std::string& where) {
  std::vector<std::pair<std::string, std::string>> kv;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t k0 = i;
    while (i < line.size() && line[i] != '=' && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::string key = line.substr(k0, i - k0), value;
    if (i < line.size() && line[i] == '=') {
      ++i;
      if (i < line.size() && line[i] == '"') {
        const std::size_t e = line.find('"', i + 1);
        if (e == std::string::npos) throw IoError(where + ": unterminated quote in the header line");
        value = line.substr(i + 1, e - i - 1);
        i = e + 1;
      } else {
        const std::size_t v0 = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        value = line.substr(v0, i - v0);
      }
    }
    kv.emplace_back(key, value);
  }
  return kv;
}

double parse_double(const std::string& s, const std::string& where) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v)) throw IoError(where + ": '" + s + "' is not a finite number");
  return v;
}

}  // namespace

void GrainFields::check(std::size_t grains) const {
  auto name_ok = [](const std::string& n) {
    if (n.empty()) return false;
    for (char c : n)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
    return true;
  };
  for (const auto& [n, v] : scalars) {
    if (!name_ok(n)) throw InputError("grain field name", "'" + n + "'", "letters, digits and _");
    if (v.size() != grains) throw InputError("grain field " + n, std::to_string(v.size()) + " values", std::to_string(grains) + " (one per grain)");
  }
  for (const auto& [n, v] : vectors) {
    if (!name_ok(n)) throw InputError("grain field name", "'" + n + "'", "letters, digits and _");
    if (v.size() != grains) throw InputError("grain field " + n, std::to_string(v.size()) + " values", std::to_string(grains) + " (one per grain)");
  }
}

std::string to_xyz(const Aggregate& a) { return to_xyz(a, GrainFields{}); }

std::string to_xyz(const Aggregate& a, const GrainFields& fields) {
  validate(a, "aggregate to write as XYZ");
  fields.check(a.size());
  std::vector<int> coord(a.size(), 0);
  for (const auto& [i, j] : a.contacts) {
    ++coord[static_cast<std::size_t>(i)];
    ++coord[static_cast<std::size_t>(j)];
  }
  // Lattice: the periodic box, or else the grains' bounding box padded by the largest radius.
  Eigen::Vector3d lo = a.box_lo, hi = a.box_hi;
  if (!a.any_periodic() && a.size() > 0) {
    double rmax = 0;
    for (double r : a.radius) rmax = std::max(rmax, r);
    lo = a.position[0];
    hi = a.position[0];
    for (const auto& p : a.position) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo.array() -= rmax;
    hi.array() += rmax;
  }
  std::ostringstream os;
  os << a.size() << "\n";
  os << "Lattice=\"" << num(hi.x() - lo.x()) << " 0 0 0 " << num(hi.y() - lo.y()) << " 0 0 0 " << num(hi.z() - lo.z())
     << "\" Origin=\"" << num(lo.x()) << " " << num(lo.y()) << " " << num(lo.z()) << "\" pbc=\""
     << (a.periodic[0] ? 'T' : 'F') << " " << (a.periodic[1] ? 'T' : 'F') << " " << (a.periodic[2] ? 'T' : 'F')
     << "\" Properties=species:S:1:pos:R:3:radius:R:1:material:I:1:coordination:I:1";
  for (const auto& f : fields.scalars) os << ":" << f.first << ":R:1";
  for (const auto& f : fields.vectors) os << ":" << f.first << ":R:3";
  os << " dustcake_format=aggregate-xyz-1";
  if (std::isfinite(fields.time)) os << " Time=" << num(fields.time);
  os << " materials=\"";
  for (std::size_t k = 0; k < a.materials.size(); ++k) os << (k ? "," : "") << a.materials[k];
  os << "\"";
  for (const char* key : {"builder", "seed"}) {
    const std::string v = a.provenance_value(key);
    if (!v.empty()) os << " " << key << "=\"" << v << "\"";
  }
  os << "\n";
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& p = a.position[i];
    os << a.materials[static_cast<std::size_t>(a.material[i])] << " " << num(p.x()) << " " << num(p.y()) << " "
       << num(p.z()) << " " << num(a.radius[i]) << " " << a.material[i] << " " << coord[i];
    for (const auto& f : fields.scalars) os << " " << num(f.second[i]);
    for (const auto& f : fields.vectors) os << " " << num(f.second[i].x()) << " " << num(f.second[i].y()) << " " << num(f.second[i].z());
    os << "\n";
  }
  return os.str();
}

void write_xyz(const Aggregate& a, const std::string& path) { io::write_file_atomic(path, to_xyz(a)); }

Aggregate xyz_from_string(const std::string& text, const std::string& where) {
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line)) throw IoError(where + ": empty file");
  std::size_t n = 0;
  {
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(line, &used);
    } catch (...) {
      v = -1;
    }
    while (used < line.size() && std::isspace(static_cast<unsigned char>(line[used]))) ++used;
    if (v < 0 || used != line.size()) throw IoError(where + ": first line must be the number of grains, got '" + line + "'");
    n = static_cast<std::size_t>(v);
  }
  if (!std::getline(is, line)) throw IoError(where + ": missing header line");
  const auto kv = parse_header(line, where);
  auto get = [&](const std::string& key) -> const std::string* {
    for (const auto& [k, v] : kv)
      if (k == key) return &v;
    return nullptr;
  };
  const std::string* props = get("Properties");
  if (!props) throw IoError(where + ": header has no Properties=...");
  // Column layout from Properties (name:type:count triples).
  int col_pos = -1, col_r = -1, col_mat = -1, ncols = 0;
  {
    std::vector<std::string> f;
    std::stringstream ps(*props);
    std::string tok;
    while (std::getline(ps, tok, ':')) f.push_back(tok);
    if (f.size() % 3 != 0) throw IoError(where + ": malformed Properties '" + *props + "'");
    for (std::size_t k = 0; k < f.size(); k += 3) {
      const int cnt = std::atoi(f[k + 2].c_str());
      if (cnt <= 0) throw IoError(where + ": malformed Properties '" + *props + "'");
      if (f[k] == "pos" && cnt == 3) col_pos = ncols;
      if (f[k] == "radius" && cnt == 1) col_r = ncols;
      if (f[k] == "material" && cnt == 1) col_mat = ncols;
      ncols += cnt;
    }
  }
  if (col_pos < 0 || col_r < 0) throw IoError(where + ": Properties must contain pos:R:3 and radius:R:1");
  Aggregate a;
  if (const auto* mats = get("materials")) {
    std::stringstream ms(*mats);
    std::string tok;
    while (std::getline(ms, tok, ',')) a.materials.push_back(tok);
  }
  if (a.materials.empty()) a.materials = {"silica-pd08"};
  if (const auto* pbc = get("pbc")) {
    std::stringstream ps(*pbc);
    for (int k = 0; k < 3; ++k) {
      std::string t;
      ps >> t;
      a.periodic[static_cast<std::size_t>(k)] = t == "T";
    }
  }
  if (a.any_periodic()) {
    const auto* lat = get("Lattice");
    if (!lat) throw IoError(where + ": periodic (pbc) file without Lattice");
    std::stringstream ls(*lat);
    double L[9];
    for (double& v : L) {
      std::string t;
      if (!(ls >> t)) throw IoError(where + ": Lattice must have 9 numbers");
      v = parse_double(t, where);
    }
    if (L[1] != 0 || L[2] != 0 || L[3] != 0 || L[5] != 0 || L[6] != 0 || L[7] != 0)
      throw IoError(where + ": only orthogonal (diagonal) periodic lattices are supported");
    Eigen::Vector3d o(0, 0, 0);
    if (const auto* org = get("Origin")) {
      std::stringstream os2(*org);
      for (int k = 0; k < 3; ++k) {
        std::string t;
        if (!(os2 >> t)) throw IoError(where + ": Origin must have 3 numbers");
        o[k] = parse_double(t, where);
      }
    }
    a.box_lo = o;
    a.box_hi = o + Eigen::Vector3d(L[0], L[4], L[8]);
  }
  for (const char* key : {"builder", "seed"})
    if (const auto* v = get(key)) a.provenance.emplace_back(key, *v);
  a.provenance.emplace_back("source", "xyz");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::getline(is, line)) throw IoError(where + ": expected " + std::to_string(n) + " grain lines, found " + std::to_string(i));
    std::stringstream ls(line);
    std::vector<std::string> f;
    std::string t;
    while (ls >> t) f.push_back(t);
    if (static_cast<int>(f.size()) < ncols)
      throw IoError(where + ": line " + std::to_string(i + 3) + " has " + std::to_string(f.size()) + " columns, expected " + std::to_string(ncols));
    const std::string at = where + " line " + std::to_string(i + 3);
    a.position.emplace_back(parse_double(f[static_cast<std::size_t>(col_pos)], at), parse_double(f[static_cast<std::size_t>(col_pos + 1)], at),
                            parse_double(f[static_cast<std::size_t>(col_pos + 2)], at));
    a.radius.push_back(parse_double(f[static_cast<std::size_t>(col_r)], at));
    a.material.push_back(col_mat >= 0 ? static_cast<int>(parse_double(f[static_cast<std::size_t>(col_mat)], at)) : 0);
  }
  validate(a, where);
  a.contacts = touching_pairs(a);
  return a;
}

Aggregate read_xyz(const std::string& path) { return xyz_from_string(io::read_file(path), "'" + path + "'"); }

Aggregate read_aggregate(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".h5") || ends(".hdf5")) return read_hdf5(path);
  if (ends(".xyz") || ends(".extxyz")) return read_xyz(path);
  throw IoError("'" + path + "': unknown aggregate file type (use .h5/.hdf5 or .xyz/.extxyz)");
}

}  // namespace dustcake::aggregate
