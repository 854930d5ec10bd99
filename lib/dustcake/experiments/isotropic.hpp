#pragma once
// Isotropic compression in a periodic box whose edges shrink slowly (the method of the later literature for
// large aggregates, e.g. Seizinger et al. 2012 / Kataoka et al. 2013; docs/experiments.md "Isotropic
// compression"). The aggregate sits in a periodic box (its own box if periodic in x, y and z, otherwise its
// bounding box plus a margin; in the directions where it is periodic, e.g. x and y of a laterally periodic RBD
// cake, its own box edges are kept and only the open directions get bounding box + margin); every step the box
// shrinks affinely about its centre so that its mean edge decreases by edge_speed dt, with an affine remap of
// the positions (System::scale_periodic_box). Pressure from the virial (System::virial_pressure):
// P = (1/3V) [sum m v^2 + sum r_ij . F_ij]; filling factor phi = sum (4/3) pi r^3 / V (overlap lenses are
// counted twice, an error ~ 3 delta0/(2 r0) phi_coordination ~ 1e-3). SI units.
//
// Probes (docs/experiments.md "Expansion probes"): when the compression first reaches a filling factor in
// `probe_phi`, a copy of the engine state is expanded isotropically (the box edge grows at the probe speed) and
// its virial pressure recorded; the compression itself continues from the unexpanded state (bitwise as without
// probes). From the expansion curve P(e), e = L/L0 - 1 the linear strain:
//   unloading bulk modulus  K = -dP/d ln V,  ln V/V0 = 3 ln(1 + e), least squares over e <= modulus_strain;
//   tensile strength        T = max over the expansion of (-P) averaged over a strain window smoothing_strain
//                           (0 if it never went negative).
// Resumable: IsotropicRun can be checkpointed and resumed bitwise (Checkpoint kind "compress-periodic").
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/nbody/periodic.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::nbody {
class System;
}

namespace dustcake::experiments {

class Engine;
struct DeformHooks;

struct ProbeSetup {
  double edge_speed = 0;        ///< expansion speed of the mean edge [m/s]; 0 = the compression's edge_speed
  double max_strain = 0.08;     ///< stop the expansion after this linear strain (edge growth / edge) [1]
  double modulus_strain = 2e-3; ///< the unloading bulk modulus is fitted over the first this much linear strain [1]
  /// Steps per expansion sample; 0 = automatic: min(sample_steps, steps over modulus_strain / 20), >= 1.
  long sample_steps = 0;
  /// The tensile strength is the maximum of -P averaged over this strain window (centred, whole windows only);
  /// 0 = the raw samples [1]. Removes the ringing when the box reverses and the contact vibrations.
  double smoothing_strain = 2e-3;
};

struct IsotropicSetup {
  double edge_speed = 0.05;        ///< the mean box edge shrinks at this rate [m/s]
  double margin = 0;               ///< open aggregates: box = bounding box (centres +- r) + margin; 0 = 2 r0 [m]
  double max_filling_factor = 0.5; ///< stop when phi reaches this [1]
  double max_pressure = 1e6;       ///< stop when the (sample-mean) virial pressure reaches this [Pa]
  double max_time = 0;             ///< stop after this simulated time; 0 = no limit [s]
  long sample_steps = 200;         ///< steps per sample (the pressure is averaged over them)
  nbody::ModelConfig model;        ///< default: the `default` preset, the paper's model
  double dt_fraction = 1.0 / 50.0;
  void validate() const;
  /// Expansion probes when phi first reaches each of these (sorted on use; each in (initial phi, max phi)) [1].
  std::vector<double> probe_phi;
  ProbeSetup probe;
  /// Periodic snapshots (as ProbeResult::snapshot) when phi first reaches each of these (same range) [1].
  std::vector<double> snapshot_phi;
  /// Tension, shear, their zero-strain control and the half-rate tension forked from the live state at the probes
  /// listed in strength.phi (each one of probe_phi; experiments/deform.hpp); ProbeResult::strength.
  LiveStrengthSetup strength;
  /// Bulk and shear modulus from +/- small-amplitude probes and a zero-strain control forked from the live state at
  /// the probes listed in moduli.phi (each one of probe_phi; experiments/deform.hpp); ProbeResult::moduli.
  LiveModulusSetup moduli;
  IsotropicSetup();
};

struct IsotropicSample {
  double time = 0, edge = 0, volume = 0;  ///< [s], mean edge [m], [m^3]
  double filling_factor = 0;              ///< [1]
  double pressure = 0;                    ///< virial, mean over the sample's steps [Pa]
  double coordination = 0;                ///< 2 contacts / N
  double strain = 0;                      ///< probes: mean linear strain L/L0 - 1 over the sample's steps [1]
  // Deformation runs (deform.hpp) only; not kept in checkpoints (zero in restored probe curves):
  Eigen::Vector3d lengths = Eigen::Vector3d::Zero();      ///< box edges at the sample's last step [m]
  Eigen::Vector3d axis_strain = Eigen::Vector3d::Zero();  ///< L_k/L_k0 - 1, mean over the sample's steps [1]
  Eigen::Vector3d stress = Eigen::Vector3d::Zero();       ///< diagonal virial stress, sample mean [Pa]
};

/// The stopping rules of the compression after a sample, in this order (both engines): phi >= max_filling_factor,
/// sample pressure >= max_pressure, time >= max_time (> 0), mean edge < 8 r0 (r0 the mean grain radius);
/// "" = go on.
std::string isotropic_stop(const IsotropicSetup& s, const IsotropicSample& x, double r0);

struct ProbeResult {
  double filling_factor = 0;    ///< phi where the probe started [1]
  double pressure = 0;          ///< compression pressure there (sample mean) [Pa]
  double bulk_modulus = 0;      ///< unloading K = -dP/d ln V over the first modulus_strain (least squares) [Pa]
  double bulk_modulus_sigma = 0;///< its 1-sigma from the regression [Pa]
  double tensile_strength = 0;  ///< max over the expansion of -P (positive magnitude; 0 if P never went negative),
                                ///< P averaged over ProbeSetup::smoothing_strain [Pa]
  double tensile_strain = 0;    ///< linear strain at that maximum [1]
  double coordination = 0;      ///< at the start
  std::vector<IsotropicSample> curve;  ///< the expansion samples
  aggregate::Aggregate snapshot;       ///< the compressed state at the probe start: periodic x,y,z with its box,
                                       ///< contacts and their Wada pointers (so it can be read back and resumed)
  // added
  double edge_speed = 0;        ///< expansion speed used [m/s]
  long sample_steps = 0;        ///< steps per expansion sample used
  int modulus_samples = 0;      ///< samples in the modulus fit
  long steps = 0;               ///< expansion steps
  std::string stop_reason;
  /// The forks of IsotropicSetup::strength at this probe (run = false: none). A checkpoint keeps their peaks,
  /// strains, pass flags and control figures, not their records.
  LiveStrengthResult strength;
  /// The modulus forks of IsotropicSetup::moduli at this probe (run = false: none). A checkpoint keeps their figures,
  /// not their records.
  LiveModulusResult moduli;
};

/// A periodic snapshot of the compression (setup.snapshot_phi).
struct IsotropicSnapshot {
  double filling_factor = 0, pressure = 0;  ///< [1], sample-mean virial pressure [Pa]
  aggregate::Aggregate cake;                ///< periodic x,y,z with the box, contacts and Wada pointers
};

struct IsotropicResult {
  std::vector<IsotropicSample> samples;
  long steps = 0;
  double dt = 0;
  std::string stop_reason;
  std::size_t grains = 0;
  std::vector<ProbeResult> probes;
  std::vector<IsotropicSnapshot> snapshots;
  double initial_filling_factor = 0;  ///< [1]
  std::string note;                   ///< what the engine measures differently (the CSV comment); "" = nothing
};

/// Called after each sample is taken (e.g. to append it to a live log); may be empty.
using IsotropicObserver = std::function<void(const IsotropicSample&)>;

/// The compression as a resumable object: construct (from an aggregate or a checkpoint), advance(), read.
class IsotropicRun {
 public:
  IsotropicRun(const aggregate::Aggregate& agg, const IsotropicSetup& s);
  explicit IsotropicRun(const Checkpoint& c);
  ~IsotropicRun();
  IsotropicRun(const IsotropicRun&) = delete;
  IsotropicRun& operator=(const IsotropicRun&) = delete;

  /// Steps until done() or `max_steps` more steps (<= 0: until done).
  void advance(long max_steps = 0);
  bool done() const { return m_done; }
  double progress() const;  ///< [0, 1]
  Checkpoint checkpoint() const;
  const IsotropicSetup& setup() const { return m_setup; }
  const IsotropicResult& result() const { return m_res; }
  const nbody::System& system() const { return *m_sys; }
  /// The current state as a periodic aggregate (as ProbeResult::snapshot).
  aggregate::Aggregate cake() const;

  IsotropicObserver on_sample;                                   ///< after each sample
  std::function<void(const IsotropicSnapshot&)> on_snapshot;     ///< when a snapshot is taken
  std::function<void(const ProbeResult&)> on_probe;              ///< when a probe has finished

 private:
  void take_sample();
  void do_probe(double target_phi, double phi, double pressure, double coordination);

  IsotropicSetup m_setup;
  aggregate::Aggregate m_grains;  ///< what the System is built from (positions, radii, materials; no contacts)
  std::vector<std::pair<std::string, std::string>> m_provenance;
  std::unique_ptr<nbody::System> m_sys;
  double m_vol = 0, m_r0 = 0;
  double m_sumP = 0;
  long m_nP = 0;
  std::size_t m_next_probe = 0, m_next_snapshot = 0;
  bool m_done = false;
  IsotropicResult m_res;
};

/// The periodic box the compression starts from: in the aggregate's periodic directions its own box, in the open
/// ones its bounding box (centres +- r) plus `margin` (0 = 2 r0, r0 the mean radius) on each side.
nbody::PeriodicBox isotropic_initial_box(const aggregate::Aggregate& agg, double margin = 0);

IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const IsotropicSetup& s, bool progress = true,
                              const IsotropicObserver& observer = {});

/// Runs to the end (or rc.stop_after_steps), checkpointing as asked (and at the end when stopped early).
void run(IsotropicRun& r, const RunControl& rc);
/// Whether a checkpoint is one of IsotropicRun (else of Compression).
bool is_periodic_checkpoint(const Checkpoint& c);

/// The expansion probe and the forks at the probe `target_phi` (one of s.probe_phi) from a live state (`fork`: either
/// engine, experiments/deform.hpp LiveFork): the expansion (probe_plan, finish_probe), and where s.strength.phi /
/// s.moduli.phi list target_phi, live_strength and live_moduli; phi / pressure / coordination the compression's
/// sample there. ProbeResult::snapshot is left empty (the engine's to fill).
ProbeResult fork_probe(const LiveFork& fork, const IsotropicSetup& s, double target_phi, double phi, double pressure,
                       double coordination);

/// The expansion of a probe as a deformation plan, for a box of mean edge L0 and time step dt: isotropic at
/// probe.edge_speed (0: default_speed), sample_steps automatic (0) = min(default_sample_steps, steps over
/// modulus_strain / 20), >= 1; InputError when the modulus window would hold fewer than 3 samples.
DeformPlan probe_plan(const ProbeSetup& probe, double L0, double dt, long default_sample_steps, double default_speed,
                      const nbody::ModelConfig& model, double dt_fraction);
/// The probe's analysis of an expansion record (the unloading modulus, the tensile strength; docs above).
ProbeResult finish_probe(const ProbeSetup& probe, const DeformPlan& plan, const DeformRecord& rec);
/// Throws InputError unless `snap` is periodic in x, y and z.
void require_periodic_snapshot(const aggregate::Aggregate& snap);
/// The stand-alone probe (`dustcake tensile`) on `engine`.
ProbeResult probe(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const ProbeSetup& probe,
                  const IsotropicSetup& s, const std::string& run);
/// The same, with frames of the grains (engine.hpp DeformHooks: `tensile --snapshot/--trajectory`).
ProbeResult probe(Engine& engine, const aggregate::Aggregate& periodic_snapshot, const ProbeSetup& probe,
                  const IsotropicSetup& s, const DeformHooks& hooks, const std::string& run);

/// One expansion probe on a periodic snapshot (x, y, z periodic with its box: ProbeResult::snapshot, a
/// `compress --periodic --snapshot` file or a periodic lattice): the stand-alone pull-apart experiment
/// (`dustcake tensile`). The grains start at rest with the snapshot's contacts and pointers (velocities and
/// tangential spring history are not in an aggregate file, so it differs from the in-run probe at the same phi
/// by the relaxation of those); `pressure` is the virial pressure of that state. Uses s.model, s.dt_fraction,
/// s.sample_steps and, when probe.edge_speed is 0, s.edge_speed.
ProbeResult run_probe(const aggregate::Aggregate& periodic_snapshot, const ProbeSetup& probe,
                      const IsotropicSetup& s = IsotropicSetup());

/// The grains of a periodic system as a periodic aggregate (box, periodic flags, contacts with their Wada
/// pointers and twisting angles; provenance of `base` plus snapshot_filling_factor, snapshot_pressure_Pa).
aggregate::Aggregate periodic_snapshot(const nbody::System& sys, const aggregate::Aggregate& base, double phi,
                                       double pressure);

/// Least-squares line y = a + b x: slope b and its 1-sigma standard error (residual variance / (n - 2) over
/// S_xx; 0 for n = 2). Needs n >= 2 distinct x.
struct LineFit {
  double intercept = 0, slope = 0, slope_sigma = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace dustcake::experiments
