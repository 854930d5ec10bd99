// Probes of the real LAMMPS (`lmp`, 29 Sep 2021 - Update 2): two grains (and a grain on a wall) with
// dustcake's mapped coefficients, expected values from contact:: functions and the rules of
// docs/lammps.md. Each probe is one short lmp run (well under a second).
//
// Tolerances. LAMMPS solves delta = a^2/R - 2 sqrt(pi gamma a/E*) for a in closed form (cubic roots in double
// with cancellation), so its F_ne agrees with contact::force_of_radius to ~1e-10 relative; we allow 1e-8 Fc
// (absolute, since F crosses zero at delta0). Printed values carry 20 digits ("$(...)" formatting), so I/O adds
// nothing. Step-sampled quantities (pull-off distance, work) get tolerances from the sampling step.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/contact/pair.hpp"
#include "dustcake/lammps/mapping.hpp"
#include "support/approx.hpp"
#include "lammps/lammps_probe.hpp"

using namespace dustcake;
using lammps::fmt;

namespace {

constexpr double r0 = 0.6e-6;  // PD08 monomer radius [m]

struct Setup {
  Material m = find_material("silica-pd08");
  lammps::GranularCoefficients c;
  lammps::GranularCoefficients wall;
  Setup() {
    lammps::MappingOptions o;
    o.damping = lammps::Damping::none;  // static probes: no velocity, no damping
    c = lammps::map_pair(m, r0, m, r0, o);
    wall = lammps::map_pair(m, r0, m, std::numeric_limits<double>::infinity(), o);
  }
  std::string grains(double x2, int type2 = 1) const {
    std::string s = test::probe_preamble(2, 1e-5);
    s += test::probe_atom(1, 0, 0, 0) + test::probe_atom(type2, x2, 0, 0);
    s += "set group all diameter " + fmt(2 * r0) + " density " + fmt(m.density) + "\n";
    s += "pair_style granular\n";
    return s;
  }
  std::string neigh() const { return "neighbor 1e-7 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 1e-9\n"; }
};

}  // namespace

TEST_CASE("lammps probe: snap-in only for r < R_i + R_j (strict), onto F = -(8/9) Fc") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.c.pair.jkr;
  const double x_in = 2 * r0 * (1 - 1e-12);
  std::string in = s.grains(2 * r0) + "pair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh();
  in += "print \"# x f\" file probe.out screen no\n";
  in += "run 0\nprint \"$(x[2]) $(fx[2])\" append probe.out screen no\n";
  in += "set atom 2 x " + fmt(x_in) + "\nrun 0\nprint \"$(x[2]) $(fx[2])\" append probe.out screen no\n";
  const auto t = test::run_probe("snapin", in);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0][1] == 0.0);  // exactly touching: no contact
  // A hair inside: F = F(delta = 2 r0 1e-12) = -(8/9) Fc to first order (dF/d delta * delta ~ 1e-9 Fc).
  CHECK_REL(t.rows[1][1], j.force(2 * r0 - x_in), 1e-8);
  CHECK_REL(t.rows[1][1], -8.0 / 9.0 * j.Fc, 1e-6);
}

TEST_CASE("lammps probe: JKR force F_ne (w = 2 gamma) equals contact::Jkr::force at several overlaps") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.c.pair.jkr;
  const double dp = s.c.delta_pulloff;
  // Start compressed (forms the contact), then visit overlaps down to -0.9 delta_p: the contact is kept
  // between `run 0`s (touch history persists), so tensile overlaps are on the JKR branch too.
  const double deltas[] = {3 * j.delta0, 2 * j.delta0, j.delta0, 0.5 * j.delta0, 0.0, -0.5 * dp, -0.9 * dp};
  std::string in = s.grains(2 * r0 - 3 * j.delta0) + "pair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh();
  in += "print \"# delta f\" file probe.out screen no\n";
  for (double d : deltas)
    in += "set atom 2 x " + fmt(2 * r0 - d) + "\nrun 0\nprint \"$(" + fmt(2 * r0) + "-x[2]) $(fx[2])\" append probe.out screen no\n";
  const auto t = test::run_probe("jkrforce", in);
  REQUIRE(t.rows.size() == std::size(deltas));
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const double d = t.rows[k][0];
    const double expected = contact::force_of_radius(contact::radius_of_overlap(d, j.a0, j.R), j.a0, j.Fc);
    INFO("delta = " << d << " m, LAMMPS F = " << t.rows[k][1] << " N, dustcake F = " << expected << " N");
    CHECK(test::abs_small(t.rows[k][1] - expected, 1e-8 * j.Fc));
  }
}

TEST_CASE("lammps probe: pull-off at r = R_i + R_j + delta_p, F = -Fc there, and the pull-off work") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.c.pair.jkr;
  const double dp = s.c.delta_pulloff;
  // Grain 1 fixed (not integrated), grain 2 pulled at constant speed from delta0 by `fix move`.
  const int n = 2000;
  const double dt = 1e-9;
  const double step = (j.delta0 + dp) / n;  // sampling step of the separation [m]
  std::string in = s.grains(2 * r0 - j.delta0) + "pair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh();
  in += "group g2 id 2\nfix mv g2 move linear " + fmt(step / dt) + " 0 0\n";
  in += "variable sep equal x[2]-x[1]-" + fmt(2 * r0) + "\n";
  in += "fix out all print 1 \"$(step) $(v_sep) $(fx[2])\" file probe.out screen no title \"# step sep f\"\n";
  in += "run " + std::to_string(n + 50) + "\n";
  const auto t = test::run_probe("pulloff", in);
  REQUIRE(t.rows.size() > static_cast<std::size_t>(n));
  std::size_t last = 0;
  while (last + 1 < t.rows.size() && t.rows[last + 1][2] != 0.0) ++last;
  REQUIRE(last + 1 < t.rows.size());
  const double sep_in = t.rows[last][1], sep_out = t.rows[last + 1][1];
  // The break rule, bracketed by consecutive samples (gap = one step ~ 1.8e-13 m).
  CHECK(sep_in <= dp);
  CHECK(sep_out > dp);
  CHECK(sep_out - sep_in < 1.01 * step);
  // The force just before rupture is the load-controlled minimum -Fc (F is stationary there, so one
  // sampling step of 1/2000 of the range changes it by ~1e-7 relative; tolerance 1e-5).
  CHECK_REL(t.rows[last][2], -j.Fc, 1e-5);
  // Pull-off work W = -int F d(sep) from -delta0 to delta_p (trapezoid over the samples plus the tail
  // to delta_p at F = -Fc) must equal U(a_p) - U(a0) = lammps_breaking_energy. Trapezoid error
  // ~ range^2 F''/(12 n^2) relative ~ 1e-7, the tail < step * Fc ~ 3e-4 of W is integrated to O(step^2);
  // tolerance 1e-5.
  double W = 0;
  for (std::size_t k = 0; k < last; ++k) W -= 0.5 * (t.rows[k][2] + t.rows[k + 1][2]) * (t.rows[k + 1][1] - t.rows[k][1]);
  W -= t.rows[last][2] * (dp - sep_in);
  CHECK_REL(t.rows[0][1], -j.delta0, 1e-6);
  CHECK_REL(W, s.c.E_break_lammps, 1e-5);
  // ... and it is well below dustcake's (DT97/Wada) breaking energy 1.5426 Fc delta_c.
  CHECK(W < 0.75 * j.breaking_energy());
}

TEST_CASE("lammps probe: rolling torque, slope k_roll and cap mu_roll |F_ne + 2 Fc| at three loads") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.c.pair.jkr;
  // Pure rolling: grain 1 spins at +w, grain 2 at -w about y (fix move rotate about their own centres), so
  // the sliding velocity R1 w1 + R2 w2 cancels; xi_roll = R_eff * 2 w t grows linearly, torque on grain 1 =
  // R_eff k_roll xi until the cap R_eff mu_roll |F_ne + 2 Fc|. R_eff = r0/2.
  const double Reff = j.R;
  const double dt = 1e-9;
  const int n = 400;
  const double xi_end = 10e-9;                   // 5 x xi_crit: well into the capped regime
  const double w = xi_end / (Reff * 2 * n * dt);  // [rad/s]
  const double period = 2 * M_PI / w;
  const double loads[] = {j.delta0, 0.3 * j.delta0, 3 * j.delta0};  // F = 0, tensile, compressive
  for (double d : loads) {
    std::string in = s.grains(2 * r0 - d) + "pair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh();
    in += "group g1 id 1\ngroup g2 id 2\n";
    in += "fix r1 g1 move rotate 0 0 0 0 1 0 " + fmt(period) + "\n";
    in += "fix r2 g2 move rotate " + fmt(2 * r0 - d) + " 0 0 0 -1 0 " + fmt(period) + "\n";
    in += "compute tq all property/atom tqx tqy tqz\n";
    in += "fix out all print 1 \"$(step) $(c_tq[1][2]) $(c_tq[1][1]) $(c_tq[1][3]) $(fx[2])\" file probe.out screen no title \"# step my mx mz fn\"\n";
    in += "run " + std::to_string(n) + "\n";
    const auto t = test::run_probe("rolling", in);
    REQUIRE(t.rows.size() == static_cast<std::size_t>(n + 1));
    const double Fne = j.force(d);
    INFO("overlap " << d << " m, F_ne = " << Fne << " N");
    CHECK(test::abs_small(t.rows.back()[4] - Fne, 1e-8 * j.Fc));  // fixed positions: the load stays F_ne(d)
    const double cap = Reff * s.c.mu_roll * std::abs(Fne + 2 * j.Fc);
    // Plateau: the last torque is exactly the cap (same closed-form F_ne as above: 1e-8).
    CHECK_REL(std::abs(t.rows.back()[1]), cap, 1e-8);
    CHECK(test::abs_small(t.rows.back()[2], 1e-12 * cap));  // torque only about y
    CHECK(test::abs_small(t.rows.back()[3], 1e-12 * cap));
    // Linear regime: after k steps xi = k dt Reff 2 w (history += v_roll dt, then F = -k xi), torque
    // Reff k_roll xi. Check at the step where xi = xi_crit / 4, far below every cap. 1e-6: the rotation
    // angles (< 0.02 rad) enter through the projection of the history into the tangent plane only.
    const int k = n / 20;
    const double xi = k * dt * Reff * 2 * w;
    CHECK_REL(std::abs(t.rows[k][1]), Reff * s.c.k_roll * xi, 1e-6);
  }
}

TEST_CASE("lammps probe: twisting cap at zero load, sds and marshall both give Wada's G a0^3/(6 pi)") {
  DUSTCAKE_REQUIRE_LMP();
  // lammps.md section 4: with mu_s = k_s xi_s,crit/(2 Fc), `twisting marshall` (mu = (2/3) a mu_s) has the same
  // zero-load critical torque as Wada's k_t phi_crit with G_t = G/2, namely G a0^3/(6 pi).
  const Material m = find_material("silica-pd08");
  const auto& j0 = Setup().c.pair.jkr;
  const double M_wada = m.shear_modulus() * std::pow(j0.a0, 3) / (6.0 * M_PI);
  for (auto tw : {lammps::Twisting::sds, lammps::Twisting::marshall}) {
    lammps::MappingOptions o;
    o.damping = lammps::Damping::none;
    o.twisting = tw;
    Setup s;
    s.c = lammps::map_pair(m, r0, m, r0, o);
    const auto& j = s.c.pair.jkr;
    // Pure twist: grains spin about the normal (x) in opposite senses; relative twist angle 2 w t reaches
    // 0.2 rad (4 x the marshall threshold ~0.05 rad, 10 x phi_crit) in n steps. F_ne = 0 at delta0.
    const int n = 400;
    const double dt = 1e-9, w = 0.2 / (2 * n * dt), period = 2 * M_PI / w;
    std::string in = s.grains(2 * r0 - j.delta0) + "pair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh();
    in += "group g1 id 1\ngroup g2 id 2\n";
    in += "fix r1 g1 move rotate 0 0 0 1 0 0 " + fmt(period) + "\n";
    in += "fix r2 g2 move rotate " + fmt(2 * r0 - j.delta0) + " 0 0 -1 0 0 " + fmt(period) + "\n";
    in += "compute tq all property/atom tqx tqy tqz\n";
    in += "fix out all print 1 \"$(step) $(c_tq[1][1]) $(fx[2])\" file probe.out screen no title \"# step mx fn\"\n";
    in += "run " + std::to_string(n) + "\n";
    const auto t = test::run_probe("twist", in);
    INFO("twisting " << lammps::to_string(tw) << ": plateau " << t.rows.back()[1] << " N m, Wada " << M_wada << " N m");
    CHECK(test::abs_small(t.rows.back()[2], 1e-8 * j.Fc));  // F_ne = 0 at delta0 (LAMMPS's a(delta))
    // The cap uses LAMMPS's a(delta0) = a0 (marshall) and F_ne(delta0) ~ 0: both to ~1e-8.
    CHECK_REL(std::abs(t.rows.back()[1]), M_wada, 1e-7);
  }
}

TEST_CASE("lammps probe: a grain on a flat wall (R_eff = r), walls' E* = E/(2(1-nu)), contact at r = R") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.wall.pair.jkr;  // sphere-flat: R = r0
  CHECK(j.R == r0);
  const double deltas[] = {0.0, 2 * j.delta0, j.delta0, 0.5 * j.delta0};
  auto probe = [&](const std::string& name, const std::string& wall_cmd) {
    std::string in = test::probe_preamble(1, 1e-5) + test::probe_atom(1, 0, 0, r0) +
                     "set group all diameter " + fmt(2 * r0) + " density " + fmt(s.m.density) + "\n" +
                     "pair_style granular\npair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh() + wall_cmd;
    in += "print \"# delta f\" file probe.out screen no\n";
    for (double d : deltas)
      in += "set atom 1 z " + fmt(r0 - d) + "\nrun 0\nprint \"$(" + fmt(r0) + "-z[1]) $(fz[1])\" append probe.out screen no\n";
    auto t = test::run_probe(name, in);
    REQUIRE(t.rows.size() == std::size(deltas));
    // Exactly touching a wall already forms a contact (unlike two grains): F = -(8/9) Fc of the flat pair.
    CHECK(t.rows[0][0] == 0.0);
    CHECK_REL(t.rows[0][1], -8.0 / 9.0 * j.Fc, 1e-8);
    return t;
  };
  auto check_jkr = [&](const lammps::Table& t, const contact::Jkr& jk) {
    for (std::size_t k = 1; k < t.rows.size(); ++k) {
      INFO("delta = " << t.rows[k][0] << " LAMMPS F = " << t.rows[k][1] << " expected F = " << jk.force(t.rows[k][0]));
      CHECK(test::abs_small(t.rows[k][1] - jk.force(t.rows[k][0]), 1e-8 * jk.Fc));
    }
  };
  SUBCASE("fix wall/gran with dustcake's wall mapping: exactly dustcake's sphere-flat JKR") {
    check_jkr(probe("wall", "fix wall all wall/gran granular " + s.wall.coefficient_args() + " zplane 0 NULL\n"), j);
  }
  SUBCASE("fix wall/gran/region (the piston's fix), same mapping") {
    check_jkr(probe("wallregion", "region plate plane 0 0 0 0 0 1 side in units box\nfix wall all wall/gran/region granular " +
                                      s.wall.coefficient_args() + " region plate\n"),
              j);
  }
  SUBCASE("trap 11: a fix wall/gran JKR contact does not break at delta_p (nor at -delta_c)") {
    // Pull the grain off the wall slowly from delta0: the force stays on the JKR curve past r = R + delta_p
    // and past R + delta_c (where the stable branch ends), then becomes NaN.
    const int n = 1000;
    const double step = (j.delta0 + 1.1 * j.delta_c) / n;
    std::string in = test::probe_preamble(1, 1e-5) + test::probe_atom(1, 0, 0, r0 - j.delta0) +
                     "set group all diameter " + fmt(2 * r0) + " density " + fmt(s.m.density) + "\n" +
                     "pair_style granular\npair_coeff * * " + s.c.coefficient_args() + "\n" + s.neigh() +
                     "fix wall all wall/gran granular " + s.wall.coefficient_args() + " zplane 0 NULL\n" +
                     "fix mv all move linear 0 0 " + fmt(step / 1e-9) + "\n" +
                     "fix out all print 1 \"$(step) $(z[1]-" + fmt(r0) + ") $(fz[1])\" file probe.out screen no title \"# step sep f\"\n" +
                     "run " + std::to_string(n) + "\n";
    const auto t = test::run_probe("walltrap11", in);
    bool past_dp = false, past_dc = false;
    for (const auto& row : t.rows) {
      if (row[1] > 2.0 * s.wall.delta_pulloff && row[2] < -0.5 * j.Fc) past_dp = true;  // still attached
      if (row[1] > j.delta_c && row[2] != 0.0) past_dc = true;                         // attached or NaN
    }
    CHECK(past_dp);
    CHECK(past_dc);
  }
  SUBCASE("trap 10: the grain-grain E on a wall gives E*(1 + nu)") {
    const auto stiff = contact::Jkr::make(j.gamma, j.R, j.E_star * (1 + s.wall.nu));
    check_jkr(probe("walltrap", "fix wall all wall/gran granular " + s.c.coefficient_args() + " zplane 0 NULL\n"), stiff);
  }
}

TEST_CASE("lammps probe: trap 1, auto-mixed i != j JKR becomes Hooke, explicit coefficients avoid it") {
  DUSTCAKE_REQUIRE_LMP();
  const Setup s;
  const auto& j = s.c.pair.jkr;
  const double d = 0.5 * j.delta0;  // JKR is attractive here, Hooke repulsive
  auto probe = [&](const std::string& coeffs) {
    std::string in = s.grains(2 * r0 - d, 2) + coeffs + s.neigh();
    in += "print \"# f\" file probe.out screen no\nrun 0\nprint \"$(fx[2])\" append probe.out screen no\n";
    return test::run_probe("trap1", in).rows.at(0).at(0);
  };
  const std::string a = s.c.coefficient_args();
  const double mixed = probe("pair_coeff 1 1 " + a + "\npair_coeff 2 2 " + a + "\n");
  const double star = probe("pair_coeff * * " + a + "\n");
  const double explicit_ij = probe("pair_coeff 1 1 " + a + "\npair_coeff 2 2 " + a + "\npair_coeff 1 2 " + a + "\n");
  // The mixed pair: a linear spring with the stored (4/3) E* as stiffness, no adhesion.
  CHECK(mixed > 0);
  CHECK_REL(mixed, 4.0 / 3.0 * j.E_star * d, 1e-12);
  // What dustcake's decks write: JKR for every pair.
  CHECK(star < 0);
  CHECK(test::abs_small(star - j.force(d), 1e-8 * j.Fc));
  CHECK(explicit_ij == star);
}
