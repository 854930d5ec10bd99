#pragma once
// `dustcake calibrate`: the rolling and sliding strength factors of a material fitted so that the isotropic
// (periodic-box) compression curve Sigma(phi) of the model matches a target curve (docs/tables.md "Calibrating a
// material").
//
// The factors are the material's `rolling_multiplier` f_r and `sliding_multiplier` f_s (core/material.hpp): f_r
// multiplies the rolling stiffness k_r = 4 Fc / R, hence the rolling friction k_r xi_crit and the rolling energy
// E_roll = 6 pi^2 gamma R xi_crit; f_s multiplies the sliding stiffness k_s = 8 G* a0, hence the sliding threshold
// k_s xi_s,crit (contact::pair_properties; Wada et al. 2007). Seizinger, Speith & Kley 2012 (A&A 541, A59) found
// both must be raised above the Wada values for the model to follow the laboratory compression curves. f = 1 is
// the paper's model.
//
// Each trial (f_r, f_s) compresses the same `seeds` initial samples (tables::campaign_aggregate: common random
// numbers, so the objective changes only through the factors) in the shrinking periodic box at the table
// campaign's strain rate (tables::campaign_strain_rate), through an experiments::Engine; the runs are binned like a
// table build (tables::compression_curve), the model's Sigma at each target phi inside the simulated range is the
// log-linear interpolation of its bin means, and the residual per target point is r_i = ln(Sigma_model /
// Sigma_target). The objective S = sum r_i^2 (equal weights in ln Sigma).
//
// The optimiser (minimise_log_grid, tested on stub objectives) works in u = ln f_r, v = ln f_s: a log grid (the
// grid is extended by one step past an edge where its best point lies, at most `max_extend` times), then
// `refine` steps of a quadratic model of S fitted to the evaluated points near the best one, each stepping to the
// model's minimum (inside one grid step of the best) with one more trial. The uncertainties come from the
// Hessian H of the last quadratic model: Gauss-Newton, cov(u, v) = 2 s^2 H^-1 with s^2 = S_min / (n - 2) (n the
// residual count; points treated as independent -- neighbouring phi bins of one run are correlated, so this is
// a lower bound on the error); sigma(f) = f sigma(u). A factor whose curvature is not positive (the curve does not
// depend on it over the grid) is reported as unconstrained (sigma = inf) and flagged, the other then has its error
// with it held; both curved but not jointly (a valley along a combination): neither is constrained.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dustcake/core/material.hpp"

namespace dustcake::experiments {
class Engine;
}

namespace dustcake::tables {

// ---- the target curve ------------------------------------------------------------------------------------

struct CalibrationTarget {
  std::string name;                 ///< "omnidirectional" or the CSV file's path
  std::string description;          ///< formula and citation, or "CSV file ..."
  double radius = 0;                ///< grain radius the target was measured with [m]; 0 = not stated
  std::vector<double> phi, sigma;   ///< strictly increasing phi in (0, 1) [1]; Sigma > 0 [Pa]
};

/// Parses a target CSV: '#' comments and blank lines skipped; a header naming the columns `phi` and `Sigma`
/// (case-insensitive, any order, other columns ignored; `Sigma [kPa]` gives the unit of bare numbers, default
/// Pa); values may carry unit suffixes ("2.5kPa", "300 Pa"). >= 3 rows, phi strictly increasing in (0, 1),
/// Sigma > 0 and finite. Throws InputError naming `source`, the line and the value.
CalibrationTarget calibration_target_from_csv_text(const std::string& text, const std::string& source);
/// The same from a file (IoError when it cannot be read).
CalibrationTarget calibration_target_from_csv(const std::string& path);
/// The default target: the omnidirectional laboratory curve miluphcuda defaults to (laws::omnidirectional_sirono,
/// grains of r0 = 0.75 um) at phi = 0.15, 0.175, ..., 0.45.
CalibrationTarget default_calibration_target();

// ---- the optimiser ---------------------------------------------------------------------------------------

/// One evaluated point of the optimiser.
struct GridPoint {
  double u = 0, v = 0;             ///< ln f_r, ln f_s
  std::vector<double> residual;    ///< the objective's residual vector (NaN entries are skipped)
  double objective = 0;            ///< sum of squares of the finite residuals
  int used = 0;                    ///< finite residuals
  std::string stage;               ///< "grid", "extend", "refine"
};

struct LogGridOptions {
  std::vector<double> u_grid, v_grid;  ///< the log grids (strictly increasing; a single value: that factor fixed)
  int refine = 2;                      ///< quadratic-model steps after the grid
  int max_extend = 2;                  ///< grid extensions per edge where the best point lies
  double u_min = -1e300, u_max = 1e300, v_min = -1e300, v_max = 1e300;  ///< hard limits of u and v
};

struct LogGridResult {
  double u = 0, v = 0;                        ///< the best evaluated point
  double objective = 0;
  int used = 0;
  double sigma_u = 0, sigma_v = 0, correlation = 0;  ///< 1-sigma of u, v (inf: unconstrained), their correlation
  bool u_constrained = true, v_constrained = true;
  bool on_limit_u = false, on_limit_v = false;       ///< the best point is on the edge of the (extended) grid
  std::vector<GridPoint> points;              ///< every evaluation, in order
};

/// Residual vector of a trial (u, v) = (ln f_r, ln f_s).
using ResidualFunction = std::function<std::vector<double>(double u, double v)>;
/// Minimises sum r_i^2 over (u, v) as described in the header. Throws InputError for empty or unsorted grids,
/// DomainError when no trial gives >= 3 finite residuals.
LogGridResult minimise_log_grid(const ResidualFunction& f, const LogGridOptions& o,
                                const std::function<void(const GridPoint&)>& on_point = {});

// ---- the calibration -------------------------------------------------------------------------------------

/// One trial as the calibration reports it.
struct CalibrationTrial {
  double rolling = 0, sliding = 0;   ///< f_r, f_s
  double objective = 0;              ///< sum r_i^2
  int used = 0;                      ///< target points inside the simulated range
  std::string stage;
};

struct CalibrationConfig {
  std::string material = "silica-pd08";   ///< built-in name or .toml path: the base material
  double radius = 0;                      ///< r0 [m]; 0 = the target's radius if stated, else the material's
  std::string initial = "rbd";            ///< initial structure (tables/initial.hpp)
  std::size_t grains = 64;                ///< per run
  int seeds = 2;                          ///< initial samples (seeds seed .. seed + seeds - 1), the same for every trial
  std::uint64_t seed = 1;
  double strain_rate = 0;                 ///< [1/s]; 0 = campaign_strain_rate(material, radius)
  std::vector<double> rolling_grid{1, 2.5, 6.25, 15.625};  ///< trial factors f_r (log grid)
  std::vector<double> sliding_grid{1, 2.5, 6.25};          ///< trial factors f_s
  int refine = 2;
  int threads = 2;                        ///< seeds simulated concurrently (each single-threaded)
  std::string work_dir;                   ///< required: the trial materials (TOML) are written here
  bool progress = true;                   ///< progress line on a terminal (stderr)
  std::string command_line;               ///< recorded in the result
  /// Called after each trial (e.g. a log line); may be empty.
  std::function<void(const CalibrationTrial&)> on_trial;
};


struct CalibrationResult {
  std::string material;              ///< the base material
  double radius = 0;                 ///< [m]
  std::string initial;
  std::size_t grains = 0;
  int seeds = 0;
  std::uint64_t seed = 0;
  double strain_rate = 0;            ///< [1/s]
  CalibrationTarget target;
  double rolling = 1, sliding = 1;   ///< the fitted factors
  double rolling_sigma = 0, sliding_sigma = 0;  ///< their 1-sigma (inf: unconstrained)
  double correlation = 0;            ///< of ln f_r and ln f_s
  bool rolling_constrained = true, sliding_constrained = true;
  bool rolling_on_limit = false, sliding_on_limit = false;  ///< best point on the edge of the searched grid
  std::vector<std::string> warnings; ///< degenerate factors (unconstrained, on a limit, sigma > value)
  /// Per target point at the best factors: model Sigma (NaN outside the simulated range) and its 1-sigma
  /// (seed standard error), the residual ln(model / target) (NaN outside).
  std::vector<double> model, model_sigma, residual;
  double rms_residual = 0;           ///< sqrt(S / n) at the best factors [1, in ln Sigma]
  double simulated_lo = 0, simulated_hi = 0;  ///< the simulated range at the best factors [1]
  std::vector<CalibrationTrial> trials;
  int runs = 0;                      ///< compressions run (trials x seeds)
  long steps = 0;                    ///< integration steps in all
  double wall_seconds = 0;
  std::string command_line;
};

/// The material with the factors applied (name "<base>-calibrated" unless `name` given; provenance in notes).
Material calibrated_material(const Material& base, double rolling, double sliding, const std::string& name = "");

/// Runs the calibration. Throws InputError for bad settings (grids <= 0 or unsorted, grains < 16, seeds < 1,
/// an empty work_dir), DomainError when the runs cover < 3 target points.
CalibrationResult calibrate(const CalibrationConfig& c, const CalibrationTarget& target, experiments::Engine& engine);

}  // namespace dustcake::tables
