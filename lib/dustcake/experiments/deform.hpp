#pragma once
// Diagonal deformations of a periodic box at constant rate (docs/experiments.md "Deforming a periodic box"):
// the expansion probe (isotropic), uniaxial tension (one axis stretched, the other two fixed) and pure shear (one
// axis stretched, the next one shrunk at the same rate, the third fixed: volume-preserving to first order).
//
// The box law: every edge k follows L_k(t) = L_k0 (1 + s_k t / L0), L0 the mean initial edge and s_k the edge
// speed of axis k in mean-edge units [m/s], i.e. the engineering strain rate s_k / L0 (LAMMPS `fix deform ...
// erate`). With equal s_k (isotropic) every edge is scaled by the same factor (L + s dt)/L per step, L the mean
// edge: the same law, and bitwise the expansion of earlier versions. Positions are remapped affinely.
//
// Measured every step and averaged over each sample: the diagonal virial stress sigma_kk = (1/V)[sum m v_k^2 +
// sum_contacts r_ij,k F_ij,k] (compressive positive, LAMMPS `compute pressure` convention; P = trace/3 from
// nbody::System::virial_pressure), the per-axis strains L_k/L_k0 - 1 and the mean-edge strain L/L0 - 1. The
// response conjugate to the deformation is the tensile stress
//     S = -sum_k n_k sigma_kk / sum_k |n_k|,   n = s / max_k |s_k|
// (uniaxial along z: -sigma_zz; pure shear +z/-x: (sigma_xx - sigma_zz)/2; isotropic expansion: -P).
//
// Written once: a DeformPlan (the probe, tension and shear set-ups below build it), an Engine's deform() (the
// embedded engine's deform_system, LAMMPS's deform deck), and the finish steps finish_probe / finish_strength.
// SI units.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::nbody {
class System;
}

namespace dustcake::experiments {

class Engine;
struct DeformHooks;
struct IsotropicSample;

/// The stop rule and rate of one deformation run.
struct DeformPlan {
  Eigen::Vector3d edge_speed = Eigen::Vector3d::Zero();  ///< s_k [m/s] (mean-edge units, see above)
  long sample_steps = 200;      ///< steps per sample (>= 1)
  /// The strain of the stop rule: -1 the mean-edge strain L/L0 - 1, else axis k's L_k/L_k0 - 1.
  int control_axis = -1;
  double max_strain = 0.08;     ///< stop when |control strain| reaches this [1]
  double stress_fraction = 0;   ///< stop when S has fallen below this fraction of its peak (> 0); 0 = off [1]
  /// The peak (of the stop rule and of finish_strength) is sought only from this |control strain| on: a snapshot
  /// released from rest rings in its first samples, and that spike is not the strength [1]; 0 = from the start.
  double min_strain = 0;
  std::string strain_reason = "strain reached --max-strain";  ///< the stop reason of max_strain
  /// Stop after this many steps (at the end of a sample; 0 = off). The zero-strain control runs with edge_speed 0
  /// and stops only here (and at no contacts left).
  long max_steps = 0;
  /// The weights n of the response S when edge_speed is 0 (the control: the weights of the run it controls);
  /// zero: n = s / max |s_k|.
  Eigen::Vector3d response_weights = Eigen::Vector3d::Zero();
  /// Ramp and hold (> 0; EngineFeatures::ramp_hold): when the control strain reaches max_strain (at a sample's
  /// end), the box is held (every edge speed 0) for this many more steps, sampled as before, and the run stops
  /// there (DeformRecord::hold_from marks the first held sample; the stress-fraction rule is off in the hold).
  long hold_steps = 0;
  nbody::ModelConfig model;
  double dt_fraction = 1.0 / 50.0;
  void validate() const;
  /// n = s / max |s_k| (the weights of the response S), or response_weights normalised the same way.
  Eigen::Vector3d direction() const;
};

/// The samples of one deformation run and the state it started from.
struct DeformRecord {
  std::vector<IsotropicSample> samples;
  double filling_factor = 0;    ///< start state [1]
  double pressure = 0;          ///< virial pressure of the start state [Pa]
  double coordination = 0;      ///< 2 contacts / N of the start state
  double dt = 0;                ///< [s]
  long steps = 0;
  std::string stop_reason;
  /// Ramp and hold (DeformPlan::hold_steps > 0): the index of the first sample with the box held; 0 = no hold.
  std::size_t hold_from = 0;
};

/// The response S of a sample for a plan (see above) [Pa].
double tensile_response(const DeformPlan& plan, const IsotropicSample& x);

/// The stop rule of a deformation run, fed one sample at a time by either engine: |control strain| at the
/// sample's last step >= max_strain (plan.strain_reason), S fell below stress_fraction of its peak so far, or no
/// grain-grain contact left (`contacts` < 0: the engine cannot count its bonds, the last rule is not applied).
class DeformStopRule {
 public:
  explicit DeformStopRule(const DeformPlan& plan) : m_plan(plan) {}
  /// "" = go on.
  std::string after(const IsotropicSample& x, double control_strain, long contacts);
  /// Steps run so far (for max_steps; engines that do not call it never stop on max_steps).
  void set_steps(long steps) { m_steps_done = steps; }

 private:
  const DeformPlan& m_plan;
  double m_peak = 0;
  long m_steps_done = 0;
};

/// The embedded engine's deformation of a running system (advanced by the run): every step one engine step,
/// then the box scaled by the law above; `vol` the grain volume for the filling factor. Fills everything of the
/// record but the start state. `after_sample` (optional) is called after each sample with the record so far
/// (its stop_reason set on the last one), the system in the state of that sample's last step.
DeformRecord deform_system(nbody::System& sys, double vol, const DeformPlan& plan,
                           const std::function<void(const DeformRecord&)>& after_sample = {});

// ----------------------------------------------------------------------------------- tension and shear
enum class DeformMode { isotropic, uniaxial, pure_shear };
DeformMode parse_deform_mode(const std::string&);  ///< "isotropic" | "uniaxial" | "shear"
std::string to_string(DeformMode);

/// Uniaxial tension or pure shear of a periodic snapshot until a stop rule set by the caller.
struct StrengthSetup {
  DeformMode mode = DeformMode::uniaxial;
  int axis = 2;                 ///< the stretched axis; pure shear shrinks axis (axis + 1) % 3
  double edge_speed = 0.05;     ///< speed of the moving edges (mean-edge units) [m/s]; strain rate edge_speed / L0
  long sample_steps = 0;        ///< steps per sample; 0 = automatic (200 samples up to max_strain, at most 200)
  double max_strain = 0.1;      ///< stop at this strain of the stretched axis [1]
  double stress_fraction = 0;   ///< stop when S fell below this fraction of its peak (0 = off) [1]
  double min_strain = 0;        ///< the peak is sought from this strain on (DeformPlan::min_strain) [1]
  nbody::ModelConfig model;     ///< default: the `default` preset
  double dt_fraction = 1.0 / 50.0;
  StrengthSetup();
};

struct StrengthResult {
  DeformMode mode = DeformMode::uniaxial;
  int axis = 2;
  double peak_stress = 0;       ///< the largest S [Pa]
  double peak_strain = 0;       ///< control strain there [1]
  /// The peak was passed (S fell below stress_fraction of it, or the last sample is below the peak): a strength;
  /// false: the run stopped while S still rose, so peak_stress is a lower bound.
  bool peak_passed = false;
  double modulus = 0;           ///< dS/d(strain) of a least-squares line over the first 10 % of max_strain [Pa]
  DeformPlan plan;              ///< as run
  DeformRecord record;
};

/// The plan of a strength test on a periodic snapshot (box edge L0, time step dt of the engine).
DeformPlan strength_plan(const StrengthSetup& s, double L0, double dt);
StrengthResult finish_strength(const StrengthSetup& s, const DeformPlan& plan, DeformRecord rec);
/// The strength test on `engine`.
StrengthResult strength(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const StrengthSetup& s,
                        const std::string& run);
/// The same, with frames of the grains (engine.hpp DeformHooks: `tensile --snapshot/--trajectory`).
StrengthResult strength(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const StrengthSetup& s,
                        const DeformHooks& hooks, const std::string& run);

// ----------------------------------------------------------------------------------- the live state as a fork
/// The live state of a running compression as an engine hands it to the forks below (the engine seam of the forks:
/// one analysis, two engines). `deform` runs one deformation plan from a fresh copy of that state and returns its
/// record (each call independent of the others, so the forks can be tasks); `tag` names the run ("tension",
/// "shear-half", "bulk-plus", ...: the LAMMPS engine's run directory of that fork, ignored by the embedded engine).
///   embedded  a copy of the live nbody::System (save_state / restore_state: positions, velocities, spins, forces,
///             every contact's history), stepped by deform_system (embedded_fork);
///   LAMMPS    a run that reads the restart the compression wrote at the fork's sample (positions, velocities,
///             spins, the package's per-contact history; the forces through fix dustcake/resume) and deforms the
///             box by the same law (lammps::run_isotropic).
struct LiveFork {
  double edge = 0;  ///< mean box edge of the state [m]
  double dt = 0;    ///< the engine's time step [s]
  std::function<DeformRecord(const DeformPlan& plan, const std::string& tag)> deform;
};
/// The embedded fork: `fork()` returns a fresh copy of the live System each call, `vol` the grain volume.
LiveFork embedded_fork(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol);

// ----------------------------------------------------------------------------------- strength of the live state
/// Tension and shear forked from the live state of a running compression (IsotropicSetup::strength; docs/experiments.md
/// "Strength of the live state"). At each listed probe phi the running engine state -- positions, velocities,
/// spins, every contact's history, the box -- is copied (the compression itself goes on untouched) and
///   tension       axis stretched at strain_rate, the other two fixed (Tatsuuma et al. 2019's protocol),
///   shear         axis stretched, axis + 1 shrunk at the same rate (pure shear, volume-preserving to first order),
///   control       the same state stepped as long as the tension with the box held (stimulus off): what the sample
///                 does on its own, e.g. the relaxation of the compression's rate-dependent stress,
///   tension_half  the tension at half the rate (the rate check),
/// each to max_strain of the stretched axis: the stress of a live cake is not monotone (the box reversal's elastic
/// spike, a trough, a slow rise to the failure peak, the collapse), so a stop rule on the first fall would stop in the
/// trough. The peak is the largest S from min_strain on; it is passed (a strength, not a lower bound) when a later
/// sample fell below stress_fraction of it.
struct LiveStrengthSetup {
  std::vector<double> phi;      ///< at these probe phis (each one of IsotropicSetup::probe_phi); empty = off [1]
  double strain_rate = 0;       ///< engineering strain rate of the stretched axis [1/s]; 0 = 10x the compression's
  int axis = 2;                 ///< the stretched axis
  double max_strain = 0.3;      ///< stop at this strain of the stretched axis [1]
  double stress_fraction = 0.5; ///< the peak is passed when a later sample fell below this fraction of it [1]
  /// Each sample spans this strain of the stretched axis (steps per sample = smoothing_strain L0 / (edge speed dt),
  /// >= 1), so S, its peak and the stop rule are averages over it: the live stress fluctuates by about the
  /// compression pressure from one 200-step sample to the next (contact vibrations, contacts snapping in) [1].
  double smoothing_strain = 2e-3;
  /// The peak (and the stop rule) is sought from this strain on: when the box switches from shrinking to
  /// stretching the live state answers with a rate-dependent elastic spike (silica, 100 grains, phi 0.3 at 10x the
  /// compression rate: 1.2-1.4 kPa in the first 2e-3, half that at half the rate) that has decayed by 0.02 [1].
  double min_strain = 0.02;
  bool shear = true;            ///< run the pure shear
  bool control = true;          ///< run the zero-strain control
  bool rate_check = true;       ///< run the tension (and, with shear, the shear) again at half the rate
  /// The pure shear and its half-rate twin stop at this strain of the stretched axis; 0 = max_strain [1]
  /// (campaign revision 9: 0.15, past the flow window, while the tension runs to 0.45).
  double shear_max_strain = 0;
  /// The shear's flow stress Y_flow (flow_stress): the mean S over this window of the stretched axis' strain
  /// (campaign revision 9: 0.08-0.12, "Y_0.1"); flow_hi <= 0: not computed [1].
  double flow_lo = 0.08, flow_hi = 0.12;
  double shear_limit() const { return shear_max_strain > 0 ? shear_max_strain : max_strain; }
  void validate() const;
};

/// The flow stress of a strength curve: the mean of S over the samples whose |strain| lies in [lo, hi] (each
/// sample's S and its strain at the sample's end), the curve's plateau where it flows rather than fails (pure
/// shear compacts the cake along the shrinking axis; docs/validation.md "Rate and size convergence of silica's
/// strength forks": its peak rule never passes, Y_0.1 converges in rate). `reached`: the curve went to |strain| >=
/// hi with a sample in the window; otherwise no value (value 0): a curve stopped inside the window gives no flow
/// stress, not a bound.
struct FlowStress {
  double value = 0;          ///< mean S over the window [Pa]; 0 when not reached
  bool reached = false;
  double end_strain = 0;     ///< the largest |strain| of the curve [1]
  std::size_t first = 0, last = 0;  ///< the window's first and last sample index (valid when reached)
  int samples = 0;           ///< samples in the window
};
FlowStress flow_stress(const std::vector<double>& strain, const std::vector<double>& stress, double lo, double hi);
/// The same on a strength run's record (S = tensile_response, strain of its control axis).
FlowStress flow_stress(const StrengthResult& r, double lo, double hi);

/// The zero-strain control of a tension run: S of the fork stepped with the box held, against the tension's S, over
/// the window where the peak is sought (from the first sample at the tension's min_strain to its peak sample).
struct StrengthControl {
  double start = 0;    ///< S of the control at the window's first sample [Pa]
  double change = 0;   ///< S(control) at the sample of the tension's peak minus start [Pa]
  double peak = 0;     ///< the largest S of the control over the whole run, its first samples included [Pa]
  double signal = 0;   ///< the tension's rise over the window: its peak minus its S at the window's first sample [Pa]
  /// |change| / signal: what of the measured rise the sample would have done without the stretch [1].
  double ratio() const { return signal > 0 ? std::abs(change) / signal : 1e300; }
  DeformRecord record;
};

struct LiveStrengthResult {
  bool run = false;               ///< the forks ran at this probe
  double strain_rate = 0;         ///< as run [1/s]
  /// shear / tension_half / shear_half: record empty when not run
  StrengthResult tension, shear, tension_half, shear_half;
  StrengthControl control;        ///< of the tension; record empty when not run
  /// The same held fork read with the shear's weights, (sigma_xx - sigma_zz)/2, over the shear's window (the shear
  /// runs as many steps in samples as long as the tension: the same rate and strain limit); record empty.
  StrengthControl shear_control;
  /// |T(half rate) / T - 1|, |Y(half rate) / Y - 1| (rate_check) [1]; -1 not run.
  double rate_change = -1, shear_rate_change = -1;
  /// The shear's flow stress over [flow_lo, flow_hi] (LiveStrengthSetup), of the shear and its half-rate twin, and
  /// the held control read with the shear's weights over the same samples (flow_control: change = the control's
  /// mean S over the window minus its S at the first sample from min_strain on; signal = Y_flow minus the shear's S
  /// there); not run: reached false, record empty.
  FlowStress shear_flow, shear_half_flow;
  StrengthControl flow_control;
  /// Whether a run's peak was passed: S fell below stress_fraction of its peak after the peak (live_strength sets
  /// StrengthResult::peak_passed so).
  static bool passed(const StrengthResult& r) { return r.peak_passed; }
};

/// The forks from a live state (`fork`: either engine), phi / pressure / coordination the start state for the records.
LiveStrengthResult live_strength(const LiveFork& fork, const LiveStrengthSetup& s, double compression_rate,
                                 const nbody::ModelConfig& model, double dt_fraction, double phi, double pressure,
                                 double coordination);
/// The same on the embedded engine: `fork()` returns a fresh copy of the live System each call, `vol` the grain volume.
LiveStrengthResult live_strength(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol,
                                 const LiveStrengthSetup& s, double compression_rate, const nbody::ModelConfig& model,
                                 double dt_fraction, double phi, double pressure, double coordination);
/// The control's numbers from its record and the tension it controls.
StrengthControl finish_control(const StrengthResult& tension, DeformRecord control);
/// The control of a flow stress (LiveStrengthResult::flow_control) from the held record and the shear; the record
/// is not kept.
StrengthControl finish_flow_control(const StrengthResult& shear, const FlowStress& flow, const DeformRecord& control);

// ----------------------------------------------------------------------------------- moduli of the live state
/// Bulk and shear modulus forked from the live state of a running compression (IsotropicSetup::moduli;
/// docs/experiments.md "Moduli of the live state"). At each listed probe phi the running engine state is copied
/// (as for the strength forks) and from the copies
///   bulk +/-      the box expanded / compressed isotropically by `amplitude` of linear strain at strain_rate,
///   shear +/-     pure shear (axis stretched, axis + 1 shrunk; and the reverse) by `amplitude` at strain_rate,
///   control       the same state stepped as long with the box held (stimulus off: the live stress relaxes once
///                 the box stops shrinking -- the drift),
///   half          all four again with amplitude and rate both halved (the same duration: a linear response gives
///                 the same modulus; the control serves both),
/// each sample's response taken relative to the control's at the same time (the drift subtracted sample by sample):
///   K = d(S_bulk - S_control) / d(3 ln(1 + e))  (S = -P: K = -dP/dlnV),  G = d(S_shear - S_control) / de / 2,
/// least squares of the antisymmetric part (S+ - S-)/2 against (e+ - e-)/2 sample by sample (the control cancels
/// there exactly); one-sided slopes of + alone and - alone, the control subtracted, beside it (bulk +:
/// unloading, the elastic branch; bulk -: continued loading, which restructures). The duration amplitude / rate
/// decides which modulus is measured: a short probe gives the unrelaxed (contact-network, affine) modulus, a long one
/// lets the network relax non-affinely (docs/tables.md "Which modulus").
/// With hold_time > 0 (ramp and hold; EngineFeatures::ramp_hold) every probe run holds its box for hold_time after
/// the ramp (the control as long as the longest run), and the modulus is read on the held plateau instead of the
/// ramp's slope: over the second half of the hold's samples (at least 2), the mean of the antisymmetric response
/// over the mean of the antisymmetric strain measure (K: 3 ln(1 + e), G: e, / 2), sigma the standard error of that
/// ratio over those samples; `plus` and `minus` the same of each side against the control
/// (docs/validation.md "Stress relaxation": at 1e-4 the held plateau passes the halving where the ramp's slope at
/// 5e-4 does not).
struct LiveModulusSetup {
  std::vector<double> phi;      ///< at these probe phis (each one of IsotropicSetup::probe_phi); empty = off [1]
  double amplitude = 1e-4;      ///< linear strain of each probe [1]
  double strain_rate = 0;       ///< engineering strain rate [1/s]; 0 = the compression's current strain rate
  long samples = 20;            ///< samples over each probe (>= 2)
  int axis = 2;                 ///< the stretched axis of the shear
  bool convergence = true;      ///< run the halved set (amplitude and rate both halved)
  double hold_time = 0;         ///< > 0: ramp and hold, the box held this long after the ramp (to the nearest sample, >= 4) [s]
  /// The solid's bulk and shear modulus (the physics bound: no porous modulus above them); 0 = not checked [Pa].
  double solid_bulk = 0, solid_shear = 0;
  void validate() const;
};

/// One modulus from a +/- pair and the control.
struct LiveModulusPair {
  /// From the antisymmetric part of the +/- pair [Pa], its regression 1-sigma [Pa]; both 0 when a run of the pair
  /// or the control stopped after one sample (no contacts left): not measured.
  double modulus = 0, sigma = 0;
  double plus = 0, minus = 0;     ///< the one-sided slopes of + alone and - alone, the control subtracted [Pa]
  double plus_sigma = 0;          ///< the regression 1-sigma of `plus` [Pa]
  double response = 0;            ///< (S(+) - S(-)) / 2 at the last sample [Pa]
  /// (S(+) + S(-)) / 2 - S(control) at the last sample: what is not odd in the strain (loading and unloading
  /// differ, non-linearity) [Pa].
  double asymmetry = 0;
  double drift = 0;               ///< the control's change of S over the probe (the sample on its own) [Pa]
  bool above_solid = false;       ///< modulus above the solid's (LiveModulusSetup::solid_*): not a porous modulus
  DeformPlan plan;                ///< the + plan as run
  DeformRecord plus_record, minus_record;
  /// |drift| / |response|: how large the sample's own change is against the stimulus' [1] (1e300 no response).
  double drift_ratio() const { return response != 0 ? std::abs(drift) / std::abs(response) : 1e300; }
};

struct LiveModulusResult {
  bool run = false;               ///< the forks ran at this probe
  double amplitude = 0, strain_rate = 0, duration = 0;  ///< as run [1], [1/s], [s] (duration: the ramp's)
  double hold_time = 0;           ///< the hold as run (a whole number of samples) [s]; 0 = no hold
  LiveModulusPair bulk, shear, bulk_half, shear_half;   ///< halved: record empty when not run
  /// |half / full - 1| of the +/- moduli and of the bulk's unloading (+) side [1]; -1 not run.
  double bulk_change = -1, shear_change = -1, unloading_change = -1;
  DeformRecord control;           ///< the held fork (record empty in a restored checkpoint)
  long steps = 0;                 ///< all forks together
  /// The checks of one modulus: the halved set within `tolerance` (0.1 by default), not above the solid's.
  static bool converged(double change, double tolerance = 0.1) { return change >= 0 && change < tolerance; }
};

/// The forks from a live state (`fork`: either engine), phi / pressure / coordination the start state for the records.
LiveModulusResult live_moduli(const LiveFork& fork, const LiveModulusSetup& s, double compression_rate,
                              const nbody::ModelConfig& model, double dt_fraction, double phi, double pressure,
                              double coordination);
/// The same on the embedded engine (`fork()` a fresh copy of the live System each call, `vol` the grain volume).
LiveModulusResult live_moduli(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol,
                              const LiveModulusSetup& s, double compression_rate, const nbody::ModelConfig& model,
                              double dt_fraction, double phi, double pressure, double coordination);
/// The modulus of a +/- pair against its control (records of the + plan, the - plan and the held control, the
/// same steps per sample) [Pa]: the least-squares slope over all samples, or (plan.hold_steps > 0) the held
/// plateau (LiveModulusSetup).
LiveModulusPair finish_live_modulus(DeformMode mode, const DeformPlan& plus_plan, DeformRecord plus, DeformRecord minus,
                                    const DeformRecord& control, double solid);

// ----------------------------------------------------------------------------------- elastic moduli
/// Bulk and shear modulus of a periodic snapshot from small-amplitude strain probes (docs/experiments.md "Moduli"),
/// each a +/- pair from the same start state: the box is deformed by +e and by -e at the same rate, and the
/// response is the antisymmetric part R = (S(+) - S(-)) / 2 against the antisymmetric strain; the symmetric part
/// (S(+) + S(-)) / 2 - S(start) is what the sample does without the stimulus to first order (its relaxation
/// after the box stopped shrinking, reported as `drift`), and cancels from R. Least squares over all samples:
///   isotropic:   K = dR / d(3 ln(1 + e))     (R = -P: the bulk modulus -dP/dlnV)
///   pure shear:  G = dR / de / 2            (+axis / -(axis+1): R = (sigma_xx - sigma_zz)/2 = 2 G e)
///   uniaxial:    M = dR / de                 (R = -sigma_zz = (K + 4G/3) e: the P-wave modulus; optional)
/// The probe lasts amplitude / strain_rate; with `convergence` it is repeated with amplitude and rate both halved
/// (the same duration: a linear response gives the same modulus) and the relative change is reported.
struct ModulusSetup {
  double amplitude = 5e-4;      ///< linear strain of each probe [1]
  double strain_rate = 1e3;     ///< engineering strain rate [1/s] (edge speed = rate x mean edge)
  long samples = 20;            ///< samples over the probe (steps per sample = steps / samples, >= 1)
  bool convergence = true;      ///< repeat with amplitude and rate halved
  bool uniaxial = false;        ///< also the P-wave (constrained) modulus M from a uniaxial +/- pair
  int axis = 2;                 ///< the stretched axis of shear and uniaxial probes
  nbody::ModelConfig model;     ///< default: the `default` preset
  double dt_fraction = 1.0 / 50.0;
  ModulusSetup();
};

/// One +/- pair.
struct ModulusPair {
  double modulus = 0, sigma = 0;  ///< [Pa], regression 1-sigma [Pa]
  double drift = 0;               ///< change of the symmetric part over the probe (the sample on its own) [Pa]
  double response = 0;            ///< antisymmetric part at the end [Pa]
  DeformRecord plus, minus;
};

struct ModulusResult {
  double amplitude = 0, strain_rate = 0, duration = 0;  ///< as run [1], [1/s], [s]
  double filling_factor = 0, pressure = 0;              ///< start state [1], [Pa]
  ModulusPair bulk, shear, uniaxial;                    ///< K, G, (M when asked)
  ModulusPair bulk_half, shear_half;                    ///< amplitude and rate halved (when asked)
  double bulk_change = 0, shear_change = 0;             ///< |half / full - 1| [1]
  bool converged = false;                               ///< both changes < 10 % (convergence asked)
  long steps = 0;                                       ///< all runs together
};

/// The plan of one probe of a +/- pair: mode isotropic / pure_shear / uniaxial, sign +1 or -1.
DeformPlan modulus_plan(const ModulusSetup& s, DeformMode mode, double sign, double amplitude, double rate, double L0,
                        double dt);
/// The modulus of a +/- pair (records of modulus_plan(+1) and (-1)).
ModulusPair finish_modulus_pair(DeformMode mode, const DeformPlan& plus_plan, DeformRecord plus, DeformRecord minus);
/// The measurement on `engine`.
ModulusResult moduli(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const ModulusSetup& s,
                     const std::string& run);

/// The time step the engines use for the grains of `agg` under `model` (nbody::System's rule over every pair of
/// its (material, radius) classes; `materials` = the aggregate's, resolved by name when empty; `flat_walls`: the
/// material index of each flat wall of the run, whose sphere-flat pairs the rule covers too) [s].
double engine_timestep(const aggregate::Aggregate& agg, const nbody::ModelConfig& model, double dt_fraction,
                       const std::vector<Material>& materials = {}, const std::vector<int>& flat_walls = {});

}  // namespace dustcake::experiments
