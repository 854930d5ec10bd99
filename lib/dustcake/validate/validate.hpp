#pragma once
// `dustcake validate`: closed-form values beside the engine's measurement of the same thing, for any material
// and radius (docs/validation.md "dustcake validate"). Each check is an experiment of experiments/ run through
// the Engine seam (collide, vibrate, the chain release, the lattice probe, the two-grain drive) and compared with
// the contact/ function the rest of the code calls (one formula, two callers). The tolerance of every check
// follows from the numerics of its run (time step, sampling, bisection precision, the amplitude of the
// stimulus) and is stated with its source. SI units.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/io/plot.hpp"

namespace dustcake::experiments {
class Engine;
}

namespace dustcake::validate {

enum class Status { pass, fail, skipped, comparison };
std::string to_string(Status);

/// One check: a closed form beside a measurement.
struct Check {
  std::string name;          ///< "jkr.pull_off_force": group.quantity (--only takes a name or a group)
  std::string title;         ///< one line: what is compared
  double analytic = 0;       ///< the closed form (contact/) [unit]
  double simulated = 0;      ///< the engine's measurement [unit]
  std::string unit;          ///< SI unit of analytic, simulated and tolerance ("1" for ratios)
  double tolerance = 0;      ///< |simulated - analytic| <= tolerance passes [unit]
  std::string tolerance_source;  ///< where the tolerance comes from (time step, sampling, ...)
  Status status = Status::skipped;
  std::string command;       ///< the command line that reproduces it
  std::string note;          ///< skipped: why; otherwise what else the run showed
  std::string plot;          ///< file name of its SVG in the report directory ("" = none)
  std::optional<io::PlotSpec> figure;  ///< the plot (rendered by the report writer)
  bool pass() const { return status == Status::pass; }
  /// Sets status from |simulated - analytic| <= tolerance (and `extra`, a condition the check also needs).
  void decide(bool extra = true);
  Json json() const;
};

struct Setup {
  Material material;
  double radius = 0;         ///< monomer radius [m]
  bool full = false;         ///< --full: adds the aggregate-level comparisons
  /// Only the checks whose name is this or starts with this + "." ("" = all).
  std::string only;
  /// The options that reproduce this run, for the `command` of every check (without --only and -o), e.g.
  /// "dustcake validate --material silica-pd08 --radius 6e-07m".
  std::string command;
  /// Non-empty: the engine cannot run (e.g. no `lmp`); every check is skipped with this reason.
  std::string engine_unavailable;
  double dt_fraction = 1.0 / 50.0;  ///< time step of the runs, as a fraction of the shortest contact period
  void validate() const;     ///< InputError naming the parameter
};

struct Report {
  std::string material;
  double radius = 0;
  std::string engine;
  bool full = false;
  std::vector<Check> checks;
  double elapsed_s = 0;
  int count(Status s) const;
  bool failed() const { return count(Status::fail) > 0; }
  /// {"material", "radius_m", "engine", "suite", "checks": [...], "passed", "failed", "skipped", "comparisons",
  ///  "elapsed_s"}
  Json json() const;
  std::string markdown() const;
  /// Self-contained HTML: the tables and every plot as inline SVG.
  std::string html() const;
};

/// The names of every check of the suite (quick or full), in order.
std::vector<std::string> check_names(bool full);

/// Runs the checks on `engine`. `progress` (may be empty) is called with each check's name before it runs.
Report run(experiments::Engine& engine, const Setup& s,
           const std::function<void(const std::string&)>& progress = {});

/// Writes DIR/report.md, DIR/report.html, DIR/report.json and DIR/<check>.svg (atomically, DIR created).
void write_report(const Report& r, const std::string& dir);

}  // namespace dustcake::validate
