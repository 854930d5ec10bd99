// Viewer files: extended XYZ frames with fields and trajectories (OVITO), VTK XML PolyData and ParaView
// collections: counts, exact numbers, per-grain coordination, contacts as lines, atomic completion.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/aggregate/stats.hpp"
#include "dustcake/aggregate/view.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"

using namespace dustcake;
using namespace dustcake::aggregate;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dustcake_view_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Aggregate small(std::uint64_t seed = 3) {
  BuildOptions o;
  o.kind = Kind::bpca;
  o.grains = 40;
  o.seed = seed;
  return build(o);
}

/// The whitespace-separated numbers of the DataArray named `name`.
std::vector<double> array_of(const std::string& vtp, const std::string& name) {
  std::smatch m;
  REQUIRE_MESSAGE(std::regex_search(vtp, m, std::regex("Name=\"" + name + "\"[^>]*>([^<]*)</DataArray>")), name);
  std::istringstream is(m[1].str());
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  return v;
}

int count(const std::string& s, const std::string& part) {
  int n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("view: VTK PolyData has one point per grain, exact radii, per-grain coordination, contacts as lines") {
  const Aggregate a = small();
  GrainFields f;
  f.time = 1.5e-6;
  std::vector<double> speed;
  std::vector<Eigen::Vector3d> vel;
  for (std::size_t i = 0; i < a.size(); ++i) {
    speed.push_back(0.1 * static_cast<double>(i));
    vel.emplace_back(1.0 * static_cast<double>(i), 0, -1);
  }
  f.scalars.emplace_back("speed_m_per_s", speed);
  f.vectors.emplace_back("velocity_m_per_s", vel);
  const std::string v = to_vtp(a, f);
  CHECK(v.find("NumberOfPoints=\"40\"") != std::string::npos);
  CHECK(v.find("NumberOfLines=\"" + std::to_string(a.contacts.size()) + "\"") != std::string::npos);
  CHECK(array_of(v, "radius") == a.radius);
  CHECK(array_of(v, "speed_m_per_s") == speed);
  CHECK(array_of(v, "velocity_m_per_s").size() == 3 * a.size());
  CHECK(array_of(v, "TimeValue") == std::vector<double>{1.5e-6});
  // coordination = contacts per grain; a BPCA aggregate of 40 is a tree: 39 contacts, mean 2 * 39 / 40.
  const auto coord = array_of(v, "coordination");
  double sum = 0;
  for (double c : coord) sum += c;
  CHECK(sum == 2.0 * static_cast<double>(a.contacts.size()));
  CHECK(a.contacts.size() == 39);
  // Points are the positions exactly (%.17g).
  std::smatch m;
  REQUIRE(std::regex_search(v, m, std::regex("<Points>\\s*<DataArray[^>]*>([^<]*)</DataArray>")));
  std::istringstream is(m[1].str());
  for (std::size_t i = 0; i < a.size(); ++i) {
    double x, y, z;
    is >> x >> y >> z;
    CHECK(Eigen::Vector3d(x, y, z) == a.position[i]);
  }
  CHECK(count(v, "<DataArray") == count(v, "</DataArray>"));
  // Bad fields are input errors.
  GrainFields bad;
  bad.scalars.emplace_back("short", std::vector<double>{1, 2});
  CHECK_THROWS_AS(to_vtp(a, bad), InputError);
  GrainFields bad_name;
  bad_name.scalars.emplace_back("a b", speed);
  CHECK_THROWS_AS(to_vtp(a, bad_name), InputError);
}

TEST_CASE("view: contacts across a periodic boundary count for coordination but are not drawn across the box") {
  Aggregate a;
  a.materials = {"silica-pd08"};
  a.periodic = {true, false, false};
  a.box_lo = Eigen::Vector3d(0, -1e-6, -1e-6);
  a.box_hi = Eigen::Vector3d(4e-6, 1e-6, 1e-6);
  a.position = {Eigen::Vector3d(0.5e-6, 0, 0), Eigen::Vector3d(3.5e-6, 0, 0)};  // touching through x = 0
  a.radius = {0.5e-6, 0.5e-6};
  a.material = {0, 0};
  a.contacts = {{0, 1}};
  const std::string v = to_vtp(a);
  CHECK(v.find("NumberOfLines=\"0\"") != std::string::npos);
  CHECK(array_of(v, "coordination") == std::vector<double>{1, 1});
}

TEST_CASE("view: XYZ frames carry Time and the fields as columns, and read back exactly") {
  const Aggregate a = small();
  GrainFields f;
  f.time = 2e-7;
  std::vector<double> s(a.size(), 0.25);
  f.scalars.emplace_back("stress_Pa", s);
  const std::string x = to_xyz(a, f);
  CHECK(x.find("Properties=species:S:1:pos:R:3:radius:R:1:material:I:1:coordination:I:1:stress_Pa:R:1 ") != std::string::npos);
  CHECK(x.find(" Time=1.9999999999999999e-07") != std::string::npos);
  const Aggregate b = xyz_from_string(x);
  CHECK(b.position == a.position);
  CHECK(b.radius == a.radius);
  CHECK(to_xyz(a) == to_xyz(a, GrainFields{}));  // without fields: the one-frame format of before
}

TEST_CASE("view: an XYZ trajectory grows as .partial and is renamed complete by finish()") {
  const fs::path d = scratch("xyz");
  const std::string path = (d / "run.xyz").string();
  Trajectory t(path);
  CHECK(t.format() == Trajectory::Format::xyz);
  for (int k = 0; k < 3; ++k) {
    GrainFields f;
    f.time = 1e-7 * k;
    t.add(small(static_cast<std::uint64_t>(3 + k)), f);
    CHECK(fs::exists(path + ".partial"));
    CHECK_FALSE(fs::exists(path));
  }
  t.finish();
  CHECK_FALSE(fs::exists(path + ".partial"));
  const std::string text = io::read_file(path);
  CHECK(count(text, "Properties=") == 3);
  CHECK(count(text, "\n40\n") + (text.rfind("40\n", 0) == 0) == 3);  // each frame starts with its grain count
  CHECK(t.frames() == 3);
}

TEST_CASE("view: a ParaView collection lists complete frames after every add") {
  const fs::path d = scratch("pvd");
  const std::string path = (d / "run.pvd").string();
  Trajectory t(path);
  CHECK(t.format() == Trajectory::Format::vtk);
  for (int k = 0; k < 3; ++k) {
    GrainFields f;
    f.time = 1e-7 * k;
    t.add(small(), f);
    const std::string pvd = io::read_file(path);  // valid after each frame (a killed run keeps a usable collection)
    CHECK(count(pvd, "<DataSet ") == k + 1);
    CHECK(fs::exists(t.frame_path(static_cast<std::size_t>(k))));
  }
  CHECK(t.frame_path(2) == (d / "run_000002.vtp").string());
  CHECK(io::read_file(path).find("timestep=\"1.9999999999999999e-07\"") != std::string::npos);
  t.finish();
  CHECK_THROWS_AS(Trajectory((d / "run.txt").string()), InputError);
}
