#include "dustcake/experiments/h5.hpp"

#include "dustcake/core/error.hpp"

namespace dustcake::experiments::h5 {

namespace {
void check(herr_t st, const std::string& what) {
  if (st < 0) throw IoError(what);
}
Handle str_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}
void write_raw(hid_t g, const std::string& name, hid_t mem, hid_t ftype, const std::vector<hsize_t>& dims,
               const void* data, const std::string& file) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!space.valid()) throw IoError("'" + file + "': cannot create dataspace for " + name);
  Handle ds(H5Dcreate2(g, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw IoError("'" + file + "': cannot create dataset " + name);
  hsize_t count = 1;
  for (auto d : dims) count *= d;
  if (count > 0) check(H5Dwrite(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "'" + file + "': cannot write " + name);
}
/// Opens dataset `name` and returns its total element count and dims.
Handle open_ds(hid_t g, const std::string& name, const std::string& file, hsize_t& count) {
  QuietErrors q;
  Handle ds(H5Dopen2(g, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw IoError("'" + file + "': missing dataset " + name);
  Handle sp(H5Dget_space(ds), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(sp);
  if (nd < 0 || nd > 2) throw IoError("'" + file + "': dataset " + name + " has an unexpected rank");
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  count = nd == 0 ? 1 : dims[0] * (nd == 2 ? dims[1] : 1);
  return ds;
}
}  // namespace

Handle create_file(const std::string& path) {
  QuietErrors q;
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw IoError("cannot create HDF5 file '" + path + "'");
  return f;
}

Handle open_file(const std::string& path) {
  QuietErrors q;
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw IoError("cannot open HDF5 file '" + path + "' (missing or not HDF5)");
  return f;
}

Handle create_group(hid_t parent, const std::string& name, const std::string& file) {
  Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw IoError("'" + file + "': cannot create group " + name);
  return g;
}

Handle open_group(hid_t parent, const std::string& name, const std::string& file) {
  QuietErrors q;
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw IoError("'" + file + "': missing group " + name);
  return g;
}

bool exists(hid_t parent, const std::string& name) {
  QuietErrors q;
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

void write_doubles(hid_t g, const std::string& name, const std::vector<double>& v, const std::string& file,
                   hsize_t cols) {
  std::vector<hsize_t> dims{static_cast<hsize_t>(v.size() / cols)};
  if (cols > 1) dims.push_back(cols);
  write_raw(g, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, dims, v.data(), file);
}

void write_longs(hid_t g, const std::string& name, const std::vector<long long>& v, const std::string& file,
                 hsize_t cols) {
  std::vector<hsize_t> dims{static_cast<hsize_t>(v.size() / cols)};
  if (cols > 1) dims.push_back(cols);
  write_raw(g, name, H5T_NATIVE_LLONG, H5T_STD_I64LE, dims, v.data(), file);
}

void write_vec3(hid_t g, const std::string& name, const std::vector<Eigen::Vector3d>& v, const std::string& file) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const auto& p : v) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  write_raw(g, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {static_cast<hsize_t>(v.size()), 3}, flat.data(), file);
}

void write_strings(hid_t g, const std::string& name, const std::vector<std::string>& v, const std::string& file) {
  Handle t = str_type();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  write_raw(g, name, t, t, {static_cast<hsize_t>(v.size())}, p.data(), file);
}

std::vector<double> read_doubles(hid_t g, const std::string& name, const std::string& file) {
  hsize_t n = 0;
  Handle ds = open_ds(g, name, file, n);
  std::vector<double> v(n);
  if (n) check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "'" + file + "': cannot read " + name);
  return v;
}

std::vector<long long> read_longs(hid_t g, const std::string& name, const std::string& file) {
  hsize_t n = 0;
  Handle ds = open_ds(g, name, file, n);
  std::vector<long long> v(n);
  if (n) check(H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "'" + file + "': cannot read " + name);
  return v;
}

std::vector<Eigen::Vector3d> read_vec3(hid_t g, const std::string& name, const std::string& file) {
  const auto flat = read_doubles(g, name, file);
  if (flat.size() % 3) throw IoError("'" + file + "': dataset " + name + " is not [N,3]");
  std::vector<Eigen::Vector3d> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Eigen::Vector3d(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}

std::vector<std::string> read_strings(hid_t g, const std::string& name, const std::string& file) {
  hsize_t n = 0;
  Handle ds = open_ds(g, name, file, n);
  Handle t = str_type();
  std::vector<char*> p(n, nullptr);
  if (n) check(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "'" + file + "': cannot read " + name);
  std::vector<std::string> v;
  for (auto* s : p) v.emplace_back(s ? s : "");
  if (n) {
    Handle sp(H5Dget_space(ds), H5Sclose);
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, p.data());
  }
  return v;
}

void attr_double(hid_t obj, const std::string& name, double v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle at(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!at.valid()) throw IoError("cannot create attribute " + name);
  check(H5Awrite(at, H5T_NATIVE_DOUBLE, &v), "cannot write attribute " + name);
}

void attr_string(hid_t obj, const std::string& name, const std::string& v) {
  Handle t = str_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle at(H5Acreate2(obj, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!at.valid()) throw IoError("cannot create attribute " + name);
  const char* p = v.c_str();
  check(H5Awrite(at, t, &p), "cannot write attribute " + name);
}

double read_attr_double(hid_t obj, const std::string& name, const std::string& file) {
  QuietErrors q;
  Handle at(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!at.valid()) throw IoError("'" + file + "': missing attribute " + name);
  double v = 0;
  check(H5Aread(at, H5T_NATIVE_DOUBLE, &v), "'" + file + "': cannot read attribute " + name);
  return v;
}

std::string read_attr_string(hid_t obj, const std::string& name, const std::string& file) {
  QuietErrors q;
  Handle at(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!at.valid()) throw IoError("'" + file + "': missing attribute " + name);
  Handle t = str_type();
  char* p = nullptr;
  check(H5Aread(at, t, &p), "'" + file + "': cannot read attribute " + name);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

}  // namespace dustcake::experiments::h5
