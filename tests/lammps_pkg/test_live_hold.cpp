// The ramp and hold of the live moduli (experiments::live_moduli with hold_time, DeformPlan::hold_steps) on LAMMPS:
// the ramp's run ends at its strain (fix halt), fix deform is removed and a second run holds the box with a fresh
// compute dustcake/box on the ramp's end box, fix dustcake/resume carrying the ramp's last forces and contact
// history into the hold's run (lammps::build_isotropic_deck). On the bonded sc lattice caught at its
// contact distance the held plateau gives K = k_n/(3 d0) and G = k_n/(2 d0), as on the engine
// (tests/experiments/test_live_moduli.cpp), with the box held exactly and the zero-strain control at rest; the deck's
// text and its refusals. The silica state against the engine: tests/lammps_pkg/test_live_forks.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/engine.hpp"
#include "lammps_pkg/pkg_run.hpp"
#include "support/approx.hpp"
#include "support/caught_lattice.hpp"
#include "support/jkr.hpp"
#include "support/lattices.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

namespace {
constexpr double r0 = 0.6e-6;

contact::Jkr jkr() {
  return contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere).jkr;
}

/// The sc lattice of tests/experiments/test_live_moduli.cpp (64 grains, caught at its first sample), its moduli a
/// ramp of 2e-5 at 2e4 /s (1 ns) held 0.5 ns; the compression stopped two samples after the probe.
IsotropicSetup hold_setup(const aggregate::Aggregate& agg) {
  IsotropicSetup s = test::caught_lattice_setup(agg, 4, r0, jkr());
  s.moduli.phi = s.probe_phi;
  s.moduli.amplitude = 2e-5;
  s.moduli.strain_rate = 2e4;
  s.moduli.hold_time = 0.5e-9;
  const double dt = engine_timestep(agg, s.model, s.dt_fraction, {find_material("silica-pd08")});
  s.max_time = dt * static_cast<double>(3 * s.sample_steps) * (1.0 - 1e-9);
  return s;
}

/// Every record of a ramp and hold: held from hold_from on (every edge the ramp's last, exactly), the hold's length.
void check_held(const DeformRecord& r, const LiveModulusResult& m, double amplitude) {
  REQUIRE(r.hold_from > 0);
  REQUIRE(r.samples.size() >= r.hold_from + 4);
  CHECK(r.stop_reason == "hold time reached");
  for (std::size_t k = r.hold_from; k < r.samples.size(); ++k) CHECK(r.samples[k].lengths == r.samples[r.hold_from - 1].lengths);
  CHECK(std::abs(r.samples.back().axis_strain.z()) >= amplitude * 0.5 * 0.999999);
  const double held = static_cast<double>(r.samples.size() - r.hold_from) * static_cast<double>(m.bulk.plan.sample_steps) * r.dt;
  CHECK(held == doctest::Approx(m.hold_time).scale(0).epsilon(1e-9));
}
}  // namespace

// (No ';' in a test name: doctest_discover_tests cuts the name there, and the ctest entry then runs no test case.)
TEST_CASE("pair dustcake: ramp and hold on the sc lattice gives K = k_n/(3 d0), G = k_n/(2 d0) as the engine does, "
          "the box held exactly, the zero-strain control at rest") {
  DUSTCAKE_REQUIRE_PKG_LMP(lmp);
  const auto j = jkr();
  const aggregate::Aggregate lattice = test::periodic_sc(64, r0);
  const IsotropicSetup s = hold_setup(lattice);
  RunControl rc;
  rc.progress = false;
  EmbeddedEngine emb;
  const auto E = emb.compress_box(lattice, s, rc, {}, "").result;
  REQUIRE(E.probes.size() == 1);
  const auto dir = std::filesystem::temp_directory_path() / ("dustcake-pkg-hold-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  lammps::EngineOptions eo;
  eo.run.lmp = lmp;
  eo.root = dir.string();
  lammps::LammpsEngine lam(eo);
  CHECK(lam.features().ramp_hold);
  const auto L = lam.compress_box(lattice, s, rc, {}, "sc").result;
  REQUIRE(L.probes.size() == 1);
  const ProbeResult &pe = E.probes[0], &pl = L.probes[0];
  const LiveModulusResult &me = pe.moduli, &ml = pl.moduli;
  REQUIRE(me.run);
  REQUIRE(ml.run);
  const double d0 = (pl.snapshot.box_hi.x() - pl.snapshot.box_lo.x()) / 4.0;
  CHECK_REL(d0, 2 * r0 - j.delta0, 1e-6);
  const double tol = test::jkr_stiffness_tolerance(j, d0, s.moduli.amplitude);
  const double K0 = j.k_n / (3 * d0), G0 = j.k_n / (2 * d0);
  MESSAGE("ramp and hold, sc lattice, LAMMPS: K " << ml.bulk.modulus << " +- " << ml.bulk.sigma << " Pa, G "
          << ml.shear.modulus << " Pa (k_n/3d0 = " << K0 << ", k_n/2d0 = " << G0 << "; engine K " << me.bulk.modulus
          << ", G " << me.shear.modulus << "); halved " << ml.bulk_change << " / " << ml.shear_change << "; hold "
          << ml.hold_time << " s from sample " << ml.bulk.plus_record.hold_from << " of "
          << ml.bulk.plus_record.samples.size() << "; drift " << ml.bulk.drift << " / " << ml.shear.drift
          << " Pa against " << ml.bulk.response << " / " << ml.shear.response << " Pa; tolerance " << tol);
  // The plateau of the elastic lattice: the bonds' stiffness, on both engines.
  for (const LiveModulusResult* m : {&ml, &me}) {
    CHECK_REL(m->bulk.modulus, K0, tol);
    CHECK_REL(m->shear.modulus, G0, tol);
    CHECK_REL(m->bulk.plus, K0, 2 * tol);
    CHECK_REL(m->bulk.minus, K0, 2 * tol);
    CHECK(m->bulk.sigma < 1e-3 * m->bulk.modulus);  // the held lattice does not move: the plateau is flat
    CHECK(m->bulk_change < 0.01);                   // linear: the halved set the same
    CHECK(m->shear_change < 0.01);
  }
  // The same hold on both engines: the same samples, the box held from the same sample on.
  CHECK(ml.hold_time == me.hold_time);
  for (auto [a, b] : {std::pair{&ml.bulk.plus_record, &me.bulk.plus_record}, std::pair{&ml.bulk.minus_record, &me.bulk.minus_record},
                      std::pair{&ml.shear.plus_record, &me.shear.plus_record},
                      std::pair{&ml.shear.minus_record, &me.shear.minus_record},
                      std::pair{&ml.bulk_half.plus_record, &me.bulk_half.plus_record},
                      std::pair{&ml.shear_half.minus_record, &me.shear_half.minus_record}}) {
    check_held(*a, ml, 0.5 * s.moduli.amplitude);
    CHECK(a->hold_from == b->hold_from);
    CHECK(a->samples.size() == b->samples.size());
    CHECK(a->steps == b->steps);
  }
  // The zero-strain control (the box held throughout, no hold of its own) does not move on LAMMPS either.
  CHECK(ml.control.hold_from == 0);
  CHECK(ml.control.steps >= ml.bulk.plus_record.steps);
  for (const auto& x : ml.control.samples) CHECK(x.axis_strain.cwiseAbs().maxCoeff() == 0.0);
  CHECK(std::abs(ml.bulk.drift) <= 1e-9 * std::abs(ml.bulk.response));
  CHECK(std::abs(ml.shear.drift) <= 1e-9 * std::abs(ml.shear.response));
  // The plateaus agree between the engines far inside the stiffness range (the same bonds, the same steps).
  CHECK_REL(ml.bulk.modulus, me.bulk.modulus, 1e-6);
  CHECK_REL(ml.shear.modulus, me.shear.modulus, 1e-6);
  if (!std::getenv("DUSTCAKE_KEEP_PROBES")) std::filesystem::remove_all(dir);
}

TEST_CASE("LAMMPS deck: ramp and hold text (fix halt on the strain, unfix deform, a fresh compute dustcake/box on the "
          "ramp's end box, the hold's own rows) and its refusals") {
  aggregate::Aggregate lattice = test::periodic_sc(27, r0);
  const std::vector<Material> mats{find_material("silica-pd08")};
  lammps::IsotropicSpec is;
  is.box_lo = lattice.box_lo;
  is.box_hi = lattice.box_hi;
  lattice.periodic = {false, false, false};  // the deck's box is the spec's (lammps::prepare_periodic's form)
  const Eigen::Vector3d L = is.box_hi - is.box_lo;
  is.erate = Eigen::Vector3d(1e3, -1e3, 0);
  is.sample_steps = 10;
  is.steps = 200;
  is.max_pressure = 0;
  is.experiment = lammps::Experiment::deform;
  is.hold_steps = 50;
  is.hold_strain_axis = 0;
  is.hold_strain = 1e-4;
  lammps::DeckOptions d;
  d.dustcake_style = "dustcake";
  d.resume_fix = true;
  const lammps::Deck deck = lammps::build_isotropic_deck(lattice, mats, is, d);
  const std::string& in = deck.input;
  const auto at = [&](const std::string& t) {
    const auto p = in.find(t);
    INFO(t);
    REQUIRE(p != std::string::npos);
    return p;
  };
  // The halt on axis 0's strain, in the reader's arithmetic, checked every sample.
  const auto halt = at("variable dcctl equal abs(lx/" + lammps::fmt(L.x()) + "-1)\nfix rampend all halt 10 v_dcctl >= ");
  const auto run1 = at("run 200\n");
  const auto unfix = at("unfix rampend\nunfix shrink\nunfix out\nunfix pav\n");
  const auto box = at("compute dchold all dustcake/box pk pv $(lx:%.17g) $(ly:%.17g) $(lz:%.17g) 0 0 0 " +
                      lammps::fmt(3.0 * L.mean()) + "\n");
  const auto ave = at("fix hav all ave/time 1 10 10 c_dchold[1] c_dchold[2] c_dchold[3] c_dchold[4] c_dchold[5] v_ex v_ey v_ez\n");
  const auto out = at(std::string("file ") + lammps::kDeformHoldOut);
  const auto run2 = at("run 50\n");
  CHECK(halt < run1);
  CHECK(run1 < unfix);
  CHECK(unfix < box);
  CHECK(box < ave);
  CHECK(ave < out);
  CHECK(out < run2);
  CHECK(deck.steps == 250);
  // Refused: a hold without fix dustcake/resume (the hold's set-up would recompute the ramp's last forces), a hold
  // that is not whole samples, a negative hold, no strain or no axis to end the ramp at.
  lammps::DeckOptions no_resume = d;
  no_resume.resume_fix = false;
  CHECK_THROWS_WITH_AS(lammps::build_isotropic_deck(lattice, mats, is, no_resume), doctest::Contains("dustcake/resume"), Error);
  lammps::IsotropicSpec bad = is;
  bad.hold_steps = 55;
  CHECK_THROWS_WITH_AS(lammps::build_isotropic_deck(lattice, mats, bad, d), doctest::Contains("whole number of samples"), InputError);
  bad = is;
  bad.hold_steps = -1;
  CHECK_THROWS_WITH_AS(lammps::build_isotropic_deck(lattice, mats, bad, d), doctest::Contains("hold steps"), InputError);
  bad = is;
  bad.hold_strain = 0;
  CHECK_THROWS_WITH_AS(lammps::build_isotropic_deck(lattice, mats, bad, d), doctest::Contains("hold strain"), InputError);
  bad = is;
  bad.hold_strain_axis = 3;
  CHECK_THROWS_WITH_AS(lammps::build_isotropic_deck(lattice, mats, bad, d), doctest::Contains("hold strain axis"), InputError);
}
