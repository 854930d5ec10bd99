// The shipped silica-lab calibration (docs/validation.md "A laboratory-calibrated silica"): the material reproduces
// its own calibration run bit for bit, and on an initial sample the calibration never saw it stays much closer to
// the laboratory curve than the paper's silica (the control: the same run with the factors at 1).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "dustcake/core/material.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/tables/calibrate.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::tables;

namespace {
CalibrationResult one_trial(const std::string& material, std::uint64_t seed) {
  experiments::EmbeddedEngine engine;
  CalibrationConfig c;
  c.material = material;
  c.grains = 64;
  c.seeds = 1;
  c.seed = seed;
  c.threads = 1;
  c.refine = 0;
  c.progress = false;
  c.rolling_grid = {1.0};
  c.sliding_grid = {1.0};
  c.work_dir = (std::filesystem::temp_directory_path() / ("dustcake-validation-calibrate-" + material)).string();
  auto r = calibrate(c, default_calibration_target(), engine);
  std::filesystem::remove_all(c.work_dir);
  return r;
}
}  // namespace

TEST_CASE("silica-lab: its calibration run again, and an unseen sample against the paper's silica") {
  const Material lab = find_material("silica-lab");
  CHECK(lab.default_radius == 0.75e-6);
  // 1. The calibration's best trial (seed 1, 64 grains, the campaign's rate), rerun from the shipped material.
  const auto same = one_trial("silica-lab", 1);
  CHECK_REL(same.rms_residual, 0.24120431704525247, 1e-9);
  // 2. Seed 2 (not used by the calibration), silica-lab against silica-pd08 at the same radius and rate.
  const auto lab2 = one_trial("silica-lab", 2);
  const auto pd2 = one_trial("silica-pd08", 2);
  MESSAGE("rms ln(model/lab) on seed 2: silica-lab ", lab2.rms_residual, ", silica-pd08 ", pd2.rms_residual);
  CHECK(lab2.rms_residual < 3.0 * same.rms_residual);  // the seed scatter of a 64-grain run, not a new misfit
  CHECK(pd2.rms_residual > 3.0 * lab2.rms_residual);   // the calibration moved the curve by more than that scatter
}
