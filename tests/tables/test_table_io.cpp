// Table type, load rules, HDF5 and CSV round trips, bad files.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/reader/seal.hpp"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/io.hpp"
#include "support/approx.hpp"
#include "tables/table_fixtures.hpp"

using namespace dustcake;
using namespace dustcake::tables;
using dustcake::test::TempPath;

namespace {

/// The demo table plus the schema-2 items it lacks: an initial structure, per-sample bounds.
const Table& demo() {
  static const Table t = [] {
    Table d = synthetic_demo_table(777, "test command --flag");
    d.initial.structure = "bcca";
    d.initial.protocol = "BCCA aggregate of 512 grains in a periodic cube (test)";
    d.initial.grains = 512;
    d.initial.references = {"ref one", "ref two"};
    d.provenance.samples[1].bound.assign(d.provenance.samples[1].phi.size(), 0);
    d.provenance.samples[1].bound[3] = 1;
    d.validate();
    return d;
  }();
  return t;
}

/// Small hand-made table for the load rules.
Table small() {
  MaterialInfo m;
  m.name = "tiny";
  m.matrix_density = 2650;
  Table t = make_table(m, {0.1, 0.2, 0.3, 0.4});
  Quantity q;
  q.name = "compressive_strength";
  q.unit = "Pa";
  q.values = {10, 100, 1000, 10000};
  q.valid_phi_min = 0.1;
  q.valid_phi_max = 0.4;
  t.add(q);
  return t;
}

// Edits an HDF5 file in place with the C API (to make bad files), then refreshes its seal as a deliberate
// edit would (the load rules, not the checksum, must then reject it). reseal_hdf5 itself refuses content
// that is not a valid table, so the seal is refreshed by hand here.
void h5_edit(const std::string& path, void (*edit)(hid_t), bool reseal = true) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  edit(f);
  H5Fclose(f);
  if (!reseal) return;
  std::string bytes = io::read_file(path);
  REQUIRE(dustcake::reader::seal::write(bytes));
  io::write_file_atomic(path, bytes);
}
void overwrite_doubles(hid_t f, const char* dset, const std::vector<double>& v) {
  hid_t d = H5Dopen2(f, dset, H5P_DEFAULT);
  REQUIRE(d >= 0);
  REQUIRE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Dclose(d);
}
void set_string_attr(hid_t obj, const char* name, const char* value) {
  H5Adelete(obj, name);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::strlen(value) + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

}  // namespace

TEST_CASE("table: rho and alpha follow phi, validate accepts the demo table") {
  const Table& t = demo();
  CHECK_NOTHROW(t.validate());
  const auto rho = t.rho(), alpha = t.alpha();
  for (size_t i = 0; i < t.phi.size(); ++i) {
    CHECK(rho[i] == t.phi[i] * t.material.matrix_density);
    CHECK(alpha[i] == 1.0 / t.phi[i]);
  }
  CHECK(t.provenance.generator.rfind("dustcake ", 0) == 0);
}

TEST_CASE("table: load rules reject bad content with the item named") {
  CHECK_NOTHROW(small().validate());
  auto rejects = [](Table t, const std::string& needle) {
    try {
      t.validate();
      FAIL("accepted: " << needle);
    } catch (const InputError& e) {
      CHECK_MESSAGE(std::string(e.what()).find(needle) != std::string::npos, std::string(e.what()));
    }
  };
  { Table t = small(); t.phi[2] = 0.2; rejects(t, "strictly increasing"); }
  { Table t = small(); t.phi[3] = 1.0; rejects(t, "0 < phi < 1"); }
  { Table t = small(); t.phi[0] = std::nan(""); rejects(t, "finite"); }
  { Table t = small(); t.quantities[0].values[1] = std::numeric_limits<double>::infinity(); rejects(t, "finite"); }
  { Table t = small(); t.quantities[0].values[2] = 50; rejects(t, "non-decreasing"); }
  { Table t = small(); t.quantities[0].values = {0, 1, 2, 3}; rejects(t, "> 0"); }
  { Table t = small(); t.quantities[0].values.pop_back(); rejects(t, "size"); }
  { Table t = small(); t.quantities[0].valid_phi_max = 0.05; rejects(t, "valid_phi"); }
  { Table t = small(); t.quantities[0].sigma = {1, -1, 1, 1}; rejects(t, "_sigma"); }
  { Table t = small(); t.quantities[0].flags = {0, 1, 4, 0}; rejects(t, "_flag"); }
  { Table t = small(); t.quantities[0].bounds = {0, 1, 3, 0}; rejects(t, "_bound"); }
  { Table t = small(); t.quantities[0].bounds = {0, 1, 2}; rejects(t, "_bound size"); }
  { Table t = small(); t.quantities[0].name = "x_bound"; rejects(t, "quantity name"); }
  { Table t = small(); t.initial.structure = "dla"; rejects(t, "initial.structure"); }
  { Table t = small(); t.quantities[0].name = "x_sigma"; rejects(t, "quantity name"); }
  { Table t = small(); t.quantities[0].unit = ""; rejects(t, "unit"); }
  { Table t = small(); t.material.matrix_density = 0; rejects(t, "matrix_density"); }
  { Table t = small(); t.quantities.push_back(t.quantities[0]); rejects(t, "unique"); }
  {
    // Quantities that may be negative are fine with linear interpolation, but not bulk modulus.
    Table t = small();
    Quantity d;
    d.name = "dalpha_dp";
    d.unit = "Pa-1";
    d.interpolation = Interpolation::pchip_linear;
    d.values = {-1, -0.5, -0.1, -0.01};
    d.valid_phi_min = 0.1;
    d.valid_phi_max = 0.4;
    t.add(d);
    CHECK_NOTHROW(t.validate());
    t.quantities.back().name = "bulk_modulus";
    rejects(t, "> 0");
  }
}

TEST_CASE("table: HDF5 write -> read gives identical numbers and metadata") {
  TempPath p("rt.h5");
  write_hdf5(demo(), p.path);
  const Table r = read_hdf5(p.path);
  CHECK(r.schema_version_read == schema_version);
  CHECK(std::string(schema_version) == "2.0.0");
  // The schema-2 items survive: bounds per node and per sample, the initial structure.
  CHECK(r.at("tensile_strength").any_bound());
  CHECK(r.initial.structure == "bcca");
  CHECK(r.provenance.samples[1].bound[3] == 1);
  dustcake::test::check_same_table(demo(), r, true);
  // And the file read back writes the same again (stable second generation).
  TempPath p2("rt2.h5");
  write_hdf5(r, p2.path);
  dustcake::test::check_same_table(r, read_hdf5(p2.path), true);
}

TEST_CASE("table: CSV round trip is exact and the text is stable") {
  const std::string text = to_csv(demo());
  CHECK(text.rfind("# schema: porous-aggregate-table 2.0.0\n", 0) == 0);
  CHECK(text.find(",tensile_strength_bound") != std::string::npos);
  CHECK(text.find("# initial.structure: bcca\n") != std::string::npos);
  CHECK(text.find("\nphi,rho[kg m-3],alpha,compressive_strength[Pa],compressive_strength_sigma[Pa],compressive_strength_flag,") !=
        std::string::npos);
  const Table r = from_csv(text, "demo.csv");
  dustcake::test::check_same_table(demo(), r, false);
  CHECK(to_csv(r) == text);
  TempPath p("rt.csv");
  write_csv(demo(), p.path);
  CHECK(io::read_file(p.path) == text);
  dustcake::test::check_same_table(demo(), read_table(p.path), false);
}

TEST_CASE("table: the material description (a provisional material says so) survives HDF5 and CSV, absent stays absent") {
  Table t = demo();
  REQUIRE(t.material.description.empty());
  CHECK(to_csv(t).find("material.description") == std::string::npos);  // files without one are unchanged
  t.material.description = "PROVISIONAL, not a calibrated result: a test material";
  TempPath h("desc.h5"), c("desc.csv");
  write_hdf5(t, h.path);
  write_csv(t, c.path);
  CHECK(read_hdf5(h.path).material.description == t.material.description);
  CHECK(read_table(c.path).material.description == t.material.description);
  CHECK(io::read_file(c.path).find("# material.description: PROVISIONAL, not a calibrated result: a test material\n") !=
        std::string::npos);
  dustcake::test::check_same_table(t, read_hdf5(h.path), true);
}

TEST_CASE("table: CSV values that need 17 digits survive") {
  Table t = small();
  t.quantities[0].values = {0.1 + 0.2, 1.0 / 3.0, 2.0 / 3.0 * 1e3, std::nextafter(1e4, 2e4)};
  const Table r = from_csv(to_csv(t));
  CHECK(r.quantities[0].values == t.quantities[0].values);
}

TEST_CASE("table: bad CSV files are rejected with a reason") {
  const std::string good = to_csv(small());
  auto rejects = [](const std::string& text, const std::string& needle) {
    try {
      (void)from_csv(text, "bad.csv");
      FAIL("accepted: " << needle);
    } catch (const Error& e) {
      CHECK_MESSAGE(std::string(e.what()).find(needle) != std::string::npos, std::string(e.what()));
    }
  };
  auto replace = [&](std::string s, const std::string& a, const std::string& b) {
    const auto pos = s.find(a);
    REQUIRE(pos != std::string::npos);
    return s.replace(pos, a.size(), b);
  };
  rejects(replace(good, "porous-aggregate-table 2.0.0", "porous-aggregate-table 3.0.0"), "schema_version");
  rejects(replace(good, "porous-aggregate-table 2.0.0", "porous-aggregate-table 0.9.0"), "schema_version");
  rejects(replace(good, "porous-aggregate-table 2.0.0", "something-else 2.0.0"), "schema");
  rejects(replace(good, "below_range: clamp", "below_range: wrap"), "wrap");
  rejects(good.substr(0, good.size() - 8), "fields");  // truncated last row
  rejects(replace(good, "\n0.20000000000000001,", "\nnan,"), "finite");
  rejects(replace(good, "\n0.20000000000000001,", "\n0.10000000000000001,"), "strictly increasing");
  rejects("phi,rho\n0.1,1\n", "schema");
}

TEST_CASE("table: bad HDF5 files are rejected with a reason") {
  TempPath p("bad.h5");
  auto rejects = [&](void (*edit)(hid_t), const std::string& needle) {
    write_hdf5(small(), p.path);
    if (edit) h5_edit(p.path, edit);
    try {
      (void)read_hdf5(p.path);
      FAIL("accepted: " << needle);
    } catch (const Error& e) {
      CHECK_MESSAGE(std::string(e.what()).find(needle) != std::string::npos, std::string(e.what()));
    }
  };
  rejects([](hid_t f) { H5Ldelete(f, "/grid/phi", H5P_DEFAULT); }, "/grid/phi is missing");
  rejects([](hid_t f) { H5Ldelete(f, "/properties", H5P_DEFAULT); }, "/properties");
  rejects([](hid_t f) { H5Ldelete(f, "/material", H5P_DEFAULT); }, "/material");
  rejects([](hid_t f) { set_string_attr(f, "schema_version", "3.0.0"); }, "schema_version");
  rejects([](hid_t f) { set_string_attr(f, "schema", "other"); }, "schema");
  rejects([](hid_t f) { overwrite_doubles(f, "/grid/phi", {0.1, 0.3, 0.2, 0.4}); }, "grid");
  rejects([](hid_t f) { overwrite_doubles(f, "/properties/compressive_strength", {10, NAN, 1000, 10000}); }, "finite");
  rejects([](hid_t f) { overwrite_doubles(f, "/properties/compressive_strength", {10, 5, 1000, 10000}); }, "non-decreasing");
  rejects([](hid_t f) { overwrite_doubles(f, "/grid/rho", {1, 2, 3, 4}); }, "/grid/rho");
  rejects([](hid_t f) {
    hid_t d = H5Dopen2(f, "/properties/compressive_strength", H5P_DEFAULT);
    H5Adelete(d, "units");
    H5Dclose(d);
  }, "units");
  // Truncated: the first half of a valid file.
  write_hdf5(small(), p.path);
  const std::string bytes = io::read_file(p.path);
  {
    std::ofstream o(p.path, std::ios::binary | std::ios::trunc);
    o << bytes.substr(0, bytes.size() / 2);
  }
  CHECK_THROWS_AS((void)read_hdf5(p.path), IoError);
  CHECK_THROWS_AS((void)read_table("/nonexistent/dir/x.h5"), IoError);
}

TEST_CASE("table: writers refuse invalid tables and leave no file") {
  TempPath p("refused.h5");
  Table t = small();
  t.quantities[0].values[1] = std::nan("");
  CHECK_THROWS_AS(write_hdf5(t, p.path), InputError);
  CHECK_FALSE(std::ifstream(p.path).good());
  CHECK_THROWS_AS(write_csv(t, p.path), InputError);
  CHECK_FALSE(std::ifstream(p.path).good());
}

TEST_CASE("table: evaluate applies interpolation, flags and range policies") {
  Table t = small();  // Sigma = 10, 100, 1000, 10000 Pa at phi = 0.1 .. 0.4
  Quantity& q = *t.find("compressive_strength");
  q.valid_phi_min = 0.15;
  q.valid_phi_max = 0.35;
  q.below = RangePolicy::clamp;
  q.above = RangePolicy::inf;
  // Nodes: exact stored values, flags for outside the validated range.
  const auto e0 = evaluate(t, q, 0.1);
  CHECK(e0.value == 10.0);
  CHECK(e0.flags == DUSTCAKE_FLAG_BELOW_VALID);
  CHECK(evaluate(t, q, 0.3).value == 1000.0);
  CHECK(evaluate(t, q, 0.3).flags == 0);
  const auto lo = evaluate(t, q, 0.05);
  CHECK(lo.value == 10.0);
  CHECK(lo.dvalue == 0.0);
  CHECK(lo.flags == (DUSTCAKE_FLAG_BELOW_VALID | DUSTCAKE_FLAG_BELOW_GRID));
  const auto hi = evaluate(t, q, 0.5);
  CHECK(std::isinf(hi.value));
  CHECK(hi.flags == (DUSTCAKE_FLAG_ABOVE_VALID | DUSTCAKE_FLAG_ABOVE_GRID));
  q.above = RangePolicy::error;
  CHECK_THROWS_AS((void)evaluate(t, q, 0.5), DomainError);
  CHECK_THROWS_AS((void)evaluate(t, q, -0.1), InputError);
  // Power-law extrapolation continues with the end slope in log-log.
  q.above = RangePolicy::extrapolate_loglog;
  const auto end = evaluate(t, q, 0.4);
  const double s = end.dvalue * 0.4 / end.value;
  CHECK_REL(evaluate(t, q, 0.5).value, 1e4 * std::pow(0.5 / 0.4, s), 1e-14);
}
