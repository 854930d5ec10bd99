// HDF5 writer and reader of Table (HDF5 1.10 C API). Layout: docs/table-format.md sec. 2.
// Files are built in memory (io::h5::MemoryFile), sealed (reader/seal.hpp: SHA-256 of the content in the
// 512-byte user block) and written atomically; the reader checks the seal before HDF5 parses the bytes.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/format.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/hdf5.hpp"
#include "dustcake/io/isolate.hpp"
#include "dustcake/reader/hdf5_precheck.hpp"
#include "dustcake/reader/seal.hpp"
#include "dustcake/tables/io.hpp"

namespace dustcake::tables {

namespace {

namespace h5 = io::h5;

/// Set when an HDF5 close fails in a destructor on the success path (checked by write_hdf5/read_hdf5).
bool g_close_failed = false;

/// RAII handle. A failed close on the success path (not while unwinding) is recorded in g_close_failed.
struct H {
  hid_t id;
  herr_t (*close)(hid_t);
  H(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  H(const H&) = delete;
  H& operator=(const H&) = delete;
  ~H() {
    if (id >= 0 && close(id) < 0 && std::uncaught_exceptions() == 0) g_close_failed = true;
  }
};

hid_t check(hid_t id, const std::string& what) { return h5::check(id, what); }

// ---- writing ----
// Strings are variable-length UTF-8 (h5py reads them as str); numbers float64 / int64 / uint8 / uint64 LE.
void put_string(hid_t obj, const char* name, const std::string& v) { h5::attr_string(obj, name, v, "attribute"); }
void put_doubles(hid_t obj, const char* name, const std::vector<double>& v) {
  h5::attr_doubles(obj, name, v.data(), v.size(), "attribute", true);
}
void put_double(hid_t obj, const char* name, double v) { put_doubles(obj, name, {v}); }
void put_int(hid_t obj, const char* name, long long v) { h5::attr_int64(obj, name, v, "attribute"); }
/// A group with compact link and attribute storage (io/hdf5.hpp: checksummed object headers only).
hid_t plain_group(hid_t parent, const char* name) {
  return h5::create_group(parent, name, "group").release();
}
hid_t tracked_group(hid_t parent, const char* name) {
  H gcpl(check(H5Pcreate(H5P_GROUP_CREATE), std::string("group ") + name), H5Pclose);
  h5::set_compact_storage(gcpl.id, std::string("group ") + name);
  h5::check_status(H5Pset_link_creation_order(gcpl.id, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), std::string("group ") + name);
  h5::check_status(H5Pset_attr_creation_order(gcpl.id, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), std::string("group ") + name);
  return check(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl.id, H5P_DEFAULT), std::string("group ") + name);
}
hid_t put_dataset(hid_t parent, const std::string& name, hid_t filetype, hid_t memtype, const void* data,
                  std::vector<hsize_t> dims) {
  return h5::write_dataset(parent, name, filetype, memtype, dims, data, "dataset", true).release();
}
hid_t put_vec(hid_t parent, const std::string& name, const std::vector<double>& v) {
  return put_dataset(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), {v.size()});
}
void put_text_dataset(hid_t parent, const char* name, const std::string& v) {
  h5::write_strings(parent, name, {v}, "dataset", true).close(std::string("dataset ") + name);
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> r;
  if (s.empty()) return r;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) r.push_back(cur);
  if (!s.empty() && s.back() == sep) r.emplace_back();
  return r;
}

struct FileRef {
  hid_t id;  ///< the open (memory) file
};

void write_file(const Table& t, const FileRef& f) {
  H root(check(H5Gopen2(f.id, "/", H5P_DEFAULT), "group /"), H5Gclose);
  const auto& p = t.provenance;
  put_string(root.id, "schema", schema_name);
  put_string(root.id, "schema_version", schema_version);
  put_string(root.id, "generator", p.generator);
  put_string(root.id, "dustcake_version", p.dustcake_version);
  put_string(root.id, "git_sha", p.git_sha);
  put_string(root.id, "created_utc", p.created_utc);
  put_string(root.id, "command_line", p.command_line);
  put_string(root.id, "units_system", "SI");
  put_string(root.id, "primary_axis", "filling_factor");

  {
    H g(plain_group(f.id, "material"), H5Gclose);
    const auto& m = t.material;
    put_string(g.id, "name", m.name);
    put_double(g.id, "monomer_radius", m.monomer_radius);
    put_double(g.id, "matrix_density", m.matrix_density);
    put_double(g.id, "surface_energy", m.surface_energy);
    put_double(g.id, "youngs_modulus", m.youngs_modulus);
    put_double(g.id, "poisson_ratio", m.poisson_ratio);
    put_double(g.id, "xi_crit_rolling", m.xi_crit_rolling);
    put_string(g.id, "preparation", m.preparation);
    if (!m.description.empty()) put_string(g.id, "description", m.description);
    put_string(g.id, "references", join(m.references, "\n"));
    put_string(g.id, "units", "monomer_radius: m; matrix_density: kg m-3; surface_energy: J m-2 (per surface); "
                              "youngs_modulus: Pa; poisson_ratio: 1; xi_crit_rolling: m");
  }
  {
    H g(plain_group(f.id, "grid"), H5Gclose);
    {
      H d(put_vec(g.id, "phi", t.phi), H5Dclose);
      put_string(d.id, "units", "1");
      put_string(d.id, "spacing", t.spacing);
    }
    {
      H d(put_vec(g.id, "rho", t.rho()), H5Dclose);
      put_string(d.id, "units", "kg m-3");
    }
    {
      H d(put_vec(g.id, "alpha", t.alpha()), H5Dclose);
      put_string(d.id, "units", "1");
    }
  }
  {
    H g(tracked_group(f.id, "properties"), H5Gclose);
    for (const auto& q : t.quantities) {
      {
        H d(put_vec(g.id, q.name, q.values), H5Dclose);
        put_string(d.id, "units", q.unit);
        put_string(d.id, "symbol", q.symbol);
        put_string(d.id, "method", q.method);
        put_string(d.id, "interpolation", to_string(q.interpolation));
        put_doubles(d.id, "valid_phi", {q.valid_phi_min, q.valid_phi_max});
        put_string(d.id, "below_range", to_string(q.below));
        put_string(d.id, "above_range", to_string(q.above));
        if (!q.sign_convention.empty()) put_string(d.id, "sign_convention", q.sign_convention);
      }
      if (!q.sigma.empty()) {
        H d(put_vec(g.id, q.name + "_sigma", q.sigma), H5Dclose);
        put_string(d.id, "units", q.unit);
        put_string(d.id, "meaning", "1-sigma uncertainty of " + q.name);
      }
      if (!q.flags.empty()) {
        H d(put_dataset(g.id, q.name + "_flag", H5T_STD_U8LE, H5T_NATIVE_UINT8, q.flags.data(), {q.flags.size()}), H5Dclose);
        put_string(d.id, "meaning", "0 measured, 1 interpolated, 2 extrapolated, 3 model");
      }
      if (!q.bounds.empty()) {
        H d(put_dataset(g.id, q.name + "_bound", H5T_STD_U8LE, H5T_NATIVE_UINT8, q.bounds.data(), {q.bounds.size()}), H5Dclose);
        put_string(d.id, "meaning", "0 value, 1 lower bound, 2 upper bound");
      }
    }
  }
  if (!t.initial.structure.empty()) {
    H g(check(H5Gcreate2(f.id, "initial", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group initial"), H5Gclose);
    put_string(g.id, "structure", t.initial.structure);
    put_string(g.id, "protocol", t.initial.protocol);
    put_double(g.id, "grains", t.initial.grains);
    put_string(g.id, "references", join(t.initial.references, "\n"));
  }
  {
    H g(tracked_group(f.id, "fits"), H5Gclose);
    for (const auto& fit : t.fits) {
      H fg(tracked_group(g.id, fit.name.c_str()), H5Gclose);
      put_string(fg.id, "model", fit.model);
      put_string(fg.id, "quantity", fit.quantity);
      std::vector<std::string> names, units, fixed;
      for (const auto& par : fit.parameters) {
        names.push_back(par.name);
        units.push_back(par.unit);
        fixed.push_back(par.fixed ? "1" : "0");
      }
      put_string(fg.id, "parameter_names", join(names, ","));
      put_string(fg.id, "parameter_units", join(units, ","));
      put_string(fg.id, "parameter_fixed", join(fixed, ","));
      for (const auto& par : fit.parameters) put_double(fg.id, par.name.c_str(), par.value);
      put_doubles(fg.id, "fit_phi_range", {fit.phi_min, fit.phi_max});
      put_double(fg.id, "rms_dlog", fit.rms_dlog);
      put_int(fg.id, "n_points", fit.n_points);
      std::vector<std::string> xn, xt;
      for (const auto& [k, v] : fit.extra_numbers) {
        put_double(fg.id, k.c_str(), v);
        xn.push_back(k);
      }
      for (const auto& [k, v] : fit.extra_text) {
        put_string(fg.id, k.c_str(), v);
        xt.push_back(k);
      }
      put_string(fg.id, "extra_number_names", join(xn, ","));
      put_string(fg.id, "extra_text_names", join(xt, ","));
      const hsize_t np = fit.parameters.size();
      if (!fit.covariance.empty()) {
        H d(put_dataset(fg.id, "covariance", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, fit.covariance.data(), {np, np}), H5Dclose);
        put_string(d.id, "meaning", "covariance of the parameters in parameter_names order [unit_i unit_j]");
      }
    }
  }
  {
    H g(plain_group(f.id, "provenance"), H5Gclose);
    put_string(g.id, "command_line", p.command_line);
    {
      H d(put_dataset(g.id, "seeds", H5T_STD_U64LE, H5T_NATIVE_UINT64, p.seeds.data(), {p.seeds.size()}), H5Dclose);
    }
    put_text_dataset(g.id, "input", p.input);
    H sg(tracked_group(g.id, "samples"), H5Gclose);
    for (const auto& s : p.samples) {
      H qg(plain_group(sg.id, s.quantity.c_str()), H5Gclose);
      { H d(put_vec(qg.id, "phi", s.phi), H5Dclose); }
      { H d(put_vec(qg.id, "value", s.value), H5Dclose); }
      { H d(put_dataset(qg.id, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, s.seed.data(), {s.seed.size()}), H5Dclose); }
      if (!s.bound.empty()) {
        H d(put_dataset(qg.id, "bound", H5T_STD_U8LE, H5T_NATIVE_UINT8, s.bound.data(), {s.bound.size()}), H5Dclose);
        put_string(d.id, "meaning", "0 value, 1 lower bound, 2 upper bound");
      }
    }
  }
}

// ---- reading ----
struct Reader {
  hid_t file;
  std::string path;

  [[noreturn]] void missing(const std::string& what) const { throw IoError(path + ": " + printable(what) + " is missing"); }
  [[noreturn]] void bad(const std::string& what) const { throw IoError(path + ": " + printable(what)); }

  bool exists(const std::string& p) const {
    // Check each prefix, since H5Lexists fails on a missing intermediate group.
    size_t pos = 1;
    while (true) {
      const size_t next = p.find('/', pos);
      const std::string pre = p.substr(0, next);
      if (H5Lexists(file, pre.c_str(), H5P_DEFAULT) <= 0) return false;
      if (next == std::string::npos) return true;
      pos = next + 1;
    }
  }
  std::string str_attr(hid_t obj, const std::string& where, const char* name, bool required = true) const {
    if (H5Aexists(obj, name) <= 0) {
      if (required) missing(where + " attribute " + name);
      return "";
    }
    H a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    H type(H5Aget_type(a.id), H5Tclose);
    H space(H5Aget_space(a.id), H5Sclose);
    if (H5Tget_class(type.id) != H5T_STRING || H5Sget_simple_extent_npoints(space.id) != 1)
      bad(where + " attribute " + name + " is not a scalar string");
    if (H5Tis_variable_str(type.id) > 0) {
      // Variable-length (dustcake >= 0.2 writes UTF-8); HDF5 does not convert between ASCII and UTF-8.
      const H5T_cset_t cset = H5Tget_cset(type.id);
      if (cset < 0) bad(where + " attribute " + name + " has no character set");
      h5::Id mem = h5::vlen_string_type(cset);
      char* s = nullptr;
      if (H5Aread(a.id, mem, &s) < 0) bad(where + " attribute " + name + " unreadable");
      std::string r = s ? s : "";
      H5free_memory(s);
      return r;
    }
    const size_t size = H5Tget_size(type.id);
    if (size == 0 || size > (size_t{1} << 24)) bad(where + " attribute " + name + " has a bad size");
    std::vector<char> buf(size + 1, '\0');
    if (H5Aread(a.id, type.id, buf.data()) < 0) bad(where + " attribute " + name + " unreadable");
    return std::string(buf.data(), strnlen(buf.data(), size));
  }
  std::vector<double> dbl_attr(hid_t obj, const std::string& where, const char* name, size_t expect) const {
    if (H5Aexists(obj, name) <= 0) missing(where + " attribute " + name);
    H a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    H type(H5Aget_type(a.id), H5Tclose);
    H space(H5Aget_space(a.id), H5Sclose);
    if ((H5Tget_class(type.id) != H5T_FLOAT && H5Tget_class(type.id) != H5T_INTEGER) || H5Tget_size(type.id) > 8 ||
        H5Sget_simple_extent_npoints(space.id) != static_cast<hssize_t>(expect))
      bad(where + " attribute " + name + " must be " + std::to_string(expect) + " number(s)");
    std::vector<double> v(expect);
    if (H5Aread(a.id, H5T_NATIVE_DOUBLE, v.data()) < 0) bad(where + " attribute " + name + " unreadable");
    return v;
  }
  template <class T>
  std::vector<T> vec(const std::string& p, hid_t memtype, H5T_class_t cls, int ndims = 1) const {
    if (!exists(p)) missing("dataset " + p);
    H d(H5Dopen2(file, p.c_str(), H5P_DEFAULT), H5Dclose);
    if (d.id < 0) bad(p + " is not a dataset");
    H type(H5Dget_type(d.id), H5Tclose);
    H space(H5Dget_space(d.id), H5Sclose);
    if (H5Tget_class(type.id) != cls) bad("dataset " + p + " has the wrong type class");
    // float64 / integers up to 64 bit; also guards against corrupt type sizes (slow HDF5 conversions).
    const size_t tsize = H5Tget_size(type.id);
    if (cls == H5T_FLOAT ? tsize != 8 : (tsize == 0 || tsize > 8))
      bad("dataset " + p + " has an element size of " + std::to_string(tsize) + " bytes (float64 expected)");
    if (H5Sget_simple_extent_ndims(space.id) != ndims) bad("dataset " + p + " must be " + std::to_string(ndims) + "-D");
    const hssize_t n = H5Sget_simple_extent_npoints(space.id);
    if (n < 0 || n > (1 << 20)) bad("dataset " + p + " has a bad size");
    std::vector<T> v(static_cast<size_t>(n));
    if (n > 0 && H5Dread(d.id, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      bad("dataset " + p + " cannot be read (truncated or corrupt file?)");
    return v;
  }
  std::vector<double> dvec(const std::string& p) const { return vec<double>(p, H5T_NATIVE_DOUBLE, H5T_FLOAT); }
  std::string text_dataset(const std::string& p) const {
    if (!exists(p)) return "";
    const auto v = h5::read_strings(file, p, path);
    if (v.size() != 1) bad("dataset " + p + " must hold one string");
    return v[0];
  }
  std::vector<std::string> members(const std::string& group) const {
    H g(H5Gopen2(file, group.c_str(), H5P_DEFAULT), H5Gclose);
    if (g.id < 0) bad(group + " is not a group");
    std::vector<std::string> names;
    auto cb = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
      static_cast<std::vector<std::string>*>(data)->emplace_back(name);
      return 0;
    };
    hsize_t idx = 0;
    if (H5Literate(g.id, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, cb, &names) < 0) {
      names.clear();
      idx = 0;
      if (H5Literate(g.id, H5_INDEX_NAME, H5_ITER_INC, &idx, cb, &names) < 0) bad(group + " cannot be listed");
    }
    return names;
  }
};

bool ends_with(const std::string& s, const std::string& suf) {
  return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

/// Largest table file read (a 100-point table with samples is ~100 kB).
constexpr std::size_t kMaxTableBytes = std::size_t{1} << 30;

/// The file's bytes, its seal checked (unless `verify` is off) before HDF5 sees any of them.
std::string load_bytes(const std::string& path, bool verify, ReadReport& report) {
  std::string bytes = io::read_file(path);
  if (bytes.size() > kMaxTableBytes) throw IoError(path + ": " + std::to_string(bytes.size()) + " bytes; a table file is at most 1 GiB");
  const auto seal = reader::seal::check(bytes.data(), bytes.size());
  report.sealed = seal.status == reader::seal::Status::verified;
  if (seal.status == reader::seal::Status::none) {
    report.note = "no content checksum (written before dustcake sealed its tables, or by another program)";
  } else if (seal.status != reader::seal::Status::verified) {
    if (verify)
      throw IoError(path + ": content checksum mismatch (" + seal.detail +
                    "): the file is corrupt or was modified after dustcake wrote it");
    report.note = "content checksum not verified (" + seal.detail + ")";
  }
  const std::string bad = reader::hdf5_precheck::check(bytes.data(), bytes.size());
  if (!bad.empty()) throw IoError(path + ": corrupt HDF5 file: " + bad);
  return bytes;
}

Table read_file(const std::string& path, bool verify, ReadReport& report) {
  const std::string bytes = load_bytes(path, verify, report);
  h5::Id file = [&] {
    try {
      return h5::open_image(bytes, path);
    } catch (const IoError&) {
      throw IoError(path + ": cannot be opened as HDF5 (not HDF5, truncated or corrupt)");
    }
  }();
  struct { hid_t id; } f{file.get()};
  Reader r{f.id, path};
  Table t;
  H root(H5Gopen2(f.id, "/", H5P_DEFAULT), H5Gclose);
  const std::string schema = r.str_attr(root.id, "/", "schema");
  if (schema != schema_name) r.bad("schema is '" + schema + "', expected '" + schema_name + "'");
  t.schema_version_read = r.str_attr(root.id, "/", "schema_version");
  {
    const int major = schema_major_of(t.schema_version_read);
    if (major < schema_major_min || major > schema_major)
      r.bad("schema_version '" + t.schema_version_read + "' is not supported (expected " + std::to_string(schema_major_min) +
            ".x.y .. " + std::to_string(schema_major) + ".x.y)");
  }
  auto& p = t.provenance;
  p.generator = r.str_attr(root.id, "/", "generator", false);
  p.dustcake_version = r.str_attr(root.id, "/", "dustcake_version", false);
  p.git_sha = r.str_attr(root.id, "/", "git_sha", false);
  p.created_utc = r.str_attr(root.id, "/", "created_utc", false);
  p.command_line = r.str_attr(root.id, "/", "command_line", false);
  const std::string units = r.str_attr(root.id, "/", "units_system", false);
  if (!units.empty() && units != "SI") r.bad("units_system is '" + units + "'; only SI is defined");

  if (!r.exists("/material")) r.missing("group /material");
  {
    H g(H5Gopen2(f.id, "/material", H5P_DEFAULT), H5Gclose);
    if (g.id < 0) r.bad("/material is not a group");
    auto& m = t.material;
    m.name = r.str_attr(g.id, "/material", "name");
    m.matrix_density = r.dbl_attr(g.id, "/material", "matrix_density", 1)[0];
    auto opt = [&](const char* n) { return H5Aexists(g.id, n) > 0 ? r.dbl_attr(g.id, "/material", n, 1)[0] : 0.0; };
    m.monomer_radius = opt("monomer_radius");
    m.surface_energy = opt("surface_energy");
    m.youngs_modulus = opt("youngs_modulus");
    m.poisson_ratio = opt("poisson_ratio");
    m.xi_crit_rolling = opt("xi_crit_rolling");
    m.preparation = r.str_attr(g.id, "/material", "preparation", false);
    m.description = r.str_attr(g.id, "/material", "description", false);
    const std::string refs = r.str_attr(g.id, "/material", "references", false);
    m.references = split(refs, '\n');
  }
  t.phi = r.dvec("/grid/phi");
  {
    H d(H5Dopen2(f.id, "/grid/phi", H5P_DEFAULT), H5Dclose);
    t.spacing = r.str_attr(d.id, "/grid/phi", "spacing", false);
  }
  const auto rho = r.dvec("/grid/rho");
  const auto alpha = r.dvec("/grid/alpha");
  if (rho.size() != t.phi.size() || alpha.size() != t.phi.size())
    r.bad("/grid/rho and /grid/alpha must have the size of /grid/phi (" + std::to_string(t.phi.size()) + ")");
  if (!r.exists("/properties")) r.missing("group /properties");
  const auto names = r.members("/properties");
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  const bool v2 = schema_major_of(t.schema_version_read) >= 2;  // `_bound` is reserved from 2.0 on
  for (const auto& n : names) {
    if (ends_with(n, "_sigma") || ends_with(n, "_flag") || (v2 && ends_with(n, "_bound"))) {
      const std::string base = n.substr(0, n.rfind('_'));
      if (!has(base)) r.bad("dataset /properties/" + n + " has no quantity " + base);
      continue;
    }
    Quantity q;
    q.name = n;
    const std::string pp = "/properties/" + n;
    q.values = r.dvec(pp);
    H d(H5Dopen2(f.id, pp.c_str(), H5P_DEFAULT), H5Dclose);
    q.unit = r.str_attr(d.id, pp, "units");
    q.symbol = r.str_attr(d.id, pp, "symbol", false);
    q.method = r.str_attr(d.id, pp, "method", false);
    q.sign_convention = r.str_attr(d.id, pp, "sign_convention", false);
    try {
      q.interpolation = parse_interpolation(r.str_attr(d.id, pp, "interpolation"), pp + " interpolation");
      q.below = parse_range_policy(r.str_attr(d.id, pp, "below_range"), pp + " below_range");
      q.above = parse_range_policy(r.str_attr(d.id, pp, "above_range"), pp + " above_range");
    } catch (const InputError& e) {
      r.bad(e.what());
    }
    const auto vr = r.dbl_attr(d.id, pp, "valid_phi", 2);
    q.valid_phi_min = vr[0];
    q.valid_phi_max = vr[1];
    if (has(n + "_sigma")) q.sigma = r.dvec(pp + "_sigma");
    if (has(n + "_flag")) {
      const auto fl = r.vec<int>(pp + "_flag", H5T_NATIVE_INT, H5T_INTEGER);
      for (size_t i = 0; i < fl.size(); ++i) {
        if (fl[i] < 0 || fl[i] > 3) throw InputError(pp + "_flag[" + std::to_string(i) + "]", std::to_string(fl[i]), "0..3");
        q.flags.push_back(static_cast<std::uint8_t>(fl[i]));
      }
    }
    if (v2 && has(n + "_bound")) {
      const auto bl = r.vec<int>(pp + "_bound", H5T_NATIVE_INT, H5T_INTEGER);
      for (size_t i = 0; i < bl.size(); ++i) {
        if (bl[i] < 0 || bl[i] > 2) throw InputError(pp + "_bound[" + std::to_string(i) + "]", std::to_string(bl[i]), "0..2");
        q.bounds.push_back(static_cast<std::uint8_t>(bl[i]));
      }
    }
    t.quantities.push_back(std::move(q));
  }
  if (r.exists("/initial")) {
    H g(H5Gopen2(f.id, "/initial", H5P_DEFAULT), H5Gclose);
    if (g.id < 0) r.bad("/initial is not a group");
    t.initial.structure = r.str_attr(g.id, "/initial", "structure");
    t.initial.protocol = r.str_attr(g.id, "/initial", "protocol", false);
    if (H5Aexists(g.id, "grains") > 0) t.initial.grains = r.dbl_attr(g.id, "/initial", "grains", 1)[0];
    t.initial.references = split(r.str_attr(g.id, "/initial", "references", false), '\n');
  }
  if (r.exists("/fits")) {
    for (const auto& fn : r.members("/fits")) {
      const std::string gp = "/fits/" + fn;
      H g(H5Gopen2(f.id, gp.c_str(), H5P_DEFAULT), H5Gclose);
      if (g.id < 0) r.bad(gp + " is not a group");
      FitRecord fit;
      fit.name = fn;
      fit.model = r.str_attr(g.id, gp, "model", false);
      fit.quantity = r.str_attr(g.id, gp, "quantity", false);
      const auto pn = split(r.str_attr(g.id, gp, "parameter_names"), ',');
      const auto pu = split(r.str_attr(g.id, gp, "parameter_units", false), ',');
      const auto pf = split(r.str_attr(g.id, gp, "parameter_fixed", false), ',');
      for (size_t i = 0; i < pn.size(); ++i) {
        FitParameter par;
        par.name = pn[i];
        par.unit = i < pu.size() ? pu[i] : "";
        par.fixed = i < pf.size() && pf[i] == "1";
        par.value = r.dbl_attr(g.id, gp, pn[i].c_str(), 1)[0];
        fit.parameters.push_back(par);
      }
      const auto range = r.dbl_attr(g.id, gp, "fit_phi_range", 2);
      fit.phi_min = range[0];
      fit.phi_max = range[1];
      fit.rms_dlog = r.dbl_attr(g.id, gp, "rms_dlog", 1)[0];
      fit.n_points = static_cast<int>(r.dbl_attr(g.id, gp, "n_points", 1)[0]);
      for (const auto& k : split(r.str_attr(g.id, gp, "extra_number_names", false), ','))
        fit.extra_numbers.emplace_back(k, r.dbl_attr(g.id, gp, k.c_str(), 1)[0]);
      for (const auto& k : split(r.str_attr(g.id, gp, "extra_text_names", false), ','))
        fit.extra_text.emplace_back(k, r.str_attr(g.id, gp, k.c_str()));
      if (r.exists(gp + "/covariance")) {
        fit.covariance = r.vec<double>(gp + "/covariance", H5T_NATIVE_DOUBLE, H5T_FLOAT, 2);
        if (fit.covariance.size() != fit.parameters.size() * fit.parameters.size())
          r.bad(gp + "/covariance must be " + std::to_string(fit.parameters.size()) + " x " + std::to_string(fit.parameters.size()));
      }
      t.fits.push_back(std::move(fit));
    }
  }
  if (r.exists("/provenance")) {
    if (r.exists("/provenance/seeds")) p.seeds = r.vec<std::uint64_t>("/provenance/seeds", H5T_NATIVE_UINT64, H5T_INTEGER);
    p.input = r.text_dataset("/provenance/input");
    if (r.exists("/provenance/samples"))
      for (const auto& sn : r.members("/provenance/samples")) {
        SampleSet s;
        s.quantity = sn;
        const std::string sp = "/provenance/samples/" + sn;
        s.phi = r.dvec(sp + "/phi");
        s.value = r.dvec(sp + "/value");
        if (r.exists(sp + "/seed")) s.seed = r.vec<std::uint64_t>(sp + "/seed", H5T_NATIVE_UINT64, H5T_INTEGER);
        if (r.exists(sp + "/bound"))
          for (int b : r.vec<int>(sp + "/bound", H5T_NATIVE_INT, H5T_INTEGER)) {
            if (b < 0 || b > 2) r.bad(sp + "/bound has a value outside 0..2");
            s.bound.push_back(static_cast<std::uint8_t>(b));
          }
        p.samples.push_back(std::move(s));
      }
  }
  migrate_from_schema1(t);
  t.validate();
  // rho and alpha are redundant; they must agree with phi (checked after phi itself is known good).
  for (size_t i = 0; i < t.phi.size(); ++i) {
    const double rr = t.phi[i] * t.material.matrix_density, aa = 1.0 / t.phi[i];
    if (!(std::fabs(rho[i] - rr) <= 1e-12 * std::fabs(rr)))
      throw InputError("/grid/rho[" + std::to_string(i) + "]", format_number(rho[i]), "phi * matrix_density = " + format_number(rr));
    if (!(std::fabs(alpha[i] - aa) <= 1e-12 * std::fabs(aa)))
      throw InputError("/grid/alpha[" + std::to_string(i) + "]", format_number(alpha[i]), "1 / phi = " + format_number(aa));
  }
  return t;
}

}  // namespace

void write_hdf5(const Table& t, const std::string& path) {
  t.validate();
  h5::MemoryFile::Options opt;
  opt.userblock = reader::seal::kUserblock;
  opt.finalize = [](std::string& image) {
    if (!reader::seal::write(image)) throw IoError("table image too short to seal");
  };
  h5::MemoryFile file(path, opt);
  g_close_failed = false;
  try {
    write_file(t, FileRef{file.id()});
  } catch (const IoError& e) {
    throw IoError("cannot write '" + path + "': " + e.what());
  }
  if (g_close_failed) throw IoError("cannot write '" + path + "': an HDF5 object could not be closed");
  file.commit();
}

Table read_hdf5(const std::string& path) { return read_hdf5(path, nullptr); }

Table read_hdf5(const std::string& path, ReadReport* report, bool verify) {
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  {
    // A file whose seal is verified holds the bytes dustcake wrote (compact, checksummed HDF5 structures).
    // Any other file is parsed first in a child process: libhdf5 1.10 crashes on some corrupt files (freeing
    // wild pointers in dense link storage, reading past attribute messages of v1 object headers), and that
    // must be an error here, not the end of the program.
    ReadReport probe;
    {
      h5::Session session;
      (void)load_bytes(path, verify, probe);
    }
    if (!probe.sealed) {
      const io::Isolated r = io::run_isolated([&] {
        h5::in_forked_child();
        h5::Session session;
        ReadReport ignored;
        (void)read_file(path, verify, ignored);
      });
      if (r.signal)
        throw IoError(path + ": corrupt HDF5 file: libhdf5 " + (r.timed_out ? "hung" : "crashed") + " parsing it (" +
                      r.describe() + "); the file carries no content checksum");
    }
  }
  h5::Session session;
  return read_file(path, verify, rep);
}

void reseal_hdf5(const std::string& path) {
  ReadReport report;
  std::string bytes;
  {
    h5::Session session;
    bytes = load_bytes(path, false, report);
  }
  if (reader::seal::starts_sealed(bytes.data(), bytes.size())) {
    if (bytes.size() <= reader::seal::kUserblock) throw IoError(path + ": too short to hold a sealed table");
  } else {
    throw IoError(path + ": has no seal block to refresh (write the table again with dustcake to seal it)");
  }
  (void)read_hdf5(path, nullptr, false);  // the content must be a valid table
  if (!reader::seal::write(bytes)) throw IoError(path + ": too short to seal");
  io::write_file_atomic(path, bytes);
}

Table read_table(const std::string& path) { return read_table(path, nullptr); }

Table read_table(const std::string& path, ReadReport* report) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw IoError("cannot open '" + path + "': " + std::strerror(errno));
  // The HDF5 signature at 0, 512, 1024, ... (user block), or a seal; else CSV.
  char head[4096] = {};
  probe.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(probe.gcount());
  const bool hdf5 = reader::seal::starts_sealed(head, got) || reader::seal::hdf5_signature_offset(head, got) >= 0;
  if (hdf5) return read_hdf5(path, report);
  if (report) {
    report->sealed = false;
    report->note = "CSV tables carry no content checksum";
  }
  return read_csv(path);
}

}  // namespace dustcake::tables
