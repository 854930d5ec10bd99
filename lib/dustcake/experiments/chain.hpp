#pragma once
// PD08's linear-chain sound-speed experiment (section 4.3.2, eq. 4.29; docs/validation.md "Chain"): a chain of n
// equal grains at the equilibrium distance 2 r0 - delta0 along x, the first grain displaced by A delta0 towards the
// chain and released from rest; the arrival of the pulse at the last grain is timed by three criteria. Written
// once: plan_chain (set-up), an Engine's release() (stepping; the embedded engine's simulate_release, LAMMPS's
// release deck), finish_chain (arrival analysis). SI units.
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::experiments {

class Engine;

/// How the arrival of the pulse at the last grain is timed (docs/validation.md "Chain").
enum class Arrival {
  threshold,      ///< first time the last grain's displacement exceeds threshold x (amplitude x delta0)
  half_max,       ///< first time the last grain's displacement reaches half its first maximum
  velocity_peak,  ///< first maximum of the last grain's velocity
};
Arrival parse_arrival(const std::string&);  ///< "threshold" | "half-max" | "velocity-peak"
std::string to_string(Arrival);

struct ChainSetup {
  Material material;
  double radius = 0;
  int grains = 50;
  double amplitude = 0.1;   ///< displacement of the first grain towards the chain, in units of delta0
  double threshold = 0.01;  ///< for Arrival::threshold
  nbody::ModelConfig model = nbody::ModelConfig::normal_only();
  double dt_fraction = 1.0 / 50.0;
};

struct ChainResult {
  double distance = 0;     ///< (n-1)(2 r0 - delta0): centre of the first to centre of the last grain [m]
  double t_threshold = 0, t_half_max = 0, t_velocity_peak = 0;  ///< arrival times from release [s]
  double speed_threshold = 0, speed_half_max = 0, speed_velocity_peak = 0;  ///< distance / time [m/s]
  double analytic = 0;     ///< contact::chain_sound_speed(n, r0, delta0, k_n(R = r0/2), m) [m/s]
  double analytic_infinite = 0;
  double speed(Arrival a) const;
  double time(Arrival a) const;
};

/// Grains released from rest where `grains` puts them, one of them recorded every step.
struct ReleasePlan {
  aggregate::Aggregate grains;       ///< positions, radii, materials, listed contacts
  std::vector<Material> materials;   ///< grains.materials, resolved
  nbody::ModelConfig model;
  double dt_fraction = 1.0 / 50.0;
  int record = 0;                    ///< 0-based index of the recorded grain
  double duration = 0;               ///< simulated time [s]
};
/// The recorded grain every step from release (t = 0 first): displacement from its release position along x
/// and velocity along x.
struct ReleaseRecord {
  std::vector<double> t, u, vel;     ///< [s], [m], [m/s]
};

struct ChainPlan {
  ReleasePlan release;
  ChainResult result;                ///< distance and the analytic speeds filled in
  double threshold_displacement = 0; ///< threshold x amplitude x delta0 [m]
};
/// Validates the set-up and builds the chain; the run lasts 2.5 distance / analytic speed.
ChainPlan plan_chain(const ChainSetup& s);

/// The arrival analysis on a record of the last grain (time from release t, displacement u and velocity vel along
/// the chain, every step): fills t_* and speed_* from res.distance.
void chain_arrivals(ChainResult& res, const std::vector<double>& t, const std::vector<double>& u,
                    const std::vector<double>& vel, double threshold_displacement);
ChainResult finish_chain(const ChainPlan& plan, const ReleaseRecord& rec);

/// The embedded engine's release run.
ReleaseRecord simulate_release(const ReleasePlan& p);
/// The chain experiment on the embedded engine.
ChainResult simulate_chain(const ChainSetup& s);
/// The chain experiment on `engine` (`run` names the run, e.g. the LAMMPS deck directory).
ChainResult chain(Engine& engine, const ChainSetup& s, const std::string& run);

}  // namespace dustcake::experiments
