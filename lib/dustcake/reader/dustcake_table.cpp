// Compiled loader of the dustcake SPH table reader: HDF5 (C API) and CSV files of schema
// porous-aggregate-table 2.x and 1.x -> one flat buffer + views, evaluated by evaluator.hpp. 1.x files are read
// with their tensile_strength and shear_strength under the 2.x names tensile_strength_isotropic and
// shear_strength_von_mises (what those 1.x quantities were), as the library's readers do.
// Depends on HDF5 only. Exceptions are used inside the loader and never cross the C interface.
#include "dustcake/reader/dustcake_table.h"

#include <hdf5.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dustcake/reader/evaluator.hpp"
#include "dustcake/reader/hdf5_precheck.hpp"
#include "dustcake/reader/seal.hpp"
#include "dustcake/reader/text.hpp"

#ifndef DUSTCAKE_READER_VERSION
#define DUSTCAKE_READER_VERSION "0.0.0"
#endif

struct dustcake_table {
  std::vector<double> buffer;
  std::vector<dustcake_quantity_view> views;
  std::vector<std::string> names, units;
  std::vector<double> phi;  // copy of the grid for dustcake_table_grid
  std::vector<std::vector<unsigned char>> bounds;  // per quantity: <q>_bound codes (empty: none)
  double rho_s = 0.0;
  std::string material, generator, schema_version, initial_structure;
  int checksum = 0;  // 1: the content seal was verified; 0: the file has none (older file, CSV)
};

namespace {

struct LoadError {
  int code;
  std::string msg;
};
[[noreturn]] void fail(int code, std::string msg) { throw LoadError{code, std::move(msg)}; }

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ---- raw table as read from either format ----------------------------------------------------------
struct RawQuantity {
  std::string name, units, interpolation = "", below = "", above = "";
  double valid_lo = NAN, valid_hi = NAN;
  bool has_valid = false;
  std::vector<double> values, sigma;
  std::vector<int> flags, bounds;
};
struct RawTable {
  std::string schema, schema_version, material, generator, preparation, initial_structure;
  double rho_s = NAN;
  bool has_rho_s = false;
  std::vector<double> phi, rho, alpha;
  std::vector<RawQuantity> q;
};

bool ends_with(const std::string& s, const char* suf) {
  const size_t n = std::strlen(suf);
  return s.size() >= n && s.compare(s.size() - n, n, suf) == 0;
}

int interp_code(const std::string& where, const std::string& s) {
  if (s == "pchip_loglog") return DUSTCAKE_INTERP_PCHIP_LOGLOG;
  if (s == "linear_loglog") return DUSTCAKE_INTERP_LINEAR_LOGLOG;
  if (s == "pchip_linear") return DUSTCAKE_INTERP_PCHIP_LINEAR;
  if (s == "linear") return DUSTCAKE_INTERP_LINEAR;
  fail(DUSTCAKE_ERR_FORMAT, where + ": interpolation '" + s +
                                "' unknown (allowed: pchip_loglog, linear_loglog, pchip_linear, linear)");
}
int policy_code(const std::string& where, const std::string& s) {
  if (s == "clamp") return DUSTCAKE_POLICY_CLAMP;
  if (s == "extrapolate_loglog") return DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG;
  if (s == "inf") return DUSTCAKE_POLICY_INF;
  if (s == "error") return DUSTCAKE_POLICY_ERROR;
  fail(DUSTCAKE_ERR_FORMAT, where + ": range policy '" + s + "' unknown (allowed: clamp, extrapolate_loglog, inf, error)");
}

/// Quantities that must be > 0 everywhere (load rules, docs/table-format.md sec. 4).
bool must_be_positive(const std::string& name) {
  return name == "compressive_strength" || name == "bulk_modulus" || name.rfind("sound_speed", 0) == 0;
}

void check_finite(const std::string& where, const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) fail(DUSTCAKE_ERR_NONFINITE, where + ": non-finite value " + num(v[i]) + " at index " + std::to_string(i));
}

/// Major version of "MAJOR.MINOR.PATCH", -1 if malformed.
long schema_major(const std::string& v) {
  char* end = nullptr;
  const long major = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || end == v.c_str() || *end != '.' || major < 0) return -1;
  return major;
}

/// 1.x -> 2.x names (as tables::migrate_from_schema1): the 1.x tensile_strength was the isotropic-expansion
/// probe, the 1.x shear_strength was sqrt(T Sigma); the initial structure comes from /material preparation.
void migrate_schema1(RawTable& raw) {
  const char* renames[2][2] = {{"tensile_strength", "tensile_strength_isotropic"},
                               {"shear_strength", "shear_strength_von_mises"}};
  for (const auto& rn : renames) {
    bool taken = false;
    for (const auto& q : raw.q) taken = taken || q.name == rn[1];
    if (taken) continue;
    for (auto& q : raw.q)
      if (q.name == rn[0]) q.name = rn[1];
  }
  if (raw.initial_structure.empty()) {
    std::string p;
    for (char c : raw.preparation) p += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (p == "rbd" || p == "bpca" || p == "bcca") raw.initial_structure = p;
  }
}

/// Load rules shared by both formats; fills the table.
void build(RawTable& raw, dustcake_table& t) {
  if (raw.schema != DUSTCAKE_TABLE_SCHEMA)
    fail(DUSTCAKE_ERR_SCHEMA, "schema is '" + raw.schema + "', expected '" DUSTCAKE_TABLE_SCHEMA "'");
  {
    const std::string& v = raw.schema_version;
    const long major = schema_major(v);
    if (major < 0) fail(DUSTCAKE_ERR_SCHEMA_VERSION, "schema_version '" + v + "' is not MAJOR.MINOR.PATCH");
    if (major < DUSTCAKE_TABLE_SCHEMA_MAJOR_MIN || major > DUSTCAKE_TABLE_SCHEMA_MAJOR)
      fail(DUSTCAKE_ERR_SCHEMA_VERSION, "schema_version " + v + " is not supported by this reader (major version " +
                                            std::to_string(DUSTCAKE_TABLE_SCHEMA_MAJOR_MIN) + " to " +
                                            std::to_string(DUSTCAKE_TABLE_SCHEMA_MAJOR) + " expected)");
    if (major == 1) migrate_schema1(raw);
  }
  if (!raw.has_rho_s) fail(DUSTCAKE_ERR_MISSING, "material matrix_density is missing");
  if (!(std::isfinite(raw.rho_s) && raw.rho_s > 0))
    fail(DUSTCAKE_ERR_VALUE, "material matrix_density = " + num(raw.rho_s) + " kg m-3; allowed: > 0");
  const auto& phi = raw.phi;
  const size_t n = phi.size();
  if (n < 2) fail(DUSTCAKE_ERR_GRID, "grid phi has " + std::to_string(n) + " points; at least 2 needed");
  check_finite("grid phi", phi);
  for (size_t i = 0; i < n; ++i) {
    if (!(phi[i] > 0.0 && phi[i] < 1.0))
      fail(DUSTCAKE_ERR_GRID, "grid phi[" + std::to_string(i) + "] = " + num(phi[i]) + "; allowed: 0 < phi < 1");
    if (i > 0 && !(phi[i] > phi[i - 1]))
      fail(DUSTCAKE_ERR_GRID, "grid phi not strictly increasing at index " + std::to_string(i) + " (" + num(phi[i - 1]) +
                                  " then " + num(phi[i]) + ")");
  }
  if (raw.rho.size() != n) fail(DUSTCAKE_ERR_MISSING, "grid rho missing or of size " + std::to_string(raw.rho.size()) + " (grid has " + std::to_string(n) + ")");
  if (raw.alpha.size() != n) fail(DUSTCAKE_ERR_MISSING, "grid alpha missing or of size " + std::to_string(raw.alpha.size()) + " (grid has " + std::to_string(n) + ")");
  check_finite("grid rho", raw.rho);
  check_finite("grid alpha", raw.alpha);
  for (size_t i = 0; i < n; ++i) {
    const double r = phi[i] * raw.rho_s, a = 1.0 / phi[i];
    if (std::fabs(raw.rho[i] - r) > 1e-12 * r)
      fail(DUSTCAKE_ERR_GRID, "grid rho[" + std::to_string(i) + "] = " + num(raw.rho[i]) + " differs from phi*rho_s = " + num(r));
    if (std::fabs(raw.alpha[i] - a) > 1e-12 * a)
      fail(DUSTCAKE_ERR_GRID, "grid alpha[" + std::to_string(i) + "] = " + num(raw.alpha[i]) + " differs from 1/phi = " + num(a));
  }
  if (raw.q.empty()) fail(DUSTCAKE_ERR_MISSING, "no quantities in /properties");

  // Buffer: phi, ln phi, then per quantity q, y, d (+ sigma).
  size_t total = 2 * n;
  for (const auto& q : raw.q) total += (q.sigma.empty() ? 3 : 4) * n;
  t.buffer.assign(total, 0.0);
  double* b = t.buffer.data();
  for (size_t i = 0; i < n; ++i) {
    b[i] = phi[i];
    b[n + i] = std::log(phi[i]);
  }
  size_t off = 2 * n;
  for (const auto& q : raw.q) {
    const std::string where = "quantity " + q.name;
    if (q.values.size() != n) fail(DUSTCAKE_ERR_FORMAT, where + ": " + std::to_string(q.values.size()) + " values, grid has " + std::to_string(n));
    check_finite(where, q.values);
    if (q.units.empty()) fail(DUSTCAKE_ERR_MISSING, where + ": attribute units is missing");
    if (q.interpolation.empty()) fail(DUSTCAKE_ERR_MISSING, where + ": attribute interpolation is missing");
    if (q.below.empty() || q.above.empty()) fail(DUSTCAKE_ERR_MISSING, where + ": attribute below_range/above_range is missing");
    if (!q.has_valid) fail(DUSTCAKE_ERR_MISSING, where + ": attribute valid_phi is missing");
    if (!(std::isfinite(q.valid_lo) && std::isfinite(q.valid_hi) && q.valid_lo > 0 && q.valid_lo < q.valid_hi && q.valid_hi < 1))
      fail(DUSTCAKE_ERR_VALUE, where + ": valid_phi = [" + num(q.valid_lo) + ", " + num(q.valid_hi) + "]; allowed: 0 < lo < hi < 1");
    dustcake_quantity_view v{};
    v.n = static_cast<int32_t>(n);
    v.interp = interp_code(where, q.interpolation);
    v.below = policy_code(where, q.below);
    v.above = policy_code(where, q.above);
    v.valid_lo = q.valid_lo;
    v.valid_hi = q.valid_hi;
    const bool lg = v.interp == DUSTCAKE_INTERP_PCHIP_LOGLOG || v.interp == DUSTCAKE_INTERP_LINEAR_LOGLOG;
    const bool need_pos = lg || must_be_positive(q.name) || v.below == DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG ||
                          v.above == DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG;
    for (size_t i = 0; i < n; ++i)
      if (need_pos && !(q.values[i] > 0))
        fail(DUSTCAKE_ERR_VALUE, where + ": value " + num(q.values[i]) + " at index " + std::to_string(i) + "; allowed: > 0");
    if (q.name == "compressive_strength")
      for (size_t i = 1; i < n; ++i)
        if (q.values[i] < q.values[i - 1])
          fail(DUSTCAKE_ERR_VALUE, where + ": decreasing at index " + std::to_string(i) + " (" + num(q.values[i - 1]) + " then " + num(q.values[i]) + "); it must be non-decreasing");
    if (!q.sigma.empty()) {
      if (q.sigma.size() != n) fail(DUSTCAKE_ERR_FORMAT, where + "_sigma: " + std::to_string(q.sigma.size()) + " values, grid has " + std::to_string(n));
      check_finite(where + "_sigma", q.sigma);
      for (size_t i = 0; i < n; ++i)
        if (q.sigma[i] < 0) fail(DUSTCAKE_ERR_VALUE, where + "_sigma: negative value " + num(q.sigma[i]) + " at index " + std::to_string(i));
    }
    if (!q.flags.empty()) {
      if (q.flags.size() != n) fail(DUSTCAKE_ERR_FORMAT, where + "_flag: " + std::to_string(q.flags.size()) + " values, grid has " + std::to_string(n));
      for (size_t i = 0; i < n; ++i)
        if (q.flags[i] < 0 || q.flags[i] > 3) fail(DUSTCAKE_ERR_VALUE, where + "_flag: value " + std::to_string(q.flags[i]) + " at index " + std::to_string(i) + "; allowed: 0..3");
    }
    std::vector<unsigned char> bounds;
    if (!q.bounds.empty()) {
      if (q.bounds.size() != n) fail(DUSTCAKE_ERR_FORMAT, where + "_bound: " + std::to_string(q.bounds.size()) + " values, grid has " + std::to_string(n));
      for (size_t i = 0; i < n; ++i) {
        if (q.bounds[i] < 0 || q.bounds[i] > 2) fail(DUSTCAKE_ERR_VALUE, where + "_bound: value " + std::to_string(q.bounds[i]) + " at index " + std::to_string(i) + "; allowed: 0..2");
        bounds.push_back(static_cast<unsigned char>(q.bounds[i]));
      }
    }
    v.off_phi = 0;
    v.off_q = static_cast<int64_t>(off);
    for (size_t i = 0; i < n; ++i) b[off + i] = q.values[i];
    off += n;
    if (lg) {
      v.off_x = static_cast<int64_t>(n);
      v.off_y = static_cast<int64_t>(off);
      for (size_t i = 0; i < n; ++i) b[off + i] = std::log(q.values[i]);
      off += n;
    } else {
      v.off_x = 0;
      v.off_y = v.off_q;
      off += n;  // unused slot keeps the layout uniform
    }
    v.off_d = static_cast<int64_t>(off);
    dustcake::reader::pchip_slopes(b + v.off_x, b + v.off_y, n, b + v.off_d);
    off += n;
    v.has_sigma = q.sigma.empty() ? 0 : 1;
    v.off_sigma = -1;
    if (!q.sigma.empty()) {
      v.off_sigma = static_cast<int64_t>(off);
      for (size_t i = 0; i < n; ++i) b[off + i] = q.sigma[i];
      off += n;
    }
    for (const auto& nm : t.names)
      if (nm == q.name) fail(DUSTCAKE_ERR_FORMAT, where + ": defined twice");
    t.views.push_back(v);
    t.names.push_back(q.name);
    t.units.push_back(q.units);
    t.bounds.push_back(std::move(bounds));
  }
  t.phi = phi;
  t.rho_s = raw.rho_s;
  t.material = raw.material;
  t.generator = raw.generator;
  t.schema_version = raw.schema_version;
  if (!raw.initial_structure.empty() && raw.initial_structure != "rbd" && raw.initial_structure != "bpca" &&
      raw.initial_structure != "bcca")
    fail(DUSTCAKE_ERR_FORMAT, "initial structure '" + raw.initial_structure + "' unknown (allowed: rbd, bpca, bcca)");
  t.initial_structure = raw.initial_structure;
}

// ---- HDF5 -----------------------------------------------------------------------------------------
struct H {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  H(const H&) = delete;
  H& operator=(const H&) = delete;
  ~H() {
    if (id >= 0 && close) close(id);
  }
  bool ok() const { return id >= 0; }
};

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

std::string read_string_attr(hid_t obj, const std::string& where, const char* name, bool required = true) {
  if (!has_attr(obj, name)) {
    if (required) fail(DUSTCAKE_ERR_MISSING, where + ": attribute " + name + " is missing");
    return "";
  }
  H a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " cannot be opened");
  H type(H5Aget_type(a.id), H5Tclose);
  H space(H5Aget_space(a.id), H5Sclose);
  if (H5Tget_class(type.id) != H5T_STRING || H5Sget_simple_extent_npoints(space.id) != 1)
    fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " is not a scalar string");
  if (H5Tis_variable_str(type.id) > 0) {
    // HDF5 converts no strings between character sets: read in the file's (dustcake writes UTF-8).
    const H5T_cset_t cset = H5Tget_cset(type.id);
    if (cset != H5T_CSET_ASCII && cset != H5T_CSET_UTF8) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " has an unknown character set");
    H mem(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!mem.ok() || H5Tset_size(mem.id, H5T_VARIABLE) < 0 || H5Tset_cset(mem.id, cset) < 0)
      fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + ": no string type");
    char* s = nullptr;
    if (H5Aread(a.id, mem.id, &s) < 0) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " unreadable");
    std::string r = s ? s : "";
    H5free_memory(s);
    return r;
  }
  const size_t size = H5Tget_size(type.id);
  if (size == 0 || size > (1u << 24)) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " has a bad size");
  std::vector<char> buf(size + 1, '\0');
  H mem(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!mem.ok() || H5Tset_size(mem.id, size + 1) < 0 || H5Tset_strpad(mem.id, H5T_STR_NULLTERM) < 0)
    fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + ": no string type");
  if (H5Aread(a.id, mem.id, buf.data()) < 0) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " unreadable");
  return std::string(buf.data());
}

std::vector<double> read_double_attr(hid_t obj, const std::string& where, const char* name, size_t expect) {
  if (!has_attr(obj, name)) fail(DUSTCAKE_ERR_MISSING, where + ": attribute " + name + " is missing");
  H a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " cannot be opened");
  H type(H5Aget_type(a.id), H5Tclose);
  H space(H5Aget_space(a.id), H5Sclose);
  const hssize_t np = H5Sget_simple_extent_npoints(space.id);
  if (H5Tget_class(type.id) != H5T_FLOAT || H5Tget_size(type.id) != 8 || np != static_cast<hssize_t>(expect))
    fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " must be " + std::to_string(expect) + " float64 value(s)");
  std::vector<double> v(expect);
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, v.data()) < 0) fail(DUSTCAKE_ERR_FORMAT, where + ": attribute " + name + " unreadable");
  return v;
}

/// 1-D dataset as doubles (or ints for flags); `cls` is the required type class.
template <class T>
std::vector<T> read_vector(hid_t file, const std::string& path, H5T_class_t cls, hid_t memtype) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) fail(DUSTCAKE_ERR_MISSING, "dataset " + path + " is missing");
  H d(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) fail(DUSTCAKE_ERR_FORMAT, path + " is not a dataset");
  H type(H5Dget_type(d.id), H5Tclose);
  H space(H5Dget_space(d.id), H5Sclose);
  if (H5Tget_class(type.id) != cls) fail(DUSTCAKE_ERR_FORMAT, "dataset " + path + " has the wrong type class");
  // float64 (schema) / integers up to 64 bit: also guards against corrupt type sizes (which make HDF5's
  // conversion loop for seconds).
  const size_t tsize = H5Tget_size(type.id);
  if (cls == H5T_FLOAT ? tsize != 8 : (tsize == 0 || tsize > 8))
    fail(DUSTCAKE_ERR_FORMAT, "dataset " + path + " has an element size of " + std::to_string(tsize) + " bytes (float64 expected)");
  if (H5Sget_simple_extent_ndims(space.id) != 1) fail(DUSTCAKE_ERR_FORMAT, "dataset " + path + " is not 1-D");
  const hssize_t np = H5Sget_simple_extent_npoints(space.id);
  if (np < 0 || np > (1 << 20)) fail(DUSTCAKE_ERR_FORMAT, "dataset " + path + " has a bad size");
  std::vector<T> v(static_cast<size_t>(np));
  if (np > 0 && H5Dread(d.id, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(DUSTCAKE_ERR_IO, "dataset " + path + " cannot be read (truncated or corrupt file?)");
  return v;
}

herr_t collect_names(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

/// Parses an HDF5 file image (the file's bytes, already checked against its seal when it has one) through
/// the core driver, so HDF5 reads exactly the verified bytes.
void read_hdf5(const std::string& bytes, RawTable& raw) {
  H fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok()) fail(DUSTCAKE_ERR_IO, "HDF5 property list");
  // CLOSE_STRONG: closing the file closes every object in it, even after errors in a corrupt file.
  if (H5Pset_fclose_degree(fapl.id, H5F_CLOSE_STRONG) < 0 || H5Pset_fapl_core(fapl.id, 1 << 16, 0) < 0 ||
      H5Pset_file_image(fapl.id, const_cast<char*>(bytes.data()), bytes.size()) < 0)
    fail(DUSTCAKE_ERR_IO, "cannot hand the file image to HDF5");
  static unsigned long counter = 0;  // a distinct name per open (under g_open_mutex)
  const std::string name = "dustcake_table-image-" + std::to_string(++counter);
  H f(H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.id), H5Fclose);
  if (!f.ok()) fail(DUSTCAKE_ERR_IO, "cannot be opened as HDF5 (truncated or corrupt?)");
  H root(H5Gopen2(f.id, "/", H5P_DEFAULT), H5Gclose);
  raw.schema = read_string_attr(root.id, "/", "schema");
  raw.schema_version = read_string_attr(root.id, "/", "schema_version");
  if (raw.schema != DUSTCAKE_TABLE_SCHEMA) return;  // build() reports it
  raw.generator = read_string_attr(root.id, "/", "generator", false);
  if (H5Lexists(f.id, "/material", H5P_DEFAULT) <= 0) fail(DUSTCAKE_ERR_MISSING, "group /material is missing");
  H mat(H5Gopen2(f.id, "/material", H5P_DEFAULT), H5Gclose);
  if (!mat.ok()) fail(DUSTCAKE_ERR_FORMAT, "/material is not a group");
  raw.material = read_string_attr(mat.id, "/material", "name", false);
  raw.preparation = read_string_attr(mat.id, "/material", "preparation", false);
  if (H5Lexists(f.id, "/initial", H5P_DEFAULT) > 0) {
    H ini(H5Gopen2(f.id, "/initial", H5P_DEFAULT), H5Gclose);
    if (!ini.ok()) fail(DUSTCAKE_ERR_FORMAT, "/initial is not a group");
    raw.initial_structure = read_string_attr(ini.id, "/initial", "structure");
  }
  raw.rho_s = read_double_attr(mat.id, "/material", "matrix_density", 1)[0];
  raw.has_rho_s = true;
  if (H5Lexists(f.id, "/grid", H5P_DEFAULT) <= 0) fail(DUSTCAKE_ERR_MISSING, "group /grid is missing");
  raw.phi = read_vector<double>(f.id, "/grid/phi", H5T_FLOAT, H5T_NATIVE_DOUBLE);
  raw.rho = read_vector<double>(f.id, "/grid/rho", H5T_FLOAT, H5T_NATIVE_DOUBLE);
  raw.alpha = read_vector<double>(f.id, "/grid/alpha", H5T_FLOAT, H5T_NATIVE_DOUBLE);
  if (H5Lexists(f.id, "/properties", H5P_DEFAULT) <= 0) fail(DUSTCAKE_ERR_MISSING, "group /properties is missing");
  H props(H5Gopen2(f.id, "/properties", H5P_DEFAULT), H5Gclose);
  if (!props.ok()) fail(DUSTCAKE_ERR_FORMAT, "/properties is not a group");
  std::vector<std::string> names;
  hsize_t idx = 0;
  // File order when the writer tracked creation order (dustcake does), else alphabetical.
  if (H5Literate(props.id, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_names, &names) < 0) {
    names.clear();
    idx = 0;
    if (H5Literate(props.id, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_names, &names) < 0)
      fail(DUSTCAKE_ERR_FORMAT, "/properties cannot be listed");
  }
  auto has = [&](const std::string& n) {
    for (const auto& s : names)
      if (s == n) return true;
    return false;
  };
  const bool v2 = schema_major(raw.schema_version) >= 2;  // `_bound` is a reserved suffix from 2.0 on
  for (const auto& n : names) {
    if (ends_with(n, "_sigma") || ends_with(n, "_flag") || (v2 && ends_with(n, "_bound"))) {
      const std::string base = n.substr(0, n.rfind('_'));
      if (!has(base)) fail(DUSTCAKE_ERR_FORMAT, "dataset /properties/" + n + " has no quantity " + base);
      continue;
    }
    RawQuantity q;
    q.name = n;
    const std::string p = "/properties/" + n;
    q.values = read_vector<double>(f.id, p, H5T_FLOAT, H5T_NATIVE_DOUBLE);
    H d(H5Dopen2(f.id, p.c_str(), H5P_DEFAULT), H5Dclose);
    q.units = read_string_attr(d.id, p, "units");
    q.interpolation = read_string_attr(d.id, p, "interpolation");
    q.below = read_string_attr(d.id, p, "below_range");
    q.above = read_string_attr(d.id, p, "above_range");
    const auto vr = read_double_attr(d.id, p, "valid_phi", 2);
    q.valid_lo = vr[0];
    q.valid_hi = vr[1];
    q.has_valid = true;
    if (has(n + "_sigma")) q.sigma = read_vector<double>(f.id, p + "_sigma", H5T_FLOAT, H5T_NATIVE_DOUBLE);
    if (has(n + "_flag")) q.flags = read_vector<int>(f.id, p + "_flag", H5T_INTEGER, H5T_NATIVE_INT);
    if (v2 && has(n + "_bound")) q.bounds = read_vector<int>(f.id, p + "_bound", H5T_INTEGER, H5T_NATIVE_INT);
    raw.q.push_back(std::move(q));
  }
}

// ---- CSV ------------------------------------------------------------------------------------------
std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}
double parse_double(const std::string& s, const std::string& where) {
  const std::string t = trim(s);
  if (t.empty()) fail(DUSTCAKE_ERR_FORMAT, where + ": empty number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (*end != '\0') fail(DUSTCAKE_ERR_FORMAT, where + ": '" + t + "' is not a number");
  return v;
}
/// "name[unit]" -> (name, unit)
std::pair<std::string, std::string> split_unit(const std::string& col) {
  const auto lb = col.find('[');
  if (lb == std::string::npos || col.back() != ']') return {trim(col), ""};
  return {trim(col.substr(0, lb)), col.substr(lb + 1, col.size() - lb - 2)};
}

void read_csv(const std::string& text, RawTable& raw) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<double>> cols;
  size_t lineno = 0;
  auto quantity = [&](const std::string& name) -> RawQuantity& {
    for (auto& q : raw.q)
      if (q.name == name) return q;
    raw.q.push_back(RawQuantity{});
    raw.q.back().name = name;
    return raw.q.back();
  };
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = "CSV line " + std::to_string(lineno);
    if (trim(line).empty()) continue;
    if (line[0] == '#') {
      const std::string body = line.substr(1);
      const auto colon = body.find(": ");
      if (colon == std::string::npos) continue;  // free comment
      const auto [key, unit] = split_unit(trim(body.substr(0, colon)));
      const std::string val = trim(body.substr(colon + 2));
      if (key == "schema") {
        const auto sp = val.rfind(' ');
        raw.schema = sp == std::string::npos ? val : val.substr(0, sp);
        raw.schema_version = sp == std::string::npos ? "" : val.substr(sp + 1);
      } else if (key == "generator") {
        raw.generator = val;
      } else if (key == "material.name") {
        raw.material = val;
      } else if (key == "material.preparation") {
        raw.preparation = val;
      } else if (key == "initial.structure") {
        raw.initial_structure = val;
      } else if (key == "material.matrix_density") {
        raw.rho_s = parse_double(val, where + " (material.matrix_density)");
        raw.has_rho_s = true;
      } else if (key.rfind("quantity.", 0) == 0) {
        const std::string rest = key.substr(9);
        const auto dot = rest.rfind('.');
        if (dot == std::string::npos) continue;
        RawQuantity& q = quantity(rest.substr(0, dot));
        const std::string attr = rest.substr(dot + 1);
        if (attr == "interpolation") q.interpolation = val;
        else if (attr == "below_range") q.below = val;
        else if (attr == "above_range") q.above = val;
        else if (attr == "valid_phi") {
          std::istringstream vs(val);
          std::string a, b;
          vs >> a >> b;
          q.valid_lo = parse_double(a, where + " (valid_phi)");
          q.valid_hi = parse_double(b, where + " (valid_phi)");
          q.has_valid = true;
        }
      }
      continue;
    }
    std::vector<std::string> fields;
    {
      std::string f;
      std::istringstream ls(line);
      while (std::getline(ls, f, ',')) fields.push_back(trim(f));
      if (!line.empty() && line.back() == ',') fields.emplace_back();
    }
    if (header.empty()) {
      header = fields;
      cols.assign(header.size(), {});
      continue;
    }
    if (fields.size() != header.size())
      fail(DUSTCAKE_ERR_FORMAT, where + ": " + std::to_string(fields.size()) + " fields, header has " + std::to_string(header.size()) + " (truncated file?)");
    for (size_t c = 0; c < fields.size(); ++c) cols[c].push_back(parse_double(fields[c], where + " column " + header[c]));
  }
  if (header.empty()) fail(DUSTCAKE_ERR_MISSING, "CSV has no header line");
  bool have_phi = false;
  for (size_t c = 0; c < header.size(); ++c) {
    const auto [name, unit] = split_unit(header[c]);
    if (name == "phi") { raw.phi = cols[c]; have_phi = true; }
    else if (name == "rho") raw.rho = cols[c];
    else if (name == "alpha") raw.alpha = cols[c];
    else if (ends_with(name, "_sigma")) quantity(name.substr(0, name.size() - 6)).sigma = cols[c];
    else if (ends_with(name, "_flag")) {
      auto& q = quantity(name.substr(0, name.size() - 5));
      for (double v : cols[c]) q.flags.push_back(v == std::floor(v) && v >= 0 && v <= 255 ? static_cast<int>(v) : -1);
    } else if (schema_major(raw.schema_version) >= 2 && ends_with(name, "_bound")) {
      auto& q = quantity(name.substr(0, name.size() - 6));
      for (double v : cols[c]) q.bounds.push_back(v == std::floor(v) && v >= 0 && v <= 255 ? static_cast<int>(v) : -1);
    } else {
      auto& q = quantity(name);
      q.values = cols[c];
      q.units = unit;
    }
  }
  if (!have_phi) fail(DUSTCAKE_ERR_MISSING, "CSV has no phi column");
  for (const auto& q : raw.q)
    if (q.values.empty() && !q.has_valid) fail(DUSTCAKE_ERR_FORMAT, "CSV quantity " + q.name + " has metadata or sigma but no column");
}

std::mutex g_open_mutex;  // serialises HDF5 use and the error-stack switch during open (not eval)
constexpr std::streamoff kMaxFileBytes = std::streamoff{1} << 30;

void set_err(int* err, int code) {
  if (err) *err = code;
}
void set_msg(char* msg, size_t size, const std::string& s) {
  if (!msg || size == 0) return;
  // Messages quote the file (names, keywords), which may be corrupt: printable UTF-8 only.
  std::snprintf(msg, size, "%s", dustcake::reader::printable(s).c_str());
}

const dustcake_quantity_view* view(const dustcake_table* t, int q) {
  if (!t || q < 0 || q >= static_cast<int>(t->views.size())) return nullptr;
  return &t->views[static_cast<size_t>(q)];
}

/// DUSTCAKE_FLAG_LOWER_BOUND / _UPPER_BOUND of quantity q at phi (q valid).
int bound_bits(const dustcake_table& t, int q, double phi) {
  const auto& b = t.bounds[static_cast<size_t>(q)];
  if (b.empty()) return 0;
  return dustcake::reader::bound_flags(t.phi.data(), b.data(), static_cast<int>(t.phi.size()), phi);
}

}  // namespace

extern "C" {

dustcake_table* dustcake_table_open_ex(const char* path, int* err, char* msg, size_t msg_size) {
  set_err(err, DUSTCAKE_OK);
  set_msg(msg, msg_size, "");
  if (!path) {
    set_err(err, DUSTCAKE_ERR_ARGUMENT);
    set_msg(msg, msg_size, "path is NULL");
    return nullptr;
  }
  try {
    auto t = std::make_unique<dustcake_table>();
    RawTable raw;
    {
      std::ifstream in(path, std::ios::binary);
      if (!in) fail(DUSTCAKE_ERR_IO, std::string("cannot open '") + path + "': " + std::strerror(errno));
      in.seekg(0, std::ios::end);
      const std::streamoff size = in.tellg();
      if (size < 0) fail(DUSTCAKE_ERR_IO, std::string("cannot read '") + path + "'");
      if (size > kMaxFileBytes) fail(DUSTCAKE_ERR_FORMAT, std::to_string(size) + " bytes; a table file is at most 1 GiB");
      in.seekg(0);
      std::string bytes(static_cast<size_t>(size), '\0');
      if (size > 0 && !in.read(&bytes[0], size)) fail(DUSTCAKE_ERR_IO, std::string("cannot read '") + path + "'");
      const auto seal = dustcake::reader::seal::check(bytes.data(), bytes.size());
      if (seal.status == dustcake::reader::seal::Status::mismatch || seal.status == dustcake::reader::seal::Status::malformed)
        fail(DUSTCAKE_ERR_CHECKSUM, "content checksum mismatch (" + seal.detail +
                                        "): the file is corrupt or was modified after dustcake wrote it");
      t->checksum = seal.status == dustcake::reader::seal::Status::verified ? 1 : 0;
      const bool hdf5 = t->checksum == 1 || dustcake::reader::seal::hdf5_signature_offset(bytes.data(), bytes.size()) >= 0;
      if (hdf5) {
        const std::string bad = dustcake::reader::hdf5_precheck::check(bytes.data(), bytes.size());
        if (!bad.empty()) fail(DUSTCAKE_ERR_FORMAT, "corrupt HDF5 file: " + bad);
        std::lock_guard<std::mutex> lock(g_open_mutex);
        H5E_auto2_t old_func = nullptr;
        void* old_data = nullptr;
        H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        try {
          read_hdf5(bytes, raw);
        } catch (...) {
          H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
          throw;
        }
        H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
      } else {
        if (bytes.rfind("# schema:", 0) != 0)
          fail(DUSTCAKE_ERR_IO, std::string("'") + path + "' is neither HDF5 nor a dustcake CSV table (no '# schema:' first line)");
        read_csv(bytes, raw);
      }
    }
    build(raw, *t);
    return t.release();
  } catch (const LoadError& e) {
    set_err(err, e.code);
    set_msg(msg, msg_size, std::string(path) + ": " + e.msg);
  } catch (const std::bad_alloc&) {
    set_err(err, DUSTCAKE_ERR_NOMEM);
    set_msg(msg, msg_size, "out of memory");
  } catch (...) {
    set_err(err, DUSTCAKE_ERR_IO);
    set_msg(msg, msg_size, std::string(path) + ": unexpected error while reading");
  }
  return nullptr;
}

dustcake_table* dustcake_table_open(const char* path, int* err) { return dustcake_table_open_ex(path, err, nullptr, 0); }

void dustcake_table_close(dustcake_table* t) { delete t; }

int dustcake_table_quantity(const dustcake_table* t, const char* name) {
  if (!t || !name) return DUSTCAKE_ERR_ARGUMENT;
  for (size_t i = 0; i < t->names.size(); ++i)
    if (t->names[i] == name) return static_cast<int>(i);
  return DUSTCAKE_ERR_UNKNOWN_QUANTITY;
}
int dustcake_table_n_quantities(const dustcake_table* t) { return t ? static_cast<int>(t->views.size()) : DUSTCAKE_ERR_ARGUMENT; }
const char* dustcake_table_quantity_name(const dustcake_table* t, int q) {
  return view(t, q) ? t->names[static_cast<size_t>(q)].c_str() : nullptr;
}
const char* dustcake_table_quantity_unit(const dustcake_table* t, int q) {
  return view(t, q) ? t->units[static_cast<size_t>(q)].c_str() : nullptr;
}
int dustcake_table_valid_range(const dustcake_table* t, int q, double* lo, double* hi) {
  const auto* v = view(t, q);
  if (!v) return t ? DUSTCAKE_ERR_UNKNOWN_QUANTITY : DUSTCAKE_ERR_ARGUMENT;
  if (lo) *lo = v->valid_lo;
  if (hi) *hi = v->valid_hi;
  return DUSTCAKE_OK;
}
int dustcake_table_grid(const dustcake_table* t, const double** phi, int* n) {
  if (!t || !phi || !n) return DUSTCAKE_ERR_ARGUMENT;
  *phi = t->phi.data();
  *n = static_cast<int>(t->phi.size());
  return DUSTCAKE_OK;
}
double dustcake_table_matrix_density(const dustcake_table* t) { return t ? t->rho_s : NAN; }
const char* dustcake_table_material(const dustcake_table* t) { return t ? t->material.c_str() : nullptr; }
const char* dustcake_table_generator(const dustcake_table* t) { return t ? t->generator.c_str() : nullptr; }
const char* dustcake_table_schema_version(const dustcake_table* t) { return t ? t->schema_version.c_str() : nullptr; }
int dustcake_table_checksum_verified(const dustcake_table* t) { return t ? t->checksum : DUSTCAKE_ERR_ARGUMENT; }
const char* dustcake_table_initial_structure(const dustcake_table* t) { return t ? t->initial_structure.c_str() : nullptr; }

int dustcake_table_eval(const dustcake_table* t, int q, double phi, double* val, double* dval) {
  if (!t || !val) return DUSTCAKE_ERR_ARGUMENT;
  const auto* v = view(t, q);
  if (!v) {
    *val = NAN;
    if (dval) *dval = NAN;
    return DUSTCAKE_ERR_UNKNOWN_QUANTITY;
  }
  const auto qv = dustcake::reader::QuantityView::from_flat(t->buffer.data(), *v);
  dustcake::reader::Result r{};
  const int rc = qv.eval(phi, r);
  *val = r.value;
  if (dval) *dval = r.dvalue;
  return rc < 0 ? rc : rc | bound_bits(*t, q, phi);
}

int dustcake_table_eval_rho(const dustcake_table* t, int q, double rho, double* val, double* dval_drho) {
  if (!t || !val) return DUSTCAKE_ERR_ARGUMENT;
  double d = 0.0;
  const int rc = dustcake_table_eval(t, q, rho / t->rho_s, val, &d);
  if (dval_drho) *dval_drho = d / t->rho_s;  // dq/drho = (dq/dphi) / rho_s
  return rc;
}

int dustcake_table_eval_n(const dustcake_table* t, int q, size_t n, const double* phi, double* val, double* dval, int* flags) {
  if (!t || (n > 0 && (!phi || !val))) return DUSTCAKE_ERR_ARGUMENT;
  const auto* v = view(t, q);
  if (!v) {
    for (size_t i = 0; i < n; ++i) {
      val[i] = NAN;
      if (dval) dval[i] = NAN;
      if (flags) flags[i] = DUSTCAKE_ERR_UNKNOWN_QUANTITY;
    }
    return DUSTCAKE_ERR_UNKNOWN_QUANTITY;
  }
  const auto qv = dustcake::reader::QuantityView::from_flat(t->buffer.data(), *v);
  int acc = 0, first_err = 0;
  for (size_t i = 0; i < n; ++i) {
    dustcake::reader::Result r{};
    int rc = qv.eval(phi[i], r);
    if (rc >= 0) rc |= bound_bits(*t, q, phi[i]);
    val[i] = r.value;
    if (dval) dval[i] = r.dvalue;
    if (flags) flags[i] = rc;
    if (rc < 0) {
      if (first_err == 0) first_err = rc;
    } else {
      acc |= rc;
    }
  }
  return first_err < 0 ? first_err : acc;
}

int dustcake_table_sigma(const dustcake_table* t, int q, double phi, double* sigma) {
  if (!t || !sigma) return DUSTCAKE_ERR_ARGUMENT;
  const auto* v = view(t, q);
  if (!v) return DUSTCAKE_ERR_UNKNOWN_QUANTITY;
  if (!v->has_sigma) {
    *sigma = NAN;
    return DUSTCAKE_ERR_NO_SIGMA;
  }
  if (!(phi > 0.0) || !std::isfinite(phi)) {
    *sigma = NAN;
    return DUSTCAKE_ERR_ARGUMENT;
  }
  *sigma = dustcake::reader::QuantityView::from_flat(t->buffer.data(), *v).sigma_at(phi);
  return DUSTCAKE_OK;
}

int dustcake_table_flat(const dustcake_table* t, const double** buffer, size_t* n_doubles,
                        const dustcake_quantity_view** views, int* n_views) {
  if (!t) return DUSTCAKE_ERR_ARGUMENT;
  if (buffer) *buffer = t->buffer.data();
  if (n_doubles) *n_doubles = t->buffer.size();
  if (views) *views = t->views.data();
  if (n_views) *n_views = static_cast<int>(t->views.size());
  return DUSTCAKE_OK;
}

const char* dustcake_strerror(int code) {
  switch (code) {
    case DUSTCAKE_OK: return "success";
    case DUSTCAKE_ERR_IO: return "file cannot be read (missing, truncated or not a table)";
    case DUSTCAKE_ERR_SCHEMA: return "not a porous-aggregate-table file";
    case DUSTCAKE_ERR_SCHEMA_VERSION: return "unsupported schema version";
    case DUSTCAKE_ERR_MISSING: return "a required group, dataset or attribute is missing";
    case DUSTCAKE_ERR_GRID: return "grid not strictly increasing in (0,1), or rho/alpha inconsistent with phi";
    case DUSTCAKE_ERR_NONFINITE: return "NaN or infinity in a dataset";
    case DUSTCAKE_ERR_VALUE: return "a value breaks a load rule";
    case DUSTCAKE_ERR_FORMAT: return "wrong type, shape or keyword in the file";
    case DUSTCAKE_ERR_UNKNOWN_QUANTITY: return "unknown quantity";
    case DUSTCAKE_ERR_OUT_OF_RANGE: return "filling factor outside the table and the range policy is 'error'";
    case DUSTCAKE_ERR_ARGUMENT: return "invalid argument (null pointer, or phi not positive and finite)";
    case DUSTCAKE_ERR_NO_SIGMA: return "the quantity has no uncertainty";
    case DUSTCAKE_ERR_NOMEM: return "out of memory";
    case DUSTCAKE_ERR_CHECKSUM: return "content checksum mismatch (file corrupt or modified after writing)";
    default:
      if (code > 0) return "out-of-range flags (not an error)";
      return "unknown error code";
  }
}

const char* dustcake_version(void) { return DUSTCAKE_READER_VERSION; }

}  // extern "C"
