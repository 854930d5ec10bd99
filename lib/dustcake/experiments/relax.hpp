#pragma once
// Stress relaxation and oscillatory strain of a periodic snapshot (docs/experiments.md "Stress relaxation"):
// what a strain probe of a porous cake measures as a function of its duration, and which contacts carry the
// relaxation. Embedded engine only (it reads the engine's per-channel dissipation and the per-contact slips).
//
// The snapshot is loaded, optionally settled with the box held (settle_time: a snapshot released from rest rings
// and relaxes), and that state is copied (nbody::System save_state / restore_state) into
//   control        the box held for the whole run (stimulus off: the sample's own drift),
//   bulk +/-       a step of the linear strain +-e on every axis: e(t) = e min(t / rise_time, 1), then held,
//   shear +/-      the same as pure shear: axis at +-e(t), axis + 1 at -+e(t), the third fixed,
// for every amplitude e; or, with a period T > 0, e(t) = e sin(2 pi t / T) for the whole run (oscillatory).
// Every edge follows L_k(t) = L_k0 (1 + n_k e(t)), n = (1, 1, 1) or the shear's (+1 on axis, -1 on axis + 1), the
// positions remapped affinely each step (System::step_scaled), exactly the box law of deform.hpp.
//
// Sampled on a logarithmic time grid (samples_per_decade per decade of time from the first step on): the diagonal
// virial stress averaged over each sample, and at each sample's end the cumulative dissipation per channel and the
// number of distinct contacts that slipped (rolling, sliding, twisting: an inelastic Wada update in a step) since the
// fork. The moduli of the response, relative to the control at the same time (the drift subtracted sample by sample):
//   K(t) = R_bulk(t) / (3 ln(1 + e)),  G(t) = R_shear(t) / (2 e),
// R the antisymmetric part (S(+) - S(-)) / 2 of the tensile response S (deform.hpp: bulk -P, shear (sigma_xx -
// sigma_zz) / 2), in which the control cancels exactly; `plus` the one-sided (S(+) - S(control)) beside it. A linear
// response gives the same K(t), G(t) at every amplitude; an elastic network K and G constant in time (the sc lattice:
// k_n / (3 d0) and k_n / (2 d0)); a network that relaxes falls from the unrelaxed (affine) modulus at the first
// samples to the relaxed one, and the energy it gives up, (M_0 - M(t)) x^2 V / 2 for the strain measure x, shows up
// in the dissipation channel that carries the relaxation. Oscillatory: the storage and loss moduli
// M' = int R sin(w t) dt / (x int sin^2(w t) dt), M'' = int R cos(w t) dt / (x int cos^2(w t) dt) over the last whole
// periods (the first one left out; x the strain measure at amplitude e; = 2 / (x n T) int ... for n whole periods).
// SI units.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

struct RelaxationSetup {
  std::vector<double> amplitudes{1e-4};  ///< linear strains e of the steps (each one +/- pair per mode) [1]
  bool bulk = true, shear = true;        ///< which modes run
  int axis = 2;                          ///< the stretched axis of the shear (axis + 1 shrunk)
  double rise_time = 10e-9;              ///< the ramp of the step [s] (>= one step)
  double hold_time = 10e-6;              ///< the run after the ramp (oscillatory: the whole run) [s]
  double period = 0;                     ///< > 0: oscillatory strain of this period instead of a step [s]
  double settle_time = 0;                ///< the box held before the fork [s]
  int samples_per_decade = 10;           ///< of the logarithmic sample grid (>= 1)
  bool slips = true;                     ///< count the contacts that slipped (a pass over the contacts per step)
  nbody::ModelConfig model;              ///< default: the `default` preset
  double dt_fraction = 1.0 / 50.0;
  RelaxationSetup();
  void validate() const;
};

/// One sample of one run (the values at the sample's end unless said otherwise).
struct RelaxationSample {
  double time = 0;                       ///< since the fork, the sample's end [s]
  double strain = 0;                     ///< e(t) of the history at the sample's end [1]
  Eigen::Vector3d stress = Eigen::Vector3d::Zero();  ///< diagonal virial stress, mean over the sample [Pa]
  nbody::Dissipation dissipated;         ///< cumulative since the fork [J]
  long slipped_rolling = 0, slipped_sliding = 0, slipped_twisting = 0;  ///< distinct contacts since the fork
  long contacts = 0;                     ///< grain-grain contacts
  long onsets = 0, ruptures = 0;         ///< since the fork
};

struct RelaxationRun {
  std::string name;                      ///< "control", "bulk+", "shear-", ...
  double amplitude = 0;                  ///< e (signed) [1]
  Eigen::Vector3d weights = Eigen::Vector3d::Zero();  ///< n
  std::vector<RelaxationSample> samples;
  /// Oscillatory: int sigma_kk sin(w t) dt and int sigma_kk cos(w t) dt over the analysis window [Pa s].
  Eigen::Vector3d sin_integral = Eigen::Vector3d::Zero(), cos_integral = Eigen::Vector3d::Zero();
  double sin2_integral = 0, cos2_integral = 0;  ///< int sin^2(w t) dt, int cos^2(w t) dt over it [s]
  double window = 0;                     ///< length of that window [s]
  long steps = 0;
};

/// One modulus at one amplitude, sample by sample (the samples of the runs, the same grid).
struct RelaxationCurve {
  DeformMode mode = DeformMode::isotropic;
  double amplitude = 0;                  ///< e [1]
  std::vector<double> time;              ///< [s]
  std::vector<double> modulus;           ///< from (S+ - S-)/2 - 0 [Pa] (K or G)
  std::vector<double> plus;              ///< from S+ - S(control) [Pa]
  /// Dissipation of the +/- runs beyond the control's, per channel, mean of + and - [J].
  std::vector<nbody::Dissipation> excess;
  /// Contacts that slipped in the +/- runs beyond the control's (mean of + and -), per channel.
  std::vector<double> slips_rolling, slips_sliding, slips_twisting;
  double storage = 0, loss = 0;          ///< oscillatory only [Pa]
  /// Step only: the modulus at the first sample after the ramp (the unrelaxed end) and at the last sample [Pa];
  /// the time after the ramp where it first crossed the mean of the two (0 if never, or if they differ by < 1 %) [s].
  double instant = 0, final = 0, half_time = 0;
  /// (instant - final) x^2 V / 2: the elastic energy the relaxation gives up, x the strain measure [J].
  double released = 0;
};

struct RelaxationResult {
  RelaxationSetup setup;
  double filling_factor = 0, pressure = 0, coordination = 0;  ///< the forked state [1], [Pa], [1]
  double settle_drift = 0;               ///< the virial pressure's change over the settling [Pa]
  double volume = 0;                     ///< box volume of the forked state [m^3]
  /// The affine moduli of the normal springs at the forked state (every contact stretched by the box's strain, no
  /// grain relaxing; the tangential springs and the pre-stress left out): K_aff = sum k l^2 / (9 V),
  /// G_aff = sum k l^2 (n_a^2 - n_b^2)^2 / (4 V), k = dF/d(delta) of the JKR curve at the contact's overlap, l the
  /// branch length, a the shear's stretched axis, b = a + 1 (the sc lattice: k_n / (3 d0), k_n / (2 d0)) [Pa].
  double affine_bulk = 0, affine_shear = 0;
  double dt = 0;                         ///< [s]
  long grains = 0, steps = 0;            ///< grains; steps of every run together
  RelaxationRun control;
  std::vector<RelaxationRun> runs;       ///< + and - per mode and amplitude
  std::vector<RelaxationCurve> curves;   ///< per mode and amplitude
};

/// The steps at which samples end: a logarithmic grid of `per_decade` per decade from step 1 to `total`, each
/// boundary a distinct step, the ramp's last step (`ramp` > 0) one of them, `total` the last.
std::vector<long> relaxation_grid(long total, long ramp, int per_decade);

/// One run on a running system: the edges follow L_k0 (1 + n_k e(t)) with e(t) = `history`(t) (t from the
/// run's start), sampled at the steps of `grid` (relaxation_grid). Oscillatory integrals over [t_from, end].
RelaxationRun relaxation_run(nbody::System& sys, const Eigen::Vector3d& weights,
                             const std::function<double(double)>& history, const std::vector<long>& grid, bool slips,
                             double period = 0, double t_from = 0);

/// The measurement on the embedded engine.
RelaxationResult relaxation(const aggregate::Aggregate& periodic_snapshot, const RelaxationSetup& s);

}  // namespace dustcake::experiments
