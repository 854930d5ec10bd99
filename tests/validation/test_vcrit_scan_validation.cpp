// Validation (label validation): v_crit against the time step on stock LAMMPS (pair granular, the lammps-2021
// model: contacts formed and broken at steps) and on the embedded engine (the same model, contacts resolved at
// their events inside the step), dt = T_min / n for n = 20, 50, 100, bisection to 0.25 %, convergence to 1 %
// (experiments/vcrit_scan.*; the bench's time-to-solution case). The control: both engines' converged v_crit
// agree within the tolerance. The claim: the embedded engine converges at a larger step. ~30 s (33 lmp runs).
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>

#include "dustcake/experiments/embedded.hpp"
#include "dustcake/experiments/vcrit_scan.hpp"
#include "dustcake/lammps/engine.hpp"
#include "lammps/lammps_probe.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

TEST_CASE("validation: v_crit(dt) on stock LAMMPS and on the engine, lammps-2021: same converged v_crit") {
  DUSTCAKE_REQUIRE_LMP();
  CollideSetup s;
  s.material = find_material("silica-pd08");
  s.radius = 0.6e-6;
  s.target = Target::sphere;
  s.model = nbody::preset_for("lammps-2021", s.material);
  const std::vector<int> ns = {20, 50, 100};
  const double tol = 0.01, prec = 0.0025;
  EmbeddedEngine embedded;
  const StepScan dc = scan_critical_velocity(embedded, s, ns, tol, prec);
  const auto root = std::filesystem::temp_directory_path() / ("dustcake-vcrit-scan-" + std::to_string(::getpid()));
  lammps::EngineOptions eo;
  eo.root = root.string();
  lammps::LammpsEngine lmp(eo);
  const StepScan lm = scan_critical_velocity(lmp, s, ns, tol, prec);
  std::filesystem::remove_all(root);
  CHECK(lm.engine == "lammps");
  CHECK_REL(lm.t_min, dc.t_min, 1e-12);  // the LAMMPS decks run the engine's step
  for (std::size_t k = 0; k < ns.size(); ++k) {
    CAPTURE(ns[k]);
    REQUIRE(dc.points[k].ok);
    REQUIRE(lm.points[k].ok);
    MESSAGE("n = " << ns[k] << ": embedded " << dc.points[k].vc.v_crit << " m/s, LAMMPS " << lm.points[k].vc.v_crit);
  }
  const StepPoint* a = dc.converged_point();
  const StepPoint* b = lm.converged_point();
  REQUIRE(a != nullptr);
  REQUIRE(b != nullptr);
  CHECK_REL(a->vc.v_crit, b->vc.v_crit, tol);
  // Contacts resolved inside the step converge at a larger step than contacts at steps.
  CHECK(a->n < b->n);
}
