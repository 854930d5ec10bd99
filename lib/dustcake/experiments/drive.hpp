#pragma once
// Two grains in contact driven along a prescribed path or by a constant force: the probes of the contact laws one
// contact at a time (docs/validation.md "dustcake validate"): the quasi-static JKR force-separation curve (both
// grains prescribed, no inertia: the engine's branch, snap-in and rupture rules alone), the onset of sliding (a
// prescribed tangential translation), twisting (a free grain spun about the line of centres) and rolling (a free
// grain pushed round a fixed neighbour). Written once: a DrivePlan, an Engine's drive() (the embedded engine's
// simulate_drive; engines without the protocol refuse it) and the record the checks analyse. SI units.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

/// Grain 0 is held at rest (prescribed); grain 1 either follows `legs` (prescribed, no rotation) or is free with
/// `initial_velocity`, `initial_spin` and a constant `external_force` for `duration`.
struct DrivePlan {
  aggregate::Aggregate grains;      ///< two grains, their contact listed when they start in contact
  std::vector<Material> materials;  ///< grains.materials, resolved
  nbody::ModelConfig model;
  double dt_fraction = 1.0 / 50.0;
  struct Leg {
    double duration = 0;                                  ///< [s]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   ///< of grain 1 [m/s]
  };
  std::vector<Leg> legs;            ///< non-empty: grain 1 prescribed along these legs in turn
  Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero(), initial_spin = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();
  double duration = 0;              ///< free grain 1: simulated time [s]
  /// Stop as soon as the contact has broken (after having existed).
  bool stop_at_rupture = false;
  void validate() const;
};

/// Grain 1 every step from the start (t = 0 first).
struct DriveRecord {
  double dt = 0;                             ///< [s]
  std::vector<double> t;                     ///< [s]
  std::vector<Eigen::Vector3d> x, v, w;      ///< position, velocity, angular velocity of grain 1
  std::vector<Eigen::Vector3d> force;        ///< contact force of grain 0 on grain 1 [N]
  std::vector<int> contacts;                 ///< contacts of the pair (0 or 1)
  std::vector<nbody::Dissipation> dissipated;  ///< cumulative, per channel [J]
};

/// The embedded engine's run.
DriveRecord simulate_drive(const DrivePlan& p);

}  // namespace dustcake::experiments
