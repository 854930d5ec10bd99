// Aggregate files: bitwise HDF5 round trip, exact XYZ round trip, atomic writes, rejected bad files.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;

namespace {
std::string tmp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake_agg_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
Aggregate sample(bool with_state) {
  BuildOptions o;
  o.kind = Kind::rbd;
  o.grains = 700;
  o.periodic = true;
  o.seed = 9;
  Aggregate a = build(o);
  if (with_state) {
    for (std::size_t c = 0; c < a.contacts.size(); ++c) {
      a.contact_n1.emplace_back(0.1 * c, -1.0 / 3.0, std::nextafter(1.0, 2.0));
      a.contact_n2.emplace_back(-0.5, 1e-300, 2.0 / 7.0);
      a.contact_twist.push_back(1e-3 * std::sqrt(static_cast<double>(c)));
    }
  }
  a.set_provenance("command_line", "dustcake aggregate build rbd \"quoted\" ünïcode");
  return a;
}
void check_same(const Aggregate& a, const Aggregate& b, bool contacts_and_state) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.position[i] == b.position[i]);  // bitwise
    CHECK(a.radius[i] == b.radius[i]);
    CHECK(a.material[i] == b.material[i]);
  }
  CHECK(a.materials == b.materials);
  auto sorted = [](auto v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  CHECK(sorted(a.contacts) == sorted(b.contacts));  // XYZ rebuilds contacts in sorted order
  CHECK(a.periodic == b.periodic);
  if (a.any_periodic()) {
    CHECK(a.box_lo == b.box_lo);
    CHECK(a.box_hi == b.box_hi);
  }
  if (contacts_and_state) {
    CHECK(a.contacts == b.contacts);
    CHECK(a.contact_n1 == b.contact_n1);
    CHECK(a.contact_n2 == b.contact_n2);
    CHECK(a.contact_twist == b.contact_twist);
    CHECK(a.provenance == b.provenance);
    CHECK(a.substrate_contacts == b.substrate_contacts);
    CHECK(a.substrate_z == b.substrate_z);
    CHECK(a.cut.kind == b.cut.kind);
    CHECK(a.cut.centre == b.cut.centre);
    CHECK(a.cut.diameter == b.cut.diameter);
  }
}
}  // namespace

TEST_CASE("aggregate io: HDF5 round trip is bitwise, with and without contact state") {
  for (bool state : {false, true}) {
    const auto a = sample(state);
    const auto path = tmp(state ? "state.h5" : "plain.h5");
    write_hdf5(a, path);
    check_same(a, read_hdf5(path), true);
    check_same(a, read_aggregate(path), true);
  }
  SUBCASE("a cut, and an empty aggregate") {
    BuildOptions o;
    o.kind = Kind::bpca;
    o.grains = 2000;
    CutShape s;
    s.kind = "cylinder";
    s.diameter = 8e-6;
    s.height = 6e-6;
    o.cut = s;
    const auto a = build(o);
    write_hdf5(a, tmp("cut.h5"));
    check_same(a, read_hdf5(tmp("cut.h5")), true);
    Aggregate e;
    e.materials = {"silica-pd08"};
    write_hdf5(e, tmp("empty.h5"));
    CHECK(read_hdf5(tmp("empty.h5")).size() == 0);
  }
}

TEST_CASE("aggregate io: extended XYZ round trip is exact (%.17g) and rebuilds the contacts") {
  const auto a = sample(false);
  write_xyz(a, tmp("a.xyz"));
  const auto b = read_xyz(tmp("a.xyz"));
  check_same(a, b, false);
  const std::string text = to_xyz(a);
  CHECK(text.find("Properties=species:S:1:pos:R:3:radius:R:1:material:I:1:coordination:I:1") != std::string::npos);
  CHECK(text.find("pbc=\"T T F\"") != std::string::npos);
  CHECK(text.find("Lattice=\"") != std::string::npos);
}

TEST_CASE("aggregate io: writes are atomic, a failed write leaves the old file") {
  const auto a = sample(false);
  const auto path = tmp("atomic.h5");
  write_hdf5(a, path);
  Aggregate bad = a;
  bad.radius[3] = -1;
  CHECK_THROWS_AS(write_hdf5(bad, path), IoError);
  CHECK(read_hdf5(path).size() == a.size());
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
  CHECK_THROWS_AS(write_hdf5(a, "/nonexistent-dir/x.h5"), IoError);
}

TEST_CASE("aggregate io: bad files are rejected with a clear IoError") {
  auto msg = [](auto&& f) {
    try {
      f();
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no IoError");
  };
  CHECK(msg([] { read_hdf5(tmp("missing.h5")); }).find("no such file") != std::string::npos);
  io::write_file_atomic(tmp("text.h5"), "not hdf5\n");
  CHECK(msg([] { read_hdf5(tmp("text.h5")); }).find("not an HDF5 file") != std::string::npos);
  // A truncated HDF5 file.
  write_hdf5(sample(false), tmp("full.h5"));
  {
    std::string bytes = io::read_file(tmp("full.h5"));
    io::write_file_atomic(tmp("trunc.h5"), bytes.substr(0, bytes.size() / 3));
  }
  CHECK(msg([] { read_hdf5(tmp("trunc.h5")); }) != "no IoError");
  CHECK(msg([] { read_aggregate(tmp("x.csv")); }).find("unknown aggregate file type") != std::string::npos);

  // XYZ faults.
  const std::string good = to_xyz(sample(false));
  auto xyz = [&](const std::string& t) { return msg([&] { xyz_from_string(t, "bad.xyz"); }); };
  CHECK(xyz("").find("empty") != std::string::npos);
  CHECK(xyz("abc\n").find("number of grains") != std::string::npos);
  CHECK(xyz("2\nProperties=species:S:1:pos:R:3:radius:R:1\nA 0 0 0 1e-6\n").find("expected 2 grain lines") != std::string::npos);
  CHECK(xyz("1\nProperties=species:S:1:pos:R:3:radius:R:1\nA 0 nan 0 1e-6\n").find("not a finite number") != std::string::npos);
  CHECK(xyz("1\nProperties=species:S:1:pos:R:3:radius:R:1\nA 0 0 0 -1e-6\n").find("must be > 0") != std::string::npos);
  CHECK(xyz("1\nLattice=\"1 0 0 0 1 0 0 0 1\"\nA 0 0 0 1e-6\n").find("no Properties") != std::string::npos);
  CHECK(xyz("1\nProperties=species:S:1:pos:R:3\nA 0 0 0\n").find("radius:R:1") != std::string::npos);
  CHECK(xyz("1\nProperties=species:S:1:pos:R:3:radius:R:1:material:I:1 materials=\"a\"\nA 0 0 0 1e-6 3\n").find("material index") != std::string::npos);

  // Validation of in-memory aggregates (the same checks run on every loaded file).
  Aggregate a = sample(true);
  a.contacts[0] = {5, 5};
  CHECK(msg([&] { validate(a, "t"); }).find("need 0 <= i < j") != std::string::npos);
  a = sample(true);
  a.contact_twist.pop_back();
  CHECK(msg([&] { validate(a, "t"); }).find("one entry per contact") != std::string::npos);
  a = sample(false);
  a.position[0].x() = std::nan("");
  CHECK(msg([&] { validate(a, "t"); }).find("non-finite position") != std::string::npos);
}
