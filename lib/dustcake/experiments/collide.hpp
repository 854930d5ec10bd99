#pragma once
// Numerical experiments on the N-body engine (PD08 section 4): two-body collisions and the critical
// sticking velocity, the chain sound-speed experiment, and the vibrating pair of Fig. 4.2. SI units.
#include <functional>
#include <string>
#include <vector>

#include "dustcake/core/material.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::nbody {

// ------------------------------------------------------------------------------------------- collisions
/// sphere: an equal free grain (centre-of-mass frame); flat: a fixed true flat wall; wall_grain: a fixed PD08
/// wall grain (a big sphere, radius CollideSetup::wall_grain_radius, prescribed at rest).
enum class Target { sphere, flat, wall_grain };
Target parse_target(const std::string&);  ///< "sphere" | "flat" | "wall-grain"

struct CollideSetup {
  Material material;
  double radius = 0;              ///< monomer radius [m]
  Target target = Target::sphere; ///< an equal grain (centre-of-mass frame) or a fixed flat wall
  ModelConfig model = ModelConfig::normal_only();
  double dt_fraction = 1.0 / 50.0;  ///< dt = dt_fraction * T_min
  double impact_parameter = 0;    ///< sphere target: centre offset perpendicular to the velocity [m]
  double angle = 0;               ///< flat target: angle of the velocity from the wall normal [rad]
  double wall_grain_radius = 1e-4;  ///< PD08 wall grains: diameter 2e-2 cm [m]
  double phase = 0.37;            ///< fraction of a step at which the surfaces touch (tests phase independence)
  double stick_periods = 10;      ///< in contact this many normal periods after formation = stuck
  bool resolve_events = true;
};

struct CollisionResult {
  double velocity = 0;     ///< impact speed [m/s] (relative)
  bool stuck = false;
  double restitution = 0;  ///< |u_after| / |u_before| of the normal relative velocity (0 when stuck)
  double contact_time = 0; ///< formation to rupture (or to the end when stuck) [s]
  long steps = 0;
  double energy_balance_error = 0;  ///< |balance(end) - balance(start)| / E_kin(start)
  Energies final_energies;
};

CollisionResult simulate_collision(const CollideSetup& s, double v);

struct CriticalVelocity {
  double v_crit = 0;      ///< midpoint of the final bracket [m/s]
  double v_stick = 0, v_bounce = 0;  ///< final bracket
  double rel_precision = 0;
  int simulations = 0;
};
/// Bisection of the stick/bounce boundary to (v_bounce - v_stick) / v_crit <= rel_precision, starting from
/// the bracket [v_lo, v_hi] (expanded when it does not bracket).
CriticalVelocity find_critical_velocity(const CollideSetup& s, double v_lo, double v_hi, double rel_precision);
/// The same bisection over any stick/bounce predicate (e.g. a LAMMPS run per velocity, lammps/experiments.hpp).
CriticalVelocity find_critical_velocity(const std::function<bool(double)>& sticks, double v_lo, double v_hi,
                                        double rel_precision);

/// Pair properties of the collision (sphere-sphere or sphere-flat).
contact::PairProperties collision_pair(const CollideSetup& s);
/// The closed-form prediction matching the sub-models: sqrt(2 E_cycle/mu), or the asperity root
/// (contact::v_crit_asperity) when asperity = pd08.
double predicted_critical_velocity(const CollideSetup& s);

// ------------------------------------------------------------------------------------------- chain wave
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
  ModelConfig model = ModelConfig::normal_only();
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
ChainResult simulate_chain(const ChainSetup& s);
/// The arrival analysis of simulate_chain on a record of the last grain (time from release t, displacement u
/// and velocity vel along the chain, every step): fills t_* and speed_* from res.distance. Shared with the
/// LAMMPS chain run (lammps::run_chain), so both engines time the arrival by the same rules.
void chain_arrivals(ChainResult& res, const std::vector<double>& t, const std::vector<double>& u,
                    const std::vector<double>& vel, double threshold_displacement);

// ------------------------------------------------------------------------------------------- vibration
struct VibrateSetup {
  Material material;
  double radius = 0;
  double amplitude = 0.5;  ///< initial compression beyond delta0, in units of delta0
  double periods = 200;    ///< duration in normal periods T
  int samples_per_period = 4;
  ModelConfig model = ModelConfig::normal_only();
  double dt_fraction = 1.0 / 50.0;
};
struct VibrateResult {
  double period = 0;  ///< T = 2 pi sqrt(mu/k_n) [s]
  std::vector<double> t, kinetic, potential, total, dissipated;  ///< potential relative to U(delta0) [J]
  double E0 = 0;      ///< initial vibration energy U(delta0 + A delta0) - U(delta0) [J]
  /// Vibration energy (K + U - U(delta0)) left after `periods_from_start` periods, / E0 (interpolated).
  double energy_left(double periods_from_start) const;
  double max_rel_drift = 0;  ///< max |E_vib + dissipated - E0| / E0
};
VibrateResult simulate_vibration(const VibrateSetup& s);

}  // namespace dustcake::nbody
