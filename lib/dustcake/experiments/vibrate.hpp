#pragma once
// The vibrating pair of PD08 Fig. 4.2 (docs/validation.md "Damping"): two equal grains in contact, compressed
// beyond the equilibrium overlap by A delta0 and released; the vibration energy over time with and without
// damping. Written once: plan_vibration, an Engine's vibrate() (the overlap and relative speed of the pair every
// step), finish_vibration (energies from the normal model's U(delta), sampling, the balance check). SI units.
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::experiments {

class Engine;

struct VibrateSetup {
  Material material;
  double radius = 0;
  double amplitude = 0.5;  ///< initial compression beyond delta0, in units of delta0
  double periods = 200;    ///< duration in normal periods T
  int samples_per_period = 4;
  nbody::ModelConfig model = nbody::ModelConfig::normal_only();
  double dt_fraction = 1.0 / 50.0;
};

struct VibrateResult {
  double period = 0;  ///< T = 2 pi sqrt(mu/k_n) [s]
  std::vector<double> t, kinetic, potential, total, dissipated;  ///< potential relative to U(delta0) [J]
  double E0 = 0;      ///< initial vibration energy U(delta0 + A delta0) - U(delta0) [J]
  /// Vibration energy (K + U - U(delta0)) left after `periods_from_start` periods, / E0 (interpolated).
  double energy_left(double periods_from_start) const;
  /// max |E_vib + dissipated - E0| / E0; NaN when the engine books no dissipation.
  double max_rel_drift = 0;
};

struct VibratePlan {
  aggregate::Aggregate grains;       ///< the pair along x, its contact listed
  std::vector<Material> materials;
  nbody::ModelConfig model;
  double dt_fraction = 1.0 / 50.0;
  contact::PairProperties pair;
  double duration = 0;               ///< [s]
  double sample_interval = 0;        ///< [s]
};
/// The pair every step from release (t = 0 first).
struct PairRecord {
  std::vector<double> t;             ///< [s]
  std::vector<double> overlap;       ///< 2 r0 - centre distance [m]
  std::vector<double> speed;         ///< relative speed of the grains [m/s]
  std::vector<double> dissipated;    ///< energy the engine booked as dissipated [J]; empty when it books none
};

VibratePlan plan_vibration(const VibrateSetup& s);
VibrateResult finish_vibration(const VibratePlan& plan, const PairRecord& rec);

/// The embedded engine's run.
PairRecord simulate_pair(const VibratePlan& p);
/// The experiment on the embedded engine.
VibrateResult simulate_vibration(const VibrateSetup& s);
/// The experiment on `engine`.
VibrateResult vibration(Engine& engine, const VibrateSetup& s, const std::string& run);

}  // namespace dustcake::experiments
