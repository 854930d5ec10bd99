// Parameter mapping dustcake -> LAMMPS pair_style granular (no lmp needed). Reference numbers: the worked
// PD08 silica inputs of docs/lammps.md ("Mapping"), compared to the printed digits.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/lammps/data_file.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/mapping.hpp"
#include "dustcake/lammps/output.hpp"
#include "support/approx.hpp"

using namespace dustcake;

TEST_CASE("lammps mapping: PD08 silica worked inputs (lammps.md section 4)") {
  const Material m = find_material("silica-pd08");
  const auto c = lammps::map_pair(m, 0.6e-6, m, 0.6e-6);
  CHECK_PRINTED(c.k_t, 664.7, 4);
  CHECK_PRINTED(c.mu_s, 2.256, 4);
  CHECK_PRINTED(c.k_roll, 0.9425, 4);
  CHECK_PRINTED(c.mu_roll, 0.01333, 4);
  CHECK_PRINTED(c.k_twist, 1.408e-13, 4);
  CHECK_PRINTED(c.mu_twist, 1.98e-8, 3);
  CHECK_PRINTED(c.eta_n0, 3.46e-9, 3);
  CHECK(c.x_gamma_t == 0.0);  // trap 7: PD08 damps only the normal motion
  CHECK(c.gamma_roll == 0.0);
  CHECK(c.gamma_twist == 0.0);
  // LAMMPS forms E* = E/(2(1-nu^2)) from the one (E, nu) of the pair_coeff: it must equal dustcake's E*
  // (PD08 quotes E* = 2.78e10 Pa directly). Round-off only: 1e-15.
  CHECK_REL(c.E / (2.0 * (1.0 - c.nu * c.nu)), c.pair.jkr.E_star, 1e-15);
  CHECK(c.gamma == m.surface_energy);
}

TEST_CASE("lammps mapping: caps equal Wada's thresholds at zero load, and statuses") {
  const Material m = find_material("silica-pd08");
  const auto c = lammps::map_pair(m, 0.6e-6, m, 0.6e-6);
  const auto& p = c.pair;
  // LAMMPS caps at mu |F_ne + 2 Fc|; at F_ne = 0 the cap must be k xi_crit (exact identity, 1e-14).
  CHECK_REL(c.mu_s * 2.0 * p.jkr.Fc, p.k_s * p.xi_slide, 1e-14);
  CHECK_REL(c.mu_roll * 2.0 * p.jkr.Fc, p.k_r * p.xi_roll, 1e-14);
  CHECK_REL(c.mu_twist * 2.0 * p.jkr.Fc, p.k_t * p.phi_twist, 1e-14);
  CHECK_REL(c.mu_roll, 2.0 * p.xi_roll / p.jkr.R, 1e-14);  // lammps.md: mu_roll = 2 xi_crit / R
  int exact = 0, approx = 0, notmap = 0;
  for (const auto& r : c.table) {
    if (r.status == lammps::MapStatus::exact) ++exact;
    if (r.status == lammps::MapStatus::approximate) ++approx;
    if (r.status == lammps::MapStatus::not_mappable) ++notmap;
  }
  CHECK(approx == 3);   // mu_s, mu_roll, mu_twist
  CHECK(notmap == 2);   // rupture at -delta_c, asperities
  CHECK(exact >= 7);
  // A material with plastic asperities (eps > 0): the exporter must warn that they are dropped.
  Material ma = m;
  ma.asperity_epsilon = 0.37;  // PD08 calibration order, 3.70e2 erg/cm^2
  const auto ca = lammps::map_pair(ma, 0.6e-6, ma, 0.6e-6);
  Material m0 = m;
  m0.asperity_epsilon = 0.0;  // asperities off: no asperity warning
  const auto c0 = lammps::map_pair(m0, 0.6e-6, m0, 0.6e-6);
  bool asp = false, asp0 = false, rupture = false, caps = false;
  for (const auto& w : ca.warnings) asp |= w.find("asperity") != std::string::npos;
  for (const auto& w : c0.warnings) asp0 |= w.find("asperity") != std::string::npos;
  for (const auto& w : c.warnings) {
    rupture |= w.find("delta_c") != std::string::npos;
    caps |= w.find("load-independent caps") != std::string::npos;
  }
  CHECK(asp);
  CHECK(!asp0);
  CHECK(rupture);
  CHECK(caps);
  const std::string args = c.coefficient_args();
  CHECK(args.find("jkr ") == 0);
  CHECK(args.find("damping velocity") != std::string::npos);
  CHECK(args.find("tangential linear_history") != std::string::npos);
  CHECK(args.find("limit_damping") == std::string::npos);  // trap 4
}

TEST_CASE("lammps mapping: pull-off distance and energies from contact:: functions") {
  const Material m = find_material("silica-pd08");
  const auto p = contact::pair_properties(m, 0.6e-6, contact::Geometry::sphere_sphere);
  const auto& j = p.jkr;
  // delta_p = a_p^2/(3R), a_p = (9 pi gamma R^2/(4 E*))^(1/3)  (LAMMPS's rule, lammps.md section 3).
  const double a_p = std::cbrt(9.0 * M_PI * j.gamma * j.R * j.R / (4.0 * j.E_star));
  CHECK_REL(contact::pulloff_overlap_load_controlled(j), a_p * a_p / (3.0 * j.R), 1e-13);
  // At a_p the JKR force is -Fc (load-controlled pull-off): consistency of the two descriptions.
  CHECK_REL(contact::force_of_radius(a_p, j.a0, j.Fc), -j.Fc, 1e-12);
  // Energies in units of Fc delta_c: derived in docs/lammps.md; LAMMPS < dustcake.
  const double eb = contact::breaking_energy_load_controlled(j) / (j.Fc * j.delta_c);
  const double ec = contact::cycle_energy_load_controlled(j) / (j.Fc * j.delta_c);
  CHECK(eb < j.breaking_energy() / (j.Fc * j.delta_c));
  CHECK(ec < j.cycle_energy() / (j.Fc * j.delta_c));
  CHECK_PRINTED(eb, 1.06910, 6);  // python from PD08 eq. 4.16: 1.0690966
  CHECK_PRINTED(ec, 0.462014, 6);  // 0.4620140
}

TEST_CASE("lammps mapping: bad options") {
  const Material m = find_material("silica-pd08");
  lammps::MappingOptions o;
  o.damping = lammps::Damping::viscoelastic;  // silica-pd08 has no T_vis
  CHECK_THROWS_AS(lammps::map_pair(m, 0.6e-6, m, 0.6e-6, o), InputError);
  CHECK_THROWS_AS(lammps::parse_damping("coeff_restitution"), InputError);
  CHECK_THROWS_AS(lammps::parse_twisting("foo"), InputError);
  CHECK_THROWS_AS(lammps::map_pair(m, -1e-6, m, 0.6e-6), InputError);
}

TEST_CASE("lammps data file: trap 2 (touching pairs moved to R_i + R_j - delta0)") {
  const Material m = find_material("silica-pd08");
  const double r = 0.6e-6;
  const double d0 = contact::pair_properties(m, r, contact::Geometry::sphere_sphere).jkr.delta0;
  aggregate::Aggregate a;
  // A tree (chain with a branch), written exactly touching.
  a.position = {{0, 0, 0}, {2 * r, 0, 0}, {4 * r, 0, 0}, {2 * r, 2 * r, 0}};
  a.radius = {r, r, r, r};
  a.material = {0, 0, 0, 0};
  a.materials = {"silica-pd08"};
  a.contacts = {{0, 1}, {1, 2}, {1, 3}};
  SUBCASE("fix: tree shifts are exact") {
    const auto g = lammps::prepare_grains(a, {m}, lammps::TouchPolicy::fix);
    CHECK(g.n_moved_bonds == 3);
    for (auto [i, j] : g.bonds) CHECK_REL((g.position[j] - g.position[i]).norm(), 2 * r - d0, 1e-14);
    CHECK_REL(g.min_bond_overlap, d0, 1e-6);  // overlap from a difference of ~1e-6 m numbers: 1e-6 of delta0
    CHECK(!g.warnings.empty());
  }
  SUBCASE("fix: loops contract uniformly (exact for equal grains)") {
    a.position.push_back({4 * r, 2 * r, 0});
    a.radius.push_back(r);
    a.material.push_back(0);
    a.contacts.push_back({2, 4});
    a.contacts.push_back({3, 4});  // square loop 1-2-4-3
    const auto g = lammps::prepare_grains(a, {m}, lammps::TouchPolicy::fix);
    for (auto [i, j] : g.bonds) CHECK_REL((g.position[j] - g.position[i]).norm(), 2 * r - d0, 1e-12);
  }
  SUBCASE("error and warn policies") {
    CHECK_THROWS_AS(lammps::prepare_grains(a, {m}, lammps::TouchPolicy::error), InputError);
    const auto g = lammps::prepare_grains(a, {m}, lammps::TouchPolicy::warn);
    CHECK((g.position[1] - g.position[0]).norm() == 2 * r);
  }
  SUBCASE("an open listed contact is an error") {
    a.position[1].x() += 10 * d0;
    CHECK_THROWS_AS(lammps::prepare_grains(a, {m}, lammps::TouchPolicy::fix), InputError);
  }
  SUBCASE("data file format: Atoms # sphere, id type diameter density x y z at %.17g") {
    const auto g = lammps::prepare_grains(a, {m}, lammps::TouchPolicy::fix);
    const std::string t = lammps::data_file_text(g, g.lo, g.hi, "test");
    CHECK(t.find("4 atoms\n1 atom types\n") != std::string::npos);
    CHECK(t.find("Atoms # sphere\n\n1 1 ") != std::string::npos);
    // Every written number reads back bit-identical.
    const auto pos = t.find("\n2 1 ");
    REQUIRE(pos != std::string::npos);
    double dia, rho, x, y, z;
    REQUIRE(std::sscanf(t.c_str() + pos, "\n2 1 %lf %lf %lf %lf %lf", &dia, &rho, &x, &y, &z) == 5);
    CHECK(dia == 2 * r);
    CHECK(rho == m.density);
    CHECK(x == g.position[1].x());
  }
}

TEST_CASE("lammps deck: collide deck contents (traps 1, 3, 7, 8, 9)") {
  const auto agg = lammps::two_grains("silica-pd08", 0.6e-6, 1e-9);
  const auto d = lammps::build_collide_deck(agg, {find_material("silica-pd08")}, {});
  CHECK(d.input.find("pair_coeff * * jkr") != std::string::npos);
  CHECK(d.input.find("pair_coeff 1 1 jkr") != std::string::npos);
  CHECK(d.input.find("\ncompute pair/local") == std::string::npos);  // trap 3 (only named in a comment)
  CHECK(d.input.find("\ncompute") == std::string::npos);  // a pair collision needs no compute at all
  CHECK(d.input.find("newton off") != std::string::npos);
  CHECK(d.input.find("comm_style tiled") != std::string::npos);
  CHECK(d.input.find("neigh_modify delay 0 every 1 check yes") != std::string::npos);
  CHECK(d.input.find("[not mappable]") != std::string::npos);
  CHECK(d.input.find("[approximate]") != std::string::npos);
  const auto p = contact::pair_properties(find_material("silica-pd08"), 0.6e-6, contact::Geometry::sphere_sphere);
  CHECK_REL(d.timestep, p.period / 50.0, 1e-14);
}

TEST_CASE("lammps deck: two grain classes get explicit coefficients for every type pair (trap 1)") {
  const Material m = find_material("silica-pd08");
  aggregate::Aggregate a = lammps::two_grains("silica-pd08", 0.6e-6, 1e-9);
  a.radius[1] = 0.3e-6;
  a.position[1].z() = 0.9e-6 + 1e-9;
  const auto d = lammps::build_collide_deck(a, {m}, {});
  REQUIRE(d.grains.types.size() == 2);
  CHECK(d.input.find("pair_coeff * * jkr") != std::string::npos);
  CHECK(d.input.find("\npair_coeff 1 1 jkr") != std::string::npos);
  CHECK(d.input.find("\npair_coeff 1 2 jkr") != std::string::npos);
  CHECK(d.input.find("\npair_coeff 2 2 jkr") != std::string::npos);
  // The cross pair's coefficients are the unequal-sphere pair's: k_s = 8 G* a0 with R = 0.2 um.
  const auto p12 = contact::pair_properties(m, 0.3e-6, m, 0.6e-6);
  REQUIRE(d.coefficients.size() == 3);
  CHECK_REL(d.coefficients[1].k_t, p12.k_s, 1e-14);
  CHECK_REL(d.coefficients[1].pair.jkr.R, 0.2e-6, 1e-14);
}

TEST_CASE("lammps output parser: fix print tables, truncated last row, malformed files") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dustcake-lammps-parse-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string p = (dir / "t.out").string();
  io::write_file_atomic(p, "# step sep f\n0 -1e-10 0.5\n10 2.5e-10 -1.25e-07\n20 3e-10");  // cut-off last row
  const auto t = lammps::read_print_file(p);
  REQUIRE(t.columns.size() == 3);
  CHECK(t.rows.size() == 2);
  CHECK(t.rows[1][2] == -1.25e-07);
  CHECK(t.column("sep") == 1);
  CHECK_THROWS_AS(t.column("nope"), IoError);
  CHECK(t.to_csv().find("step,sep,f\n0,") == 0);
  io::write_file_atomic(p, "# a b\n1 2\n3\n4 5\n");  // short row in the middle: malformed
  CHECK_THROWS_AS(lammps::read_print_file(p), IoError);
  io::write_file_atomic(p, "# a b\n1 x\n");
  CHECK_THROWS_AS(lammps::read_print_file(p), IoError);
  io::write_file_atomic(p, "# a b\n");
  CHECK_THROWS_AS(lammps::read_print_file(p), IoError);
  CHECK_THROWS_AS(lammps::read_print_file((dir / "missing").string()), IoError);
  fs::remove_all(dir);
}
