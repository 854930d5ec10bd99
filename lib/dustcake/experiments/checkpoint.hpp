#pragma once
// Checkpoint files of the long experiments (compress, wave): HDF5, layout "dustcake-checkpoint" version 1
// (docs/experiments.md "Checkpoints"). A checkpoint holds the grains the System was built from (radii,
// materials, initial positions), the full engine state (nbody::SystemState: positions, velocities, spins,
// forces, contacts with pointers, springs and sub-model history, walls, time, counters, dissipation) and the
// experiment's own state as named scalars, strings and arrays. Written atomically (a run killed while writing
// leaves the previous checkpoint intact). The engine has no random numbers, so there is no RNG state.
#include <string>
#include <utility>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/nbody/state.hpp"

namespace dustcake::experiments {

struct Checkpoint {
  std::string kind;               ///< "compress" | "wave" | ...
  aggregate::Aggregate grains;    ///< what the System was built from (positions, radii, materials; no contacts)
  nbody::SystemState system;
  std::vector<std::pair<std::string, double>> scalars;
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;

  void set(const std::string& key, double v) { scalars.emplace_back(key, v); }
  void set(const std::string& key, const std::string& v) { strings.emplace_back(key, v); }
  void set(const std::string& key, std::vector<double> v) { arrays.emplace_back(key, std::move(v)); }
  /// Lookups; throw IoError naming the key when absent.
  double scalar(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& array(const std::string& key) const;
};

void write_checkpoint(const std::string& path, const Checkpoint& c);
Checkpoint read_checkpoint(const std::string& path);

/// Decides when to write a checkpoint: every `every_steps` steps (0 = off) or every `every_seconds` of wall
/// clock (0 = off), whichever comes first.
class CheckpointTimer {
 public:
  CheckpointTimer(long every_steps, double every_seconds);
  bool due(long step);
  void reset(long step);

 private:
  long m_steps, m_last_step = 0;
  double m_seconds, m_last_clock = 0;
};

/// Progress line on stderr ("\r" updated, at most every 0.5 s), only when stderr is a terminal.
class Progress {
 public:
  explicit Progress(std::string label, bool enabled = true);
  ~Progress();
  /// fraction in [0, 1]; `detail` is appended (e.g. "P = 2.1e3 Pa").
  void update(double fraction, const std::string& detail = "");
  void finish();

 private:
  std::string m_label;
  bool m_on;
  double m_start, m_last = -1;
};

}  // namespace dustcake::experiments
