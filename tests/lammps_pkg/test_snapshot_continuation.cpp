// A run continued from an aggregate snapshot whose contacts carry rolled and twisted pointers: pair_style dustcake
// against the embedded engine. Both engines form an aggregate's listed contacts fresh (n1 = n, n2 = -n, no
// twist): nbody::System does not read contact_n1/n2/twist, and the package's contacts file lists pairs only, so
// the continuation is the same physics on both and must agree to round-off (the shear deformation of the seam's
// tensile tests, 1e-9 there). The control: the snapshot's pointers are far from the contact normals (the state
// that is dropped is not nothing).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <unistd.h>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "lammps_pkg/pkg_run.hpp"

using namespace dustcake;

TEST_CASE("pair dustcake vs engine: shear continued from a rolled snapshot (listed contacts start fresh on both)") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::simple_cubic;
  o.grains = 64;
  o.periodic = true;
  const aggregate::Aggregate lattice = aggregate::build(o);
  nbody::EngineOptions eo;
  eo.model = nbody::preset_for("default", find_material("silica-pd08"));
  // Spin every grain (random axes, 2e5 rad/s) and let the lattice roll and twist its contacts for 3000 steps.
  nbody::System sys(lattice, eo);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 2e5);
  for (int i = 0; i < static_cast<int>(sys.size()); ++i) sys.set_angular_velocity(i, Eigen::Vector3d(N(rng), N(rng), N(rng)));
  for (int k = 0; k < 3000; ++k) sys.step();
  std::vector<int> all(sys.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  aggregate::Aggregate snap = experiments::snapshot(sys, lattice, all);
  snap.box_lo = sys.periodic_box().lo;
  snap.box_hi = sys.periodic_box().hi;
  snap.periodic = lattice.periodic;
  REQUIRE(snap.contacts.size() > 100);
  // The control: pointers turned away from the line of centres, twist angles not zero.
  double max_turn = 0, max_twist = 0;
  for (std::size_t c = 0; c < snap.contacts.size(); ++c) {
    const Eigen::Vector3d n = snap.separation(snap.contacts[c].first, snap.contacts[c].second).normalized();
    max_turn = std::max(max_turn, std::acos(std::clamp(snap.contact_n1[c].dot(n), -1.0, 1.0)));
    max_twist = std::max(max_twist, std::abs(snap.contact_twist[c]));
  }
  MESSAGE(snap.contacts.size() << " contacts; pointers turned up to " << max_turn << " rad, twist up to " << max_twist);
  CHECK(max_turn > 1e-3);
  CHECK(max_twist > 1e-3);
  // Pure shear of the snapshot released from rest, the plan of `tensile --mode shear`.
  experiments::DeformPlan plan;
  plan.model = eo.model;
  const double L = (snap.box_hi - snap.box_lo).mean();
  plan.edge_speed = Eigen::Vector3d(3e-3, 0.0, -3e-3) * (L / (snap.box_hi.x() - snap.box_lo.x()));
  plan.sample_steps = 20;
  plan.max_strain = 1e-4;
  plan.control_axis = 0;
  experiments::EmbeddedEngine emb;
  const auto E = emb.deform(snap, plan, "");
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-snapshot-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  lammps::RunOptions ro;
  ro.lmp = lmp;
  ro.package = true;
  const auto Lr = lammps::run_deform(snap, plan, ro, dir.string());
  REQUIRE(E.samples.size() > 5);
  REQUIRE(Lr.samples.size() == E.samples.size());
  CHECK(Lr.steps == E.steps);
  CHECK(std::abs(Lr.pressure - E.pressure) <= 1e-10 * std::abs(E.pressure));
  double smax = 0, dmax = 0;
  for (const auto& s : E.samples) smax = std::max(smax, s.stress.cwiseAbs().maxCoeff());
  REQUIRE(smax > 0);
  for (std::size_t k = 0; k < E.samples.size(); ++k)
    dmax = std::max(dmax, (Lr.samples[k].stress - E.samples[k].stress).cwiseAbs().maxCoeff() / smax);
  MESSAGE(E.samples.size() << " samples, " << E.steps << " steps: max |d sigma_kk| / max |sigma| = " << dmax);
  CHECK(dmax <= 1e-9);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}
