#pragma once
// Two-body impacts and the critical sticking velocity (PD08 section 4.2; docs/experiments.md "Collisions").
// The protocol (set-up, validation, the closed-form prediction, the bisection) is written once here; an Engine
// runs each impact (experiments/engine.hpp): simulate_collision is the embedded engine's, lammps::run_collision
// LAMMPS's. SI units.
#include <functional>
#include <string>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

class Engine;

/// sphere: an equal free grain (centre-of-mass frame); flat: a fixed true flat wall; wall_grain: a fixed PD08
/// wall grain (a big sphere, radius CollideSetup::wall_grain_radius, prescribed at rest).
enum class Target { sphere, flat, wall_grain };
Target parse_target(const std::string&);  ///< "sphere" | "flat" | "wall-grain"
std::string to_string(Target);

struct CollideSetup {
  Material material;
  double radius = 0;              ///< monomer radius [m]
  Target target = Target::sphere; ///< an equal grain (centre-of-mass frame) or a fixed flat wall
  nbody::ModelConfig model = nbody::ModelConfig::normal_only();
  double dt_fraction = 1.0 / 50.0;  ///< dt = dt_fraction * T_min
  double impact_parameter = 0;    ///< sphere target: centre offset perpendicular to the velocity [m]
  double angle = 0;               ///< flat target: angle of the velocity from the wall normal [rad]
  double wall_grain_radius = 1e-4;  ///< PD08 wall grains: diameter 2e-2 cm [m]
  double phase = 0.37;            ///< fraction of a step at which the surfaces touch (tests phase independence)
  double stick_periods = 10;      ///< in contact this many normal periods after formation = stuck
  bool resolve_events = true;

  /// Range checks of the set-up and of an impact speed v (> 0); InputError naming the option.
  void validate(double v) const;
};

struct CollisionResult {
  double velocity = 0;     ///< impact speed [m/s] (relative)
  bool stuck = false;
  double restitution = 0;  ///< |u_after| / |u_before| of the normal relative velocity (0 when stuck)
  double contact_time = 0; ///< formation to rupture (or to the end when stuck) [s]
  long steps = 0;
  /// |balance(end) - balance(start)| / E_kin(start); engines without energy bookkeeping (EngineFeatures::
  /// energy_balance false) leave it 0.
  double energy_balance_error = 0;
  nbody::Energies final_energies;
};

/// One impact on the embedded engine (the EmbeddedEngine's collide).
CollisionResult simulate_collision(const CollideSetup& s, double v);

struct CriticalVelocity {
  double v_crit = 0;      ///< midpoint of the final bracket [m/s]
  double v_stick = 0, v_bounce = 0;  ///< final bracket
  double rel_precision = 0;
  int simulations = 0;
};
/// Bisection of the stick/bounce boundary of any stick/bounce predicate to (v_bounce - v_stick) / v_crit <=
/// rel_precision, starting from the bracket [v_lo, v_hi] (expanded when it does not bracket).
CriticalVelocity find_critical_velocity(const std::function<bool(double)>& sticks, double v_lo, double v_hi,
                                        double rel_precision);
/// The same on the embedded engine.
CriticalVelocity find_critical_velocity(const CollideSetup& s, double v_lo, double v_hi, double rel_precision);

/// Pair properties of the collision (sphere-sphere, sphere-flat, or sphere-wall grain).
contact::PairProperties collision_pair(const CollideSetup& s);
/// The closed-form prediction matching the sub-models of s.model (nbody::sticking_velocity) [m/s].
double predicted_critical_velocity(const CollideSetup& s);

// ----------------------------------------------------------------------------------- on an engine
/// One impact at relative speed v on `engine`; `run` names it (the LAMMPS engine's deck directory).
CollisionResult collide(Engine& engine, const CollideSetup& s, double v, const std::string& run);
/// The prediction for the model the engine runs (Engine::use_model: LAMMPS integrates the lammps-2021 family,
/// whose threshold is the load-controlled cycle energy) [m/s].
double predicted_critical_velocity(const Engine& engine, const CollideSetup& s);
/// v_crit on the engine: bisection from [0.7, 1.4] x predicted_critical_velocity(engine, s); the runs are named
/// "vcrit000", "vcrit001", ... in order.
CriticalVelocity critical_velocity(Engine& engine, const CollideSetup& s, double rel_precision);

}  // namespace dustcake::experiments
