// `dustcake validate` (lib/dustcake/validate/): the checks fail when the engine departs from the contact law by
// more than the stated tolerance (a faulty engine wrapped around the embedded one), pass on the embedded engine,
// skip cleanly on an engine without a protocol; bad set-ups name the parameter; the report's JSON keys.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/validate/validate.hpp"

using namespace dustcake;

namespace {

/// The embedded engine, with optional faults: the drive's contact forces scaled by (1 + force_error); impacts run
/// at v / (1 + speed_error) (the verdicts of a slightly slower impact: v_crit comes out (1 + speed_error) high);
/// the two-grain drive switched off.
class FaultyEngine final : public experiments::Engine {
 public:
  double force_error = 0, speed_error = 0;
  bool drive_feature = true;
  std::string name() const override { return "faulty"; }
  experiments::EngineFeatures features() const override {
    auto f = m_e.features();
    f.two_grain_drive = drive_feature;
    return f;
  }
  experiments::ModelUse use_model(const nbody::ModelConfig& m) const override { return m_e.use_model(m); }
  experiments::CollisionResult collide(const experiments::CollideSetup& s, double v, const std::string& run) override {
    auto r = m_e.collide(s, v / (1 + speed_error), run);
    r.velocity = v;
    return r;
  }
  experiments::ReleaseRecord release(const experiments::ReleasePlan& p, const std::string& run) override {
    return m_e.release(p, run);
  }
  experiments::PairRecord vibrate(const experiments::VibratePlan& p, const std::string& run) override {
    return m_e.vibrate(p, run);
  }
  experiments::WaveResult push(const aggregate::Aggregate& a, const experiments::WavePlan& p,
                               const experiments::WaveSetup& s, const std::string& run) override {
    return m_e.push(a, p, s, run);
  }
  experiments::WallRun compress_walls(const aggregate::Aggregate& a, const experiments::CompressSetup& s,
                                      const experiments::RunControl& rc,
                                      const std::function<void(const experiments::CompressSnapshot&)>& h,
                                      const std::string& run) override {
    return m_e.compress_walls(a, s, rc, h, run);
  }
  experiments::BoxRun compress_box(const aggregate::Aggregate& a, const experiments::IsotropicSetup& s,
                                   const experiments::RunControl& rc, const experiments::BoxHooks& h,
                                   const std::string& run) override {
    return m_e.compress_box(a, s, rc, h, run);
  }
  experiments::DeformRecord deform(const aggregate::Aggregate& a, const experiments::DeformPlan& p,
                                   const std::string& run) override {
    return m_e.deform(a, p, run);
  }
  experiments::DriveRecord drive(const experiments::DrivePlan& p, const std::string& run) override {
    if (!drive_feature) return Engine::drive(p, run);  // the base class's refusal
    auto r = m_e.drive(p, run);
    for (auto& f : r.force) f *= 1 + force_error;
    return r;
  }

 private:
  experiments::EmbeddedEngine m_e;
};

validate::Setup silica(const std::string& only) {
  validate::Setup s;
  s.material = find_material("silica-pd08");
  s.radius = s.material.default_radius;
  s.only = only;
  s.command = "dustcake validate --material silica-pd08";
  return s;
}

const validate::Check& find(const validate::Report& r, const std::string& name) {
  for (const auto& c : r.checks)
    if (c.name == name) return c;
  FAIL("no check " << name);
  throw 0;
}
}  // namespace

TEST_CASE("validate: the JKR checks pass on the engine and fail when its force is off by 1e-3") {
  FaultyEngine e;
  const auto good = validate::run(e, silica("jkr"));
  REQUIRE(good.checks.size() == 6);
  for (const auto& c : good.checks) {
    INFO(c.name << ": analytic " << c.analytic << ", simulated " << c.simulated << ", tolerance " << c.tolerance);
    CHECK(c.status == validate::Status::pass);
    CHECK(!c.tolerance_source.empty());
    CHECK(c.command.find("--only " + c.name) != std::string::npos);
  }
  CHECK(!good.failed());
  e.force_error = 1e-3;  // far above round-off and the sampling bounds, far below anything a plot would show
  const auto bad = validate::run(e, silica("jkr"));
  CHECK(bad.failed());
  CHECK(find(bad, "jkr.force_curve").status == validate::Status::fail);
  CHECK(find(bad, "jkr.pull_off_force").status == validate::Status::fail);
  CHECK(find(bad, "jkr.snap_in_force").status == validate::Status::fail);
  // Where the force vanishes or only the overlap is read, the fault is invisible (the control).
  CHECK(find(bad, "jkr.equilibrium_overlap").status == validate::Status::pass);
  CHECK(find(bad, "jkr.break_overlap").status == validate::Status::pass);
}

TEST_CASE("validate: v_crit 1 % high fails the sticking check (its tolerance is the bisection + Verlet bound)") {
  FaultyEngine e;
  const auto good = validate::run(e, silica("sticking.vcrit_spheres_jkr"));
  REQUIRE(good.checks.size() == 1);
  const auto& g = good.checks.front();
  CHECK(g.status == validate::Status::pass);
  CHECK(g.tolerance / g.analytic < 5e-3);  // 1e-3 bracket + (2 pi / 50)^2 / 8 = 2.0e-3
  e.speed_error = 0.01;
  const auto bad = validate::run(e, silica("sticking.vcrit_spheres_jkr"));
  CHECK(bad.checks.front().status == validate::Status::fail);
  CHECK(bad.checks.front().simulated > 1.005 * bad.checks.front().analytic);
}

TEST_CASE("validate: an engine without the two-grain drive skips those checks with the reason, fails none") {
  FaultyEngine e;
  e.drive_feature = false;
  const auto r = validate::run(e, silica("tangential.sliding_onset"));
  REQUIRE(r.checks.size() == 1);
  CHECK(r.checks.front().status == validate::Status::skipped);
  CHECK(r.checks.front().note.find("faulty engine has no two-grain drive") != std::string::npos);
  CHECK(!r.failed());
  // The refusal of the base class names the engine.
  experiments::DrivePlan p;
  CHECK_THROWS_WITH_AS(e.drive(p, "x"), doctest::Contains("not implemented on the faulty engine"), Error);
}

TEST_CASE("validate: Check::decide, and the set-up errors name the parameter") {
  validate::Check c;
  c.analytic = 1.0;
  c.simulated = 1.01;
  c.tolerance = 0.005;
  c.decide();
  CHECK(c.status == validate::Status::fail);  // a deliberately wrong analytic value
  c.tolerance = 0.02;
  c.decide();
  CHECK(c.status == validate::Status::pass);
  c.decide(false);
  CHECK(c.status == validate::Status::fail);  // the extra condition of a check
  c.simulated = NAN;
  c.decide();
  CHECK(c.status == validate::Status::fail);  // no measurement is no pass

  FaultyEngine e;
  auto s = silica("");
  s.radius = -1e-6;
  CHECK_THROWS_WITH_AS(validate::run(e, s), doctest::Contains("--radius"), InputError);
  s = silica("jkr.nonsense");
  CHECK_THROWS_WITH_AS(validate::run(e, s), doctest::Contains("--only"), InputError);
  s = silica("");
  s.material.surface_energy = -0.1;
  CHECK_THROWS_WITH_AS(validate::run(e, s), doctest::Contains("surface_energy"), InputError);
}

TEST_CASE("validate: the report's JSON keys, and the files it writes") {
  FaultyEngine e;
  const auto r = validate::run(e, silica("waves.chain_speed_n"));
  const std::string j = r.json().dump();
  for (const char* key : {"\"material\"", "\"radius_m\"", "\"checks\"", "\"name\"", "\"analytic\"", "\"simulated\"",
                          "\"unit\"", "\"tolerance\"", "\"tolerance_source\"", "\"pass\"", "\"command\"", "\"plot\""})
    CHECK_MESSAGE(j.find(key) != std::string::npos, key);
  const auto dir = std::filesystem::temp_directory_path() / "dustcake-test-validate";
  std::filesystem::remove_all(dir);
  validate::write_report(r, dir.string());
  for (const char* f : {"report.md", "report.html", "report.json", "waves.chain_speed_n.svg"})
    CHECK_MESSAGE(std::filesystem::exists(dir / f), f);
  std::ifstream in(dir / "report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str().find("<svg") != std::string::npos);  // the plot inline: self-contained
  std::filesystem::remove_all(dir);
}

TEST_CASE("seam: an engine without deformation frames refuses the hooks before any work") {
  // FaultyEngine overrides only the plain deform(): the seam's default deform(..., DeformHooks, ...) must refuse
  // frames (tensile --snapshot/--trajectory) with an InputError naming them, never drop them silently.
  FaultyEngine faulty;
  experiments::Engine& e = faulty;
  aggregate::Aggregate none;  // never read: the refusal comes first
  experiments::DeformPlan plan;
  experiments::DeformHooks hooks;
  bool called = false;
  hooks.on_frame = [&](const experiments::DeformFrame&) { called = true; };
  CHECK_THROWS_WITH_AS(e.deform(none, plan, hooks, ""),
                       doctest::Contains("invalid deformation frames (--snapshot, --trajectory) = requested; allowed: an "
                                         "engine that gives them (the faulty engine gives no frames"),
                       InputError);
  CHECK_FALSE(called);
}
