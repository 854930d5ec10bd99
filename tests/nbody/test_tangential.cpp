// Wada et al. 2007 rolling/sliding/twisting sub-models: forces and torques against finite differences of
// the spring energies, the thresholds at the critical displacements, and E_roll per quarter turn.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;

contact::PairProperties silica_pair(bool flat = false) {
  return contact::pair_properties(find_material("silica-pd08"), r0,
                                  flat ? contact::Geometry::sphere_flat : contact::Geometry::sphere_sphere);
}

ContactGeometry sphere_geometry(const Vector3d& x1, const Vector3d& x2, double r1, double r2) {
  ContactGeometry g;
  g.x1 = x1;
  g.r1 = r1;
  g.r2 = r2;
  const Vector3d dx = x2 - x1;
  g.d = dx.norm();
  g.n = dx / g.d;
  g.w1.setZero();
  g.w2.setZero();
  g.wall_point.setZero();
  return g;
}

ContactGeometry flat_geometry(const Vector3d& x1, double r1) {
  // Wall z = 0 with normal +z; the grain sits above it.
  ContactGeometry g;
  g.x1 = x1;
  g.r1 = r1;
  g.r2 = std::numeric_limits<double>::infinity();
  g.flat = true;
  g.n = -Vector3d::UnitZ();
  g.d = x1.z();
  g.wall_point.setZero();
  g.w1.setZero();
  g.w2.setZero();
  return g;
}

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  return Vector3d(N(rng), N(rng), N(rng)).normalized();
}

// Torque by central finite differences of U under a small rotation of pointer 1 (or 2) about each axis.
template <class EnergyFn>
Vector3d fd_torque(EnergyFn U, ContactState s, bool second, double h) {
  Vector3d M;
  for (int k = 0; k < 3; ++k) {
    ContactState sp = s, sm = s;
    Vector3d& np = second ? sp.n2 : sp.n1;
    Vector3d& nm = second ? sm.n2 : sm.n1;
    np = rotate(np, h * Vector3d::Unit(k));
    nm = rotate(nm, -h * Vector3d::Unit(k));
    M[k] = -(U(sp) - U(sm)) / (2.0 * h);
  }
  return M;
}
}  // namespace

TEST_CASE("wada springs: forces and torques are the gradients of the spring energies") {
  const auto p = silica_pair();
  std::mt19937_64 rng(7);
  RollingWada roll;
  SlidingWada slide;
  TwistingWada twist;
  roll.precompute(0, p);
  slide.precompute(0, p);
  twist.precompute(0, p);
  for (int trial = 0; trial < 5; ++trial) {
    const Vector3d x1(0, 0, 0);
    const Vector3d n = random_unit(rng);
    const Vector3d x2 = x1 + (2 * r0 - p.jkr.delta0) * n;
    ContactState s;
    // Pointers displaced from +-n by rotations of a few 1e-3 rad (elastic regime, generic directions).
    s.n1 = rotate(n, 3e-3 * random_unit(rng));
    s.n2 = rotate(-n, 3e-3 * random_unit(rng));
    s.hist[0] = 0.004;
    const ContactGeometry g = sphere_geometry(x1, x2, r0, r0);
    TangentialResult tr, ts, tt;
    roll.compute(0, g, s, tr);
    slide.compute(0, g, s, ts);
    twist.compute(0, g, s, tt);
    const double h = 1e-7;
    auto Ur = [&](const ContactState& st) { return roll.energy(0, g, st); };
    auto Us = [&](const ContactState& st) { return slide.energy(0, g, st); };
    const Vector3d Mr1 = fd_torque(Ur, s, false, h), Mr2 = fd_torque(Ur, s, true, h);
    const Vector3d Ms1 = fd_torque(Us, s, false, h), Ms2 = fd_torque(Us, s, true, h);
    CHECK_REL(tr.M1.norm(), Mr1.norm(), 1e-6);
    CHECK(dustcake::test::abs_small((tr.M1 - Mr1).norm() / Mr1.norm(), 1e-6));
    CHECK(dustcake::test::abs_small((tr.M2 - Mr2).norm() / Mr2.norm(), 1e-6));
    CHECK(dustcake::test::abs_small(tr.F1.norm(), 0.0));  // rolling is a pure torque
    CHECK(dustcake::test::abs_small((ts.M1 - Ms1).norm() / Ms1.norm(), 1e-6));
    CHECK(dustcake::test::abs_small((ts.M2 - Ms2).norm() / Ms2.norm(), 1e-6));
    // Sliding force: -dU/dx1 through n = (x2 - x1)/d.
    Vector3d F_fd;
    const double hx = 1e-13;
    for (int k = 0; k < 3; ++k) {
      const auto gp = sphere_geometry(x1 + hx * Vector3d::Unit(k), x2, r0, r0);
      const auto gm = sphere_geometry(x1 - hx * Vector3d::Unit(k), x2, r0, r0);
      F_fd[k] = -(slide.energy(0, gp, s) - slide.energy(0, gm, s)) / (2 * hx);
    }
    CHECK(dustcake::test::abs_small((ts.F1 - F_fd).norm() / F_fd.norm(), 1e-5));
    // Angular momentum: sum of torques about the origin vanishes, x1 x F1 + x2 x (-F1) + M1 + M2 = 0.
    const Vector3d L = x1.cross(ts.F1) + x2.cross(-ts.F1) + ts.M1 + ts.M2;
    CHECK(dustcake::test::abs_small(L.norm() / ts.M1.norm(), 1e-9));
    // Twisting: M1 = -k_t phi n = -dU/d(theta1 . n).
    CHECK_REL(tt.M1.dot(g.n), -p.k_t * 0.004, 1e-12);
    CHECK(dustcake::test::abs_small((tt.M1 + tt.M2).norm(), 0.0));
  }
}

TEST_CASE("wada sliding on a flat wall: force and torque are the gradients of U") {
  const auto p = silica_pair(true);
  SlidingWada slide;
  slide.precompute(0, p);
  std::mt19937_64 rng(11);
  const Vector3d x1(1e-7, -2e-7, r0 - p.jkr.delta0);
  ContactState s;
  s.n1 = rotate(-Vector3d::UnitZ(), 2e-3 * random_unit(rng));
  s.n2 = Vector3d::UnitZ();
  s.anchor = Vector3d(1e-7 + 3e-10, -2e-7 - 1e-10, 0);
  const auto g = flat_geometry(x1, r0);
  TangentialResult t;
  slide.compute(0, g, s, t);
  Vector3d F_fd;
  const double hx = 1e-13;
  for (int k = 0; k < 3; ++k) {
    F_fd[k] = -(slide.energy(0, flat_geometry(x1 + hx * Vector3d::Unit(k), r0), s) -
                slide.energy(0, flat_geometry(x1 - hx * Vector3d::Unit(k), r0), s)) /
              (2 * hx);
  }
  CHECK(dustcake::test::abs_small((t.F1 - F_fd).norm() / F_fd.norm(), 1e-5));
  auto Us = [&](const ContactState& st) { return slide.energy(0, g, st); };
  const Vector3d M_fd = fd_torque(Us, s, false, 1e-7);
  CHECK(dustcake::test::abs_small((t.M1 - M_fd).norm() / M_fd.norm(), 1e-6));
}

TEST_CASE("wada rolling: a grain rolled around a fixed neighbour dissipates E_roll per quarter turn") {
  // No-slip rolling of grain 2 (radius r0) on a fixed grain 1 (radius r0): when the centre of 2 has moved by
  // an angle theta around 1, grain 2 has turned by 2 theta. The rolling displacement grows at R |d(2 theta)|;
  // beyond xi_crit every quarter turn (pi/2 of relative rotation) dissipates k_r xi_crit R pi/2 = E_roll.
  const auto p = silica_pair();
  RollingWada roll;
  SlidingWada slide;
  roll.precompute(0, p);
  slide.precompute(0, p);
  ContactState s;
  s.n1 = Vector3d::UnitX();
  s.n2 = -Vector3d::UnitX();
  const double d = 2 * r0 - p.jkr.delta0;
  const double dtheta = 2e-6;  // rad of orbit per increment (booked surplus ~ R dtheta / xi_crit = 3e-4)
  double diss = 0, diss_at_start = 0, max_zeta = 0, M_at_end = 0;
  const double theta_start = 0.05, theta_end = theta_start + std::numbers::pi / 4;  // quarter turn of grain 2
  bool started = false;
  for (double theta = dtheta; theta <= theta_end + 0.5 * dtheta; theta += dtheta) {
    s.n2 = rotate(s.n2, 2 * dtheta * Vector3d::UnitZ());
    const auto g = sphere_geometry(Vector3d::Zero(), d * Vector3d(std::cos(theta), std::sin(theta), 0), r0, r0);
    diss += roll.plastic_update(0, g, s);
    max_zeta = std::max(max_zeta, slide.displacement(g, s).norm());
    if (!started && theta >= theta_start) {
      started = true;
      diss_at_start = diss;
    }
    TangentialResult t;
    roll.compute(0, g, s, t);
    M_at_end = t.M1.norm();
  }
  MESSAGE("E_roll measured " << diss - diss_at_start << " J, closed form " << p.E_roll << " J");
  CHECK_REL(diss - diss_at_start, p.E_roll, 1e-3);
  CHECK_REL(p.E_roll, 8.883e-16, 1e-3);  // physics.md table C, 8.883e-9 erg
  // Beyond the threshold the rolling torque stays at M_crit = k_r R xi_crit (5.655e-9 dyn cm).
  // (times cos of the pointer half-angle, sqrt(1 - (xi_crit/2R)^2) = 1 - 5.6e-6: exact pointer geometry)
  CHECK_REL(M_at_end, p.k_r * p.jkr.R * p.xi_roll, 1e-5);
  CHECK_REL(M_at_end, 5.655e-16, 1e-3);
  // No-slip rolling of equal spheres leaves the sliding displacement at zero (the update keeps n1 - n2 aligned).
  CHECK(dustcake::test::abs_small(max_zeta / p.xi_slide, 1e-6));
}

TEST_CASE("wada rolling on a flat: E_roll per quarter turn with R = r0") {
  const auto p = silica_pair(true);
  RollingWada roll;
  roll.precompute(0, p);
  ContactState s;
  s.n1 = -Vector3d::UnitZ();
  s.n2 = Vector3d::UnitZ();
  const auto g = flat_geometry(Vector3d(0, 0, r0 - p.jkr.delta0), r0);
  double diss = 0, diss0 = 0;
  const double dphi = 2e-6, phi0 = 0.05;
  for (double phi = dphi; phi <= phi0 + std::numbers::pi / 2 + 0.5 * dphi; phi += dphi) {
    s.n1 = rotate(s.n1, dphi * Vector3d::UnitY());
    diss += roll.plastic_update(0, g, s);
    if (std::abs(phi - phi0) < 0.5 * dphi) diss0 = diss;
  }
  CHECK_REL(diss - diss0, p.E_roll, 1e-3);
  CHECK_REL(p.E_roll, 1.777e-15, 1e-3);  // physics.md table C: 1.777e-8 erg for a sphere on a flat
}

TEST_CASE("wada sliding and twisting: elastic below, capped at the critical displacement") {
  const auto p = silica_pair();
  SlidingWada slide;
  TwistingWada twist;
  slide.precompute(0, p);
  twist.precompute(0, p);
  const double d = 2 * r0 - p.jkr.delta0;
  SUBCASE("sliding") {
    ContactState s;
    s.n1 = Vector3d::UnitX();
    s.n2 = -Vector3d::UnitX();
    // Translate grain 2 along y (pointers fixed): zeta = -y (to first order).
    double diss = 0, first_diss_y = -1, F_end = 0;
    for (double y = 1e-12; y < 3 * p.xi_slide; y += 1e-12) {
      const auto g = sphere_geometry(Vector3d::Zero(), Vector3d(std::sqrt(d * d - y * y), y, 0), r0, r0);
      const double dd = slide.plastic_update(0, g, s);
      if (dd > 0 && first_diss_y < 0) first_diss_y = y;
      diss += dd;
      TangentialResult t;
      slide.compute(0, g, s, t);
      F_end = t.F1.norm();
    }
    // Dissipation starts when |zeta| reaches xi_s,crit = (2 - nu) a0/(16 pi) (4.80 A for PD08 silica).
    CHECK_REL(first_diss_y, p.xi_slide, 2e-3);
    CHECK_REL(p.xi_slide, 4.80e-10, 2e-3);
    // Force at the threshold k_s xi_s,crit (3.189e-2 dyn), times the lever s.n/d = 2 r0 / d.
    CHECK_REL(F_end, p.k_s * p.xi_slide * (2 * r0 / d), 1e-4);
    CHECK_REL(p.k_s * p.xi_slide, 3.189e-7, 1e-3);
    CHECK(diss > 0);
  }
  SUBCASE("twisting") {
    ContactState s;
    twist.init_contact(s);
    auto g = sphere_geometry(Vector3d::Zero(), Vector3d(d, 0, 0), r0, r0);
    g.w1 = Vector3d(1e4, 0, 0);  // spin of grain 1 about n
    double diss = 0, first = -1, phi = 0;
    for (int k = 0; k < 2000; ++k) {
      twist.advance(g, s, 2e-9);  // 2e-5 rad per increment
      phi += 2e-5;
      const double dd = twist.plastic_update(0, g, s);
      if (dd > 0 && first < 0) first = phi;
      diss += dd;
    }
    CHECK_REL(first, 1.0 / (16 * std::numbers::pi), 2e-3);  // phi_crit = 0.0199 rad
    TangentialResult t;
    twist.compute(0, g, s, t);
    CHECK_REL(t.M1.norm(), p.k_t * p.phi_twist, 1e-12);
    // Beyond the threshold each radian costs k_t phi_crit.
    CHECK_REL(diss, p.k_t * p.phi_twist * (0.04 - p.phi_twist), 2e-3);
  }
}

TEST_CASE("engine: a grain driven round a fixed neighbour dissipates E_roll per quarter turn (dynamics)") {
  // Grain 0 fixed (prescribed), grain 1 pushed by a constant force along +y (3x the rolling threshold force
  // M_crit/r0, 1 % of the sliding threshold): it rolls round grain 0 without slipping. Between orbit angles
  // theta_a and theta_a + pi/4 grain 1 turns by pi/2 relative to grain 0 and the rolling channel must gain E_roll.
  const auto p = silica_pair();
  aggregate::Aggregate a;
  const double d = 2 * r0 - p.jkr.delta0;
  a.position = {Vector3d::Zero(), Vector3d(d, 0, 0)};
  a.radius = {r0, r0};
  a.material = {0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}};
  EngineOptions o;
  o.model = ModelConfig{};
  System sys(a, o);
  sys.set_prescribed(0, Vector3d::Zero());
  const double M_crit = p.k_r * p.jkr.R * p.xi_roll;
  sys.set_external_force(1, Vector3d(0, 3 * M_crit / r0, 0));
  auto theta = [&] { return std::atan2(sys.positions()[1].y(), sys.positions()[1].x()); };
  double D_a = -1, D_b = -1;
  const double th_a = 0.1, th_b = th_a + std::numbers::pi / 4;
  bool bonded = true;
  while (sys.time() < 1e-5 && D_b < 0 && bonded) {
    sys.step();
    bonded = sys.contacts().size() == 1;
    if (D_a < 0 && theta() >= th_a) D_a = sys.energies().dissipated.rolling;
    if (D_b < 0 && theta() >= th_b) D_b = sys.energies().dissipated.rolling;
  }
  REQUIRE(bonded);
  REQUIRE(D_b > 0);
  MESSAGE("rolling dissipation over a quarter turn: " << D_b - D_a << " J; E_roll = " << p.E_roll << " J");
  CHECK_REL(D_b - D_a, p.E_roll, 1e-3);
  CHECK(sys.energies().dissipated.sliding == 0.0);  // no slip
}
