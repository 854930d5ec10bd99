#include "dustcake/experiments/vcrit_scan.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/engine.hpp"

namespace dustcake::experiments {

int converged_step_index(const std::vector<double>& v_crit, double tolerance) {
  require_in_range("v_crit convergence tolerance", tolerance, 0.0, 0.5, "", false, true);
  if (v_crit.empty()) throw InputError("v_crit sequence", "empty", "at least one step");
  const double ref = v_crit.back();
  if (!std::isfinite(ref) || !(ref > 0)) return -1;
  int k = static_cast<int>(v_crit.size()) - 1;
  // Walk from the finest step towards the coarse end while every value stays in the band.
  while (k > 0) {
    const double v = v_crit[static_cast<std::size_t>(k - 1)];
    if (!std::isfinite(v) || std::abs(v - ref) > tolerance * ref) break;
    --k;
  }
  return k;
}

StepScan scan_critical_velocity(Engine& engine, const CollideSetup& s, const std::vector<int>& ns, double tolerance,
                                double rel_precision, const std::function<void(const StepPoint&)>& progress) {
  require_in_range("v_crit convergence tolerance", tolerance, 0.0, 0.5, "", false, true);
  require_in_range("bisection precision", rel_precision, 1e-8, 0.5);
  if (ns.empty()) throw InputError("steps per period", "none", "at least one n (dt = T_min / n)");
  for (std::size_t k = 0; k < ns.size(); ++k) {
    if (ns[k] < 3) throw InputError("steps per period", std::to_string(ns[k]), ">= 3 (dt <= T_min / 3)");
    if (k > 0 && ns[k] <= ns[k - 1])
      throw InputError("steps per period", std::to_string(ns[k]), "> " + std::to_string(ns[k - 1]) + " (increasing)");
  }
  StepScan scan;
  scan.engine = engine.name();
  scan.tolerance = tolerance;
  scan.rel_precision = rel_precision;
  // The time step of the runs, as both engines fix it (engine_timestep: the embedded System's rule, which the
  // LAMMPS decks take over): dt = T_min / n with T_min the shortest contact period of the model that runs.
  const nbody::ModelConfig runs = engine.use_model(s.model).runs;
  const aggregate::Aggregate one = equal_grains({Eigen::Vector3d::Zero()}, s.radius, s.material.name);
  CollideSetup at = s;
  const double predicted = predicted_critical_velocity(engine, s);
  std::vector<double> values;
  for (int n : ns) {
    StepPoint p;
    p.n = n;
    at.dt_fraction = 1.0 / n;
    p.dt = engine_timestep(one, runs, at.dt_fraction, {s.material});
    if (scan.t_min == 0) scan.t_min = p.dt * n;
    int k = 0;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      p.vc = find_critical_velocity(
          [&](double v) {
            char name[48];
            std::snprintf(name, sizeof name, "n%d-vcrit%03d", n, k++);
            const CollisionResult r = collide(engine, at, v, name);
            p.steps += r.steps;
            return r.stuck;
          },
          0.7 * predicted, 1.4 * predicted, rel_precision);
      p.ok = true;
    } catch (const InputError&) {
      throw;  // a bad set-up is the caller's error, at every step
    } catch (const Error& e) {
      p.error = e.what();
    }
    p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    values.push_back(p.ok ? p.vc.v_crit : std::nan(""));
    scan.points.push_back(p);
    if (progress) progress(scan.points.back());
  }
  scan.converged = converged_step_index(values, tolerance);
  return scan;
}

}  // namespace dustcake::experiments
