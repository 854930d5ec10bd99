// HDF5 aggregate files (C API). Layout in io.hpp and docs/aggregates.md.
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "dustcake/aggregate/io.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/hdf5.hpp"

namespace dustcake::aggregate {

namespace {

constexpr int format_version = 1;

namespace h5 = io::h5;
using Handle = h5::Id;

void write_dataset(hid_t file, const char* name, hid_t mem_type, hid_t file_type, const std::vector<hsize_t>& dims,
                   const void* data, const std::string& path) {
  h5::write_dataset(file, name, file_type, mem_type, dims, data, "'" + path + "'").close("'" + path + "'");
}

void write_strings(hid_t file, const char* name, const std::vector<std::string>& v, const std::string& path) {
  h5::write_strings(file, name, v, "'" + path + "'").close("'" + path + "'");
}

// ---- reading ----
struct Reader {
  hid_t file;
  std::string path;

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("'" + path + "' is not a valid dustcake aggregate file: " + what);
  }
  bool has(const char* name) const { return H5Lexists(file, name, H5P_DEFAULT) > 0; }
  std::vector<hsize_t> dims(hid_t ds, const char* name) const {
    Handle space(H5Dget_space(ds), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) fail(std::string("cannot read the shape of ") + name);
    std::vector<hsize_t> d(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
    return d;
  }
  template <class T>
  std::vector<T> read(const char* name, hid_t mem_type, const std::vector<hsize_t>& want_tail, hsize_t& rows,
                      bool required = true) const {
    if (!has(name)) {
      if (required) fail(std::string("missing dataset '") + name + "'");
      rows = 0;
      return {};
    }
    Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (ds < 0) fail(std::string("cannot open dataset '") + name + "'");
    const auto d = dims(ds, name);
    if (d.size() != 1 + want_tail.size()) fail(std::string("dataset '") + name + "' has rank " + std::to_string(d.size()) +
                                              ", expected " + std::to_string(1 + want_tail.size()));
    for (std::size_t k = 0; k < want_tail.size(); ++k)
      if (d[k + 1] != want_tail[k])
        fail(std::string("dataset '") + name + "' has " + std::to_string(d[k + 1]) + " columns, expected " +
             std::to_string(want_tail[k]));
    rows = d[0];
    hsize_t count = rows;
    for (auto t : want_tail) count *= t;
    std::vector<T> out(count);
    if (count > 0 && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(std::string("cannot read dataset '") + name + "' as numbers");
    return out;
  }
  std::vector<std::string> strings(const char* name, bool required = true) const {
    if (!has(name)) {
      if (required) fail(std::string("missing dataset '") + name + "'");
      return {};
    }
    Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    const auto d = dims(ds, name);
    if (d.size() != 1) fail(std::string("dataset '") + name + "' must be a 1-d list of strings");
    Handle ftype(H5Dget_type(ds), H5Tclose);
    if (H5Tget_class(ftype) != H5T_STRING) fail(std::string("dataset '") + name + "' does not hold strings");
    std::vector<std::string> out;
    if (d[0] == 0) return out;
    if (H5Tis_variable_str(ftype) > 0) {
      const H5T_cset_t cset = H5Tget_cset(ftype);
      if (cset < 0) fail(std::string("dataset '") + name + "' has no character set");
      Handle type = h5::vlen_string_type(cset);  // HDF5 does not convert between ASCII and UTF-8
      std::vector<char*> ptrs(d[0], nullptr);
      if (H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) fail(std::string("cannot read ") + name);
      for (char* p : ptrs) out.emplace_back(p ? p : "");
      Handle space(H5Dget_space(ds), H5Sclose);
      if (space < 0 || H5Dvlen_reclaim(type, space, H5P_DEFAULT, ptrs.data()) < 0)
        fail(std::string("cannot free the strings read from ") + name);
    } else {
      const std::size_t len = H5Tget_size(ftype);
      std::vector<char> buf(len * d[0]);
      if (H5Dread(ds, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) fail(std::string("cannot read ") + name);
      for (hsize_t i = 0; i < d[0]; ++i) out.emplace_back(strnlen(&buf[i * len], len) ? std::string(&buf[i * len], strnlen(&buf[i * len], len)) : "");
    }
    return out;
  }
  bool has_attr(const char* name) const { return H5Aexists(file, name) > 0; }
  std::string attr_str(const char* name) const {
    if (!has_attr(name)) fail(std::string("missing attribute '") + name + "'");
    Handle at(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    Handle ftype(H5Aget_type(at), H5Tclose);
    if (H5Tget_class(ftype) != H5T_STRING) fail(std::string("attribute '") + name + "' is not a string");
    if (H5Tis_variable_str(ftype) > 0) {
      const H5T_cset_t cset = H5Tget_cset(ftype);
      if (cset < 0) fail(std::string("attribute '") + name + "' has no character set");
      Handle type = h5::vlen_string_type(cset);
      char* p = nullptr;
      if (H5Aread(at, type, &p) < 0) fail(std::string("cannot read attribute '") + name + "'");
      std::string s = p ? p : "";
      H5free_memory(p);
      return s;
    }
    const std::size_t len = H5Tget_size(ftype);
    std::vector<char> buf(len + 1, 0);
    if (H5Aread(at, ftype, buf.data()) < 0) fail(std::string("cannot read attribute '") + name + "'");
    return std::string(buf.data(), strnlen(buf.data(), len));
  }
  template <class T>
  std::vector<T> attr_num(const char* name, hid_t mem_type, std::size_t n) const {
    if (!has_attr(name)) fail(std::string("missing attribute '") + name + "'");
    Handle at(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    Handle space(H5Aget_space(at), H5Sclose);
    const hssize_t npts = H5Sget_simple_extent_npoints(space);
    if (npts != static_cast<hssize_t>(n)) fail(std::string("attribute '") + name + "' has " + std::to_string(npts) +
                                              " values, expected " + std::to_string(n));
    std::vector<T> v(n);
    if (H5Aread(at, mem_type, v.data()) < 0) fail(std::string("cannot read attribute '") + name + "' as numbers");
    return v;
  }
};

}  // namespace

void write_hdf5(const Aggregate& a, const std::string& path) {
  validate(a, "aggregate to write to '" + path + "'");
  h5::MemoryFile file(path);
  const std::string ctx = "cannot write '" + path + "'";
  {
    const hsize_t n = a.size(), m = a.contacts.size();
    std::vector<double> pos(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) pos[3 * i + static_cast<std::size_t>(k)] = a.position[i][k];
    write_dataset(file, "positions", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n, 3}, pos.data(), path);
    write_dataset(file, "radii", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, a.radius.data(), path);
    write_dataset(file, "material_index", H5T_NATIVE_INT, H5T_STD_I32LE, {n}, a.material.data(), path);
    write_strings(file, "material_names", a.materials, path);
    std::vector<int> con(2 * m);
    for (std::size_t c = 0; c < m; ++c) {
      con[2 * c] = a.contacts[c].first;
      con[2 * c + 1] = a.contacts[c].second;
    }
    write_dataset(file, "contacts", H5T_NATIVE_INT, H5T_STD_I32LE, {m, 2}, con.data(), path);
    if (!a.contact_n1.empty()) {
      std::vector<double> n1(3 * m), n2(3 * m);
      for (std::size_t c = 0; c < m; ++c)
        for (int k = 0; k < 3; ++k) {
          n1[3 * c + static_cast<std::size_t>(k)] = a.contact_n1[c][k];
          n2[3 * c + static_cast<std::size_t>(k)] = a.contact_n2[c][k];
        }
      write_dataset(file, "contact_n1", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {m, 3}, n1.data(), path);
      write_dataset(file, "contact_n2", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {m, 3}, n2.data(), path);
      write_dataset(file, "contact_twist", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {m}, a.contact_twist.data(), path);
    }
    write_dataset(file, "substrate_contacts", H5T_NATIVE_INT, H5T_STD_I32LE,
                  {static_cast<hsize_t>(a.substrate_contacts.size())}, a.substrate_contacts.data(), path);
    std::vector<std::string> keys, values;
    for (const auto& [k, v] : a.provenance) {
      keys.push_back(k);
      values.push_back(v);
    }
    write_strings(file, "provenance_keys", keys, path);
    write_strings(file, "provenance_values", values, path);
    h5::attr_string(file, "format", "dustcake-aggregate", ctx);
    h5::attr_ints(file, "format_version", &format_version, 1, ctx);
    h5::attr_doubles(file, "box_lo", a.box_lo.data(), 3, ctx);
    h5::attr_doubles(file, "box_hi", a.box_hi.data(), 3, ctx);
    const int per[3] = {a.periodic[0], a.periodic[1], a.periodic[2]};
    h5::attr_ints(file, "periodic", per, 3, ctx);
    h5::attr_string(file, "cut_kind", a.cut.kind, ctx);
    h5::attr_doubles(file, "cut_centre", a.cut.centre.data(), 3, ctx);
    h5::attr_doubles(file, "cut_diameter", &a.cut.diameter, 1, ctx, false);
    h5::attr_doubles(file, "cut_height", &a.cut.height, 1, ctx, false);
    h5::attr_doubles(file, "cut_size", a.cut.size.data(), 3, ctx);
    h5::attr_doubles(file, "substrate_z", &a.substrate_z, 1, ctx, false);
    // Human-readable copies of the provenance (h5dump); the datasets above are what read_hdf5 uses.
    for (const auto& [k, v] : a.provenance) {
      static const char* reserved[] = {"format", "format_version", "box_lo", "box_hi", "periodic", "cut_kind",
                                       "cut_centre", "cut_diameter", "cut_height", "cut_size", "substrate_z"};
      bool clash = false;
      for (const char* r : reserved) clash = clash || k == r;
      h5::attr_string(file, clash ? "provenance_" + k : k, v, ctx);
    }
  }
  file.commit();
}

Aggregate read_hdf5(const std::string& path) {
  h5::Session session;
  Handle file = h5::open_read(path);
  Reader r{file, path};
  if (!r.has_attr("format") || r.attr_str("format") != "dustcake-aggregate")
    r.fail("attribute 'format' is not \"dustcake-aggregate\"");
  const int ver = r.attr_num<int>("format_version", H5T_NATIVE_INT, 1)[0];
  if (ver != format_version) r.fail("format_version " + std::to_string(ver) + " (this dustcake reads version 1)");
  Aggregate a;
  hsize_t n = 0, rows = 0;
  const auto pos = r.read<double>("positions", H5T_NATIVE_DOUBLE, {3}, n);
  a.position.resize(n);
  for (std::size_t i = 0; i < n; ++i) a.position[i] = Eigen::Vector3d(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
  a.radius = r.read<double>("radii", H5T_NATIVE_DOUBLE, {}, rows);
  if (rows != n) r.fail("radii has " + std::to_string(rows) + " entries for " + std::to_string(n) + " positions");
  a.material = r.read<int>("material_index", H5T_NATIVE_INT, {}, rows);
  if (rows != n) r.fail("material_index has " + std::to_string(rows) + " entries for " + std::to_string(n) + " positions");
  a.materials = r.strings("material_names");
  hsize_t m = 0;
  const auto con = r.read<int>("contacts", H5T_NATIVE_INT, {2}, m);
  a.contacts.resize(m);
  for (std::size_t c = 0; c < m; ++c) a.contacts[c] = {con[2 * c], con[2 * c + 1]};
  if (r.has("contact_n1") || r.has("contact_n2") || r.has("contact_twist")) {
    hsize_t m1 = 0, m2 = 0, m3 = 0;
    const auto n1 = r.read<double>("contact_n1", H5T_NATIVE_DOUBLE, {3}, m1);
    const auto n2 = r.read<double>("contact_n2", H5T_NATIVE_DOUBLE, {3}, m2);
    a.contact_twist = r.read<double>("contact_twist", H5T_NATIVE_DOUBLE, {}, m3);
    if (m1 != m || m2 != m || m3 != m) r.fail("contact state arrays must have one row per contact (" + std::to_string(m) + ")");
    for (std::size_t c = 0; c < m; ++c) {
      a.contact_n1.emplace_back(n1[3 * c], n1[3 * c + 1], n1[3 * c + 2]);
      a.contact_n2.emplace_back(n2[3 * c], n2[3 * c + 1], n2[3 * c + 2]);
    }
  }
  a.substrate_contacts = r.read<int>("substrate_contacts", H5T_NATIVE_INT, {}, rows, false);
  const auto keys = r.strings("provenance_keys", false), values = r.strings("provenance_values", false);
  if (keys.size() != values.size()) r.fail("provenance_keys and provenance_values differ in length");
  for (std::size_t k = 0; k < keys.size(); ++k) a.provenance.emplace_back(keys[k], values[k]);
  auto v3 = [&](const char* name) {
    const auto v = r.attr_num<double>(name, H5T_NATIVE_DOUBLE, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  a.box_lo = v3("box_lo");
  a.box_hi = v3("box_hi");
  const auto per = r.attr_num<int>("periodic", H5T_NATIVE_INT, 3);
  for (int k = 0; k < 3; ++k) a.periodic[static_cast<std::size_t>(k)] = per[static_cast<std::size_t>(k)] != 0;
  a.cut.kind = r.attr_str("cut_kind");
  a.cut.centre = v3("cut_centre");
  a.cut.diameter = r.attr_num<double>("cut_diameter", H5T_NATIVE_DOUBLE, 1)[0];
  a.cut.height = r.attr_num<double>("cut_height", H5T_NATIVE_DOUBLE, 1)[0];
  a.cut.size = v3("cut_size");
  a.substrate_z = r.attr_num<double>("substrate_z", H5T_NATIVE_DOUBLE, 1)[0];
  validate(a, "'" + path + "'");
  return a;
}

}  // namespace dustcake::aggregate
