#include "dustcake/experiments/h5.hpp"

#include "dustcake/core/error.hpp"

namespace dustcake::experiments::h5 {

namespace ioh5 = io::h5;

namespace {

void write_raw(hid_t g, const std::string& name, hid_t mem, hid_t ftype, const std::vector<hsize_t>& dims,
               const void* data, const std::string& file) {
  const std::string ctx = "'" + file + "'";
  ioh5::write_dataset(g, name, ftype, mem, dims, data, ctx).close(ctx);
}

/// Opens dataset `name` (rank 0, 1 or 2, at most 2^28 elements) and returns its element count.
Handle open_ds(hid_t g, const std::string& name, const std::string& file, hsize_t& count) {
  QuietErrors q;
  Handle ds(H5Dopen2(g, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw IoError("'" + file + "': missing dataset " + name);
  Handle sp(H5Dget_space(ds), H5Sclose);
  if (!sp.valid()) ioh5::fail("'" + file + "': dataset " + name);
  const int nd = H5Sget_simple_extent_ndims(sp);
  if (nd < 0 || nd > 2) throw IoError("'" + file + "': dataset " + name + " has an unexpected rank");
  hsize_t dims[2] = {0, 1};
  if (nd > 0 && H5Sget_simple_extent_dims(sp, dims, nullptr) < 0) ioh5::fail("'" + file + "': dataset " + name);
  count = nd == 0 ? 1 : dims[0] * (nd == 2 ? dims[1] : 1);
  if (count > (hsize_t{1} << 28)) throw IoError("'" + file + "': dataset " + name + " is implausibly large");
  return ds;
}

}  // namespace

Handle open_file(const std::string& path) {
  QuietErrors q;
  try {
    return ioh5::open_read(path);
  } catch (const IoError&) {
    throw IoError("cannot open HDF5 file '" + path + "' (missing or not HDF5)");
  }
}

Handle create_group(hid_t parent, const std::string& name, const std::string& file) {
  return ioh5::create_group(parent, name, "'" + file + "'");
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
  const std::string ctx = "'" + file + "'";
  ioh5::write_strings(g, name, v, ctx).close(ctx);
}

std::vector<double> read_doubles(hid_t g, const std::string& name, const std::string& file) {
  hsize_t n = 0;
  Handle ds = open_ds(g, name, file, n);
  std::vector<double> v(n);
  if (n) ioh5::check_status(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "'" + file + "': cannot read " + name);
  return v;
}

std::vector<long long> read_longs(hid_t g, const std::string& name, const std::string& file) {
  hsize_t n = 0;
  Handle ds = open_ds(g, name, file, n);
  std::vector<long long> v(n);
  if (n) ioh5::check_status(H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "'" + file + "': cannot read " + name);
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
  QuietErrors q;
  return ioh5::read_strings(g, name, "'" + file + "'");
}

void attr_double(hid_t obj, const std::string& name, double v) { ioh5::attr_double(obj, name, v, "HDF5 file"); }

void attr_string(hid_t obj, const std::string& name, const std::string& v) {
  ioh5::attr_string(obj, name, v, "HDF5 file");
}

double read_attr_double(hid_t obj, const std::string& name, const std::string& file) {
  QuietErrors q;
  Handle at(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!at.valid()) throw IoError("'" + file + "': missing attribute " + name);
  Handle sp(H5Aget_space(at), H5Sclose);
  if (!sp.valid() || H5Sget_simple_extent_npoints(sp) != 1) throw IoError("'" + file + "': attribute " + name + " is not one number");
  double v = 0;
  ioh5::check_status(H5Aread(at, H5T_NATIVE_DOUBLE, &v), "'" + file + "': cannot read attribute " + name);
  return v;
}

std::string read_attr_string(hid_t obj, const std::string& name, const std::string& file) {
  QuietErrors q;
  return ioh5::read_attr_string(obj, name, "'" + file + "'");
}

}  // namespace dustcake::experiments::h5
