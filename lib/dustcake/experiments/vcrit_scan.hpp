#pragma once
// The critical sticking velocity against the time step: v_crit(dt) for dt = T_min / n on one Engine, and the
// step at which it has converged (docs/performance.md "Time to a converged v_crit"). The time to solution of
// an engine is the wall time of the whole bisection at its converged step. SI units.
#include <functional>
#include <string>
#include <vector>

#include "dustcake/experiments/collide.hpp"

namespace dustcake::experiments {

/// The convergence rule. `v_crit` holds v_crit(dt_k) from the coarsest step to the finest (steps strictly
/// decreasing); a failed bisection is NaN. The converged step is the largest step k such that v_crit at k and at
/// every finer step lies within `tolerance` (relative) of the finest step's value: a coarse value that falls
/// inside the band by chance, with a finer one outside it, does not count. Returns the index k, or -1 when the
/// finest value is missing (nothing to converge to). InputError for a tolerance outside (0, 0.5] or an empty list.
int converged_step_index(const std::vector<double>& v_crit, double tolerance);

struct StepPoint {
  int n = 0;                ///< dt = T_min / n
  double dt = 0;            ///< [s]
  bool ok = false;          ///< the bisection bracketed and finished
  std::string error;        ///< why not (the engine's message)
  CriticalVelocity vc;      ///< the bisection (simulations: impacts run)
  long steps = 0;           ///< time steps of all the bisection's impacts together
  double wall_s = 0;        ///< wall time of the whole bisection [s]
};

struct StepScan {
  std::string engine;       ///< Engine::name()
  double tolerance = 0;     ///< relative, of the convergence rule
  double rel_precision = 0; ///< of each bisection (its final bracket's width / v_crit)
  double t_min = 0;         ///< the engine's shortest contact period [s] (dt = t_min / n)
  std::vector<StepPoint> points;  ///< in the order of `n` (coarse to fine)
  int converged = -1;       ///< index into points (converged_step_index), -1 when none
  const StepPoint* converged_point() const { return converged >= 0 ? &points[static_cast<std::size_t>(converged)] : nullptr; }
};

/// v_crit on `engine` at dt = T_min / n for each n of `ns` (strictly increasing, each >= 3: the engine's largest
/// step is T_min / 3), each a bisection (as critical_velocity: from the bracket [0.7, 1.4] x the prediction) to
/// `rel_precision`, which should be well below `tolerance` (the bisection's own error, up to half its bracket,
/// enters every comparison); then the converged step by converged_step_index(tolerance). A bisection that fails
/// (no bracket, an engine error) is recorded in its point, not thrown; an InputError of the set-up is thrown.
/// `progress` (may be empty) is called after each point. The impacts are named "n<N>-vcrit<k>" (the LAMMPS
/// engine's run directories).
StepScan scan_critical_velocity(Engine& engine, const CollideSetup& s, const std::vector<int>& ns, double tolerance,
                                double rel_precision, const std::function<void(const StepPoint&)>& progress = {});

}  // namespace dustcake::experiments
