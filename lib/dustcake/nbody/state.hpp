#pragma once
// A complete, engine-independent snapshot of a System for checkpoints (docs/experiments.md "Checkpoints"):
// everything that the next step() reads, so that System::restore_state(System::save_state()) continues
// bitwise identically. Derived data (candidate pair list, pair-type table, contact lookup flags) is
// rebuilt deterministically from it. SI units.
#include <Eigen/Core>
#include <vector>

#include "dustcake/nbody/submodel.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::nbody {

struct SystemState {
  double time = 0, dt = 0, skin = 0;  ///< [s], [s], [m]
  long rebuilds = 0;
  EventCounts events;
  Dissipation dissipated;
  double external_work = 0;  ///< [J]
  std::vector<Eigen::Vector3d> x, v, w, F, T, F_ext, x_build;  ///< per grain (x_build: last neighbour build)
  std::vector<char> prescribed;                               ///< 1 = prescribed body (infinite mass)
  /// Contacts in the engine's (reduction) order, whole: per-contact state (pointers, wall anchor, sub-model
  /// history) and the cached values of the last force evaluation that the next step reads (delta, fn_el,
  /// tangential force and spring energies for event resolution). pt and cand are re-derived on restore.
  std::vector<Contact> contacts;
  std::vector<Wall> walls;                                    ///< flat walls (history not kept)
  PeriodicBox box;                                            ///< periodic box (may have been rescaled)
};

}  // namespace dustcake::nbody
