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

/// One contact with its per-contact state and the cached values of the last force evaluation that the
/// next step uses (event detection reads delta and fn_el of the previous step).
struct ContactRecord {
  int i = -1, j = -1;          ///< grains; j < 0: flat wall (-1 - j)
  ContactState s;              ///< pointers n1, n2, wall anchor, sub-model history
  bool asperity_taken = true;
  double delta = 0, a = 0, fn_el = 0, fn_damp = 0;  ///< [m], [m], [N], [N]
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  Eigen::Vector3d F1 = Eigen::Vector3d::Zero(), M1 = Eigen::Vector3d::Zero(), M2 = Eigen::Vector3d::Zero();
};

struct SystemState {
  double time = 0, dt = 0, skin = 0;  ///< [s], [s], [m]
  long rebuilds = 0;
  EventCounts events;
  Dissipation dissipated;
  double external_work = 0;  ///< [J]
  std::vector<Eigen::Vector3d> x, v, w, F, T, F_ext, x_build;  ///< per grain (x_build: last neighbour build)
  std::vector<char> prescribed;                               ///< 1 = prescribed body (infinite mass)
  std::vector<ContactRecord> contacts;                        ///< in the engine's (reduction) order
  std::vector<Wall> walls;                                    ///< flat walls (history not kept)
};

}  // namespace dustcake::nbody
