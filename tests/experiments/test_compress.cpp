// Compression between walls: the max-of-N pressure filter, the inner-cylinder filling factor on known
// configurations, cross-section measures, and checkpoint/resume equality.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/compress.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double r0 = 0.6e-6;

/// Two grains stacked on the z axis at the equilibrium distance 2 r0 - delta0, touching.
aggregate::Aggregate stack2() {
  const auto m = find_material("silica-pd08");
  const double d = aggregate::contact_distance(m, r0, r0);
  aggregate::Aggregate a;
  a.position = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, d)};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}};
  return a;
}

aggregate::Aggregate small_cake() {
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::bpca;
  o.grains = 40;
  o.seed = 3;
  return aggregate::build(o);
}
}  // namespace

TEST_CASE("MaxFilter: maximum of the last N values (PD08 max-of-ten)") {
  MaxFilter f(3);
  CHECK(f.max() == 0.0);
  f.push(-2.0);
  CHECK(f.max() == -2.0);  // fewer than N pushed: max of those (not of the zero-initialised buffer)
  f.push(5.0);
  f.push(1.0);
  CHECK(f.max() == 5.0);
  f.push(0.5);  // window {5, 1, 0.5}
  CHECK(f.max() == 5.0);
  f.push(0.25);  // window {1, 0.5, 0.25}: the 5 has left
  CHECK(f.max() == 1.0);
  MaxFilter one(1);  // N = 1: no filtering
  one.push(3.0);
  one.push(-1.0);
  CHECK(one.max() == -1.0);
  CHECK_THROWS_AS(MaxFilter(0), InputError);
}

TEST_CASE("inner-cylinder filling factor of two stacked grains between walls is exact") {
  // Both grains lie entirely inside the inner cylinder (R_in = 3 r0, R_in - r0 = 2 r0 > r0), the walls touch the
  // outer surfaces, so phi = 2 (4/3 pi r0^3) / (pi R^2 h) with h = the grain stack's extent 2 r0 + d.
  const auto a = stack2();
  const double h = a.position[1].z() + 2 * r0;
  for (auto kind : {WallKind::flat, WallKind::grains}) {
    CompressSetup s;
    s.walls = kind;
    s.inner_radius = 3 * r0;
    Compression c(a, s);
    CHECK_REL(c.height(), h, 1e-12);
    const auto [phi, phi_n] = c.filling_factor();
    CHECK_REL(phi, 2 * (4.0 / 3.0) * pi * r0 * r0 * r0 / (pi * 9 * r0 * r0 * h), 1e-10);
    CHECK_REL(phi_n, 2 * (4.0 / 3.0) * pi * r0 * r0 * r0 / (pi * 4 * r0 * r0 * h), 1e-10);
  }
}

TEST_CASE("inner cylinder cutting through grains: half of an off-axis pair counts") {
  // Grain 0 on the axis, grain 1 at distance d along x. R = d + r0: grain 1 is tangent to the cylinder wall
  // from inside, so both count whole. The narrow cylinder (R - r0 = d) passes through grain 1's centre.
  auto a = stack2();
  const double d = a.position[1].z();
  a.position[1] = Eigen::Vector3d(d, 0, 0);
  a.cut.kind = "cylinder";  // the axis is the cut's (through grain 0), not the centroid
  a.cut.centre = Eigen::Vector3d::Zero();
  a.cut.diameter = 2 * (d + r0);
  a.cut.height = 2 * r0;
  CompressSetup s;
  s.walls = WallKind::flat;
  s.inner_radius = d + r0;  // grain 1 tangent to the cylinder wall from inside; narrow cylinder cuts it
  Compression c(a, s);
  const double h = 2 * r0;
  const auto [phi, phi_n] = c.filling_factor();
  const double R = d + r0;
  CHECK_REL(phi, 2 * (4.0 / 3.0) * pi * r0 * r0 * r0 / (pi * R * R * h), 1e-9);
  // Narrow cylinder radius d through grain 1's centre: grain 0 whole, grain 1 a bit less than half
  // (the cylinder wall is convex towards it), more than 0.45 of it.
  const double v = 4.0 / 3.0 * pi * r0 * r0 * r0, Rn = d;
  const double frac1 = (phi_n * pi * Rn * Rn * h - v) / v;
  CHECK(frac1 < 0.5);
  CHECK(frac1 > 0.45);
  // Without a cut, the axis is the centroid of the cross-section (between the grains).
  a.cut = {};
  Compression c2(a, s);
  CHECK(c2.filling_factor().second > phi_n);
}

TEST_CASE("convex hull and cross-section of known point sets") {
  Hull2 h = convex_hull({{0, 0}, {2, 0}, {2, 1}, {0, 1}, {1, 0.5}, {1, 0}});
  CHECK(h.vertices.size() == 4);
  CHECK_REL(h.area, 2.0, 1e-14);
  CHECK_REL(h.perimeter, 6.0, 1e-14);
  // One grain: the hull is the point, the cross-section the disc pi r^2.
  std::vector<Eigen::Vector3d> x{{0, 0, 0}};
  std::vector<double> r{r0};
  const auto cs = cross_section(x, r, {0});
  CHECK_REL(cs.hull, pi * r0 * r0, 1e-14);
  CHECK_REL(cs.gyration, pi * r0 * r0, 1e-14);
  // A square of four grains at (+-L, +-L): hull A = (2L)^2 + 8 L r + pi r^2; gyration <rho^2> = 2 L^2.
  const double L = 3e-6;
  x = {{-L, -L, 0}, {L, -L, 0}, {L, L, 0}, {-L, L, 0}};
  r.assign(4, r0);
  const auto cs4 = cross_section(x, r, {0, 1, 2, 3});
  CHECK_REL(cs4.hull, 4 * L * L + 8 * L * r0 + pi * r0 * r0, 1e-12);
  CHECK_REL(cs4.gyration, pi * std::pow(2 * L + r0, 2), 1e-12);
}

TEST_CASE("compression: the walls start in contact range and the force is compressive") {
  CompressSetup s;
  s.walls = WallKind::flat;
  s.wall_speed = 2.0;  // fast, so that the short test sees contacts
  s.start_contacts = 1;
  s.sample_travel = 2e-9;
  auto cake = small_cake();
  Compression c(cake, s);
  const double h0 = c.height();
  c.advance(4000);
  CHECK_REL(h0 - c.height(), s.wall_speed * c.system().time(), 1e-9);
  REQUIRE(!c.samples().empty());
  double fmax = 0;
  for (const auto& x : c.samples()) fmax = std::max(fmax, x.force_filtered);
  CHECK(fmax > 0.0);
  for (const auto& x : c.samples()) {
    CHECK(x.filling_factor > 0.0);
    CHECK(x.filling_factor_error >= 0.0);
  }
}

TEST_CASE("checkpoint + resume continues bitwise like the uninterrupted run") {
  CompressSetup s;
  s.walls = WallKind::grains;
  s.wall_speed = 2.0;
  s.start_contacts = 1;
  s.sample_travel = 2e-9;
  s.wall_gap = 0.3e-6;  // the walls reach the cake during the run: contact formation before and after the checkpoint
  const auto cake = small_cake();
  const long N = 3000;
  Compression a(cake, s);
  a.advance(2 * N);
  Compression b(cake, s);
  b.advance(N);
  const std::string path = "test_compress_ckpt.h5";
  write_checkpoint(path, b.checkpoint());
  Compression c(read_checkpoint(path));
  std::remove(path.c_str());
  c.advance(N);
  REQUIRE(c.steps() == a.steps());
  CHECK(c.system().time() == a.system().time());
  bool same = true;
  for (std::size_t i = 0; i < a.system().size(); ++i)
    same = same && a.system().positions()[i] == c.system().positions()[i] &&
           a.system().velocities()[i] == c.system().velocities()[i] &&
           a.system().angular_velocities()[i] == c.system().angular_velocities()[i];
  CHECK(same);
  REQUIRE(a.samples().size() == c.samples().size());
  CHECK(a.samples().size() > 2);
  bool same_samples = true;
  for (std::size_t k = 0; k < a.samples().size(); ++k)
    same_samples = same_samples && a.samples()[k].pressure == c.samples()[k].pressure &&
                   a.samples()[k].filling_factor == c.samples()[k].filling_factor;
  CHECK(same_samples);
  CHECK(a.system().contacts().size() == c.system().contacts().size());
  CHECK(a.system().events().onsets == c.system().events().onsets);
  CHECK(a.system().energies().dissipated.total() == c.system().energies().dissipated.total());
  CHECK(b.system().events().onsets > 0);                             // events before the checkpoint
  CHECK(c.system().events().onsets > b.system().events().onsets);    // and after it
}

TEST_CASE("compression set-up errors name the parameter") {
  CompressSetup s;
  s.wall_speed = -1;
  CHECK_THROWS_WITH_AS(Compression(small_cake(), s), doctest::Contains("--speed"), InputError);
  CompressSetup t;
  t.filter_steps = 0;
  CHECK_THROWS_WITH_AS(Compression(small_cake(), t), doctest::Contains("--filter"), InputError);
  CHECK_THROWS_AS(parse_wall_kind("round"), InputError);
  CHECK_THROWS_AS(read_checkpoint("/nonexistent/x.h5"), IoError);
}
