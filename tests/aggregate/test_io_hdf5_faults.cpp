// Malformed HDF5 aggregate files, written with the raw C API, are rejected with an IoError naming the fault.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/core/error.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;

namespace {
std::string path_of(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake_agg_fault_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
/// Writes a valid file, then applies `edit` to it with the C API, then returns read_hdf5's error message.
std::string fault(const std::string& name, const std::function<void(hid_t)>& edit) {
  BuildOptions o;
  o.kind = Kind::bpca;
  o.grains = 50;
  const std::string p = path_of(name);
  write_hdf5(build(o), p);
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  edit(f);
  H5Fclose(f);
  try {
    read_hdf5(p);
  } catch (const IoError& e) {
    return e.what();
  }
  return "no IoError";
}
void replace_ints(hid_t f, const char* name, std::vector<hsize_t> dims, std::vector<int> v) {
  if (H5Lexists(f, name, H5P_DEFAULT) > 0) H5Ldelete(f, name, H5P_DEFAULT);
  const hid_t sp = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds = H5Dcreate2(f, name, H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(sp);
}
void replace_doubles(hid_t f, const char* name, std::vector<hsize_t> dims, std::vector<double> v) {
  if (H5Lexists(f, name, H5P_DEFAULT) > 0) H5Ldelete(f, name, H5P_DEFAULT);
  const hid_t sp = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(sp);
}
bool has(const std::string& msg, const std::string& part) {
  if (msg.find(part) != std::string::npos) return true;
  MESSAGE(msg);
  return false;
}
}  // namespace

TEST_CASE("aggregate io: malformed HDF5 aggregate files are rejected") {
  CHECK(has(fault("nodata.h5", [](hid_t f) { H5Ldelete(f, "positions", H5P_DEFAULT); }), "missing dataset 'positions'"));
  CHECK(has(fault("noradii.h5", [](hid_t f) { H5Ldelete(f, "radii", H5P_DEFAULT); }), "missing dataset 'radii'"));
  CHECK(has(fault("format.h5", [](hid_t f) { H5Adelete(f, "format"); }), "attribute 'format'"));
  CHECK(has(fault("version.h5",
                  [](hid_t f) {
                    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
                    const int v = 7;
                    H5Awrite(a, H5T_NATIVE_INT, &v);
                    H5Aclose(a);
                  }),
            "format_version 7"));
  CHECK(has(fault("cols.h5", [](hid_t f) { replace_doubles(f, "positions", {50, 2}, std::vector<double>(100, 0.0)); }),
            "'positions' has 2 columns, expected 3"));
  CHECK(has(fault("rows.h5", [](hid_t f) { replace_doubles(f, "radii", {49}, std::vector<double>(49, 6e-7)); }),
            "radii has 49 entries for 50 positions"));
  CHECK(has(fault("negr.h5", [](hid_t f) { replace_doubles(f, "radii", {50}, std::vector<double>(50, -6e-7)); }),
            "must be > 0"));
  CHECK(has(fault("contact.h5", [](hid_t f) { replace_ints(f, "contacts", {1, 2}, {3, 99}); }), "contact 0 = (3, 99)"));
  CHECK(has(fault("mat.h5", [](hid_t f) { replace_ints(f, "material_index", {50}, std::vector<int>(50, 2)); }),
            "material index 2"));
  CHECK(has(fault("state.h5", [](hid_t f) { replace_doubles(f, "contact_twist", {3}, {0, 0, 0}); }), "missing dataset 'contact_n1'"));
  CHECK(has(fault("rank.h5", [](hid_t f) { replace_doubles(f, "radii", {50, 1}, std::vector<double>(50, 6e-7)); }),
            "'radii' has rank 2, expected 1"));
}
