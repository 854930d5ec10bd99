#pragma once
// The engine seam (docs/ARCHITECTURE.md "Engines"). Every experiment is written once in this folder as
//   plan   (validate the set-up, build the grains and the protocol: plan_chain, plan_wave, plan_walls, ...)
//   run    (an Engine integrates it and returns the raw record: what the protocol observes, every step or sample)
//   finish (the analysis: arrival times, energies, stop rules, fits: finish_chain, finish_wave, ...)
// and an Engine is one of two implementations: EmbeddedEngine (experiments/embedded.hpp: dustcake's N-body engine,
// nbody::System) and lammps::LammpsEngine (lib/dustcake/lammps/engine.hpp: decks, `lmp`, parsers). The commands
// and the table build receive an Engine and never branch on which one it is; a LAMMPS run made elsewhere goes
// through the same finish step (LammpsEngine's parse-only mode).
//
// `run` arguments name one run of an experiment ("v003", "vcrit000", "run2"; "" for a command's only run):
// the LAMMPS engine keeps each run's deck and output in <root>/<run>, the embedded engine ignores them.
// Engines are used from several threads at once by the table build (distinct runs): implementations keep no
// state between calls beyond their options.
#include <functional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/collide.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/drive.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::experiments {

/// What an engine can do beyond the protocols every engine runs.
struct EngineFeatures {
  bool flat_walls = true;         ///< true flat walls (collide --target flat, compress --walls flat)
  bool oblique_impacts = true;    ///< --impact-parameter, --angle
  bool unresolved_events = true;  ///< contact events not resolved inside the step (--no-event-resolution)
  bool checkpoints = true;        ///< checkpoint / resume / stop-after of the long runs
  bool probes = true;             ///< expansion probes on the running periodic compression (--probe-phi)
  bool snapshots = true;          ///< aggregate snapshots of a running compression (--snapshot)
  bool energy_balance = true;     ///< energy bookkeeping (collide energy_balance_error, the vibrate balance)
  bool resolved_events = true;    ///< contact formation and rupture resolved inside the step (else at the steps)
  bool two_grain_drive = true;    ///< drive(): two grains along prescribed paths (the checks of `validate`)
  bool paired_control = true;     ///< a push stepped in lockstep with its zero-push copy (WaveSetup::paired_control)
  bool ramp_hold = true;          ///< deformations that hold the box after their ramp (DeformPlan::hold_steps)
};

/// What an engine runs for a requested contact model.
struct ModelUse {
  nbody::ModelConfig requested;
  /// The sub-models the engine integrates (embedded: the requested ones; LAMMPS: their lammps-2021 forms).
  nbody::ModelConfig runs;
  /// Sub-models replaced by the engine's own form, one line each ("--normal jkr: <what differs>: jkr/lammps-2021").
  std::vector<std::string> substituted;
  /// Kinds whose requested sub-model the engine has no form for, and why.
  struct Refusal {
    nbody::Kind kind;
    std::string why;
  };
  std::vector<Refusal> refused;
};

/// Observers of a periodic-box compression (each may be empty).
struct BoxHooks {
  std::function<void(const IsotropicSample&)> on_sample;      ///< after each sample
  std::function<void(const IsotropicSnapshot&)> on_snapshot;  ///< when a snapshot is taken
  std::function<void(const ProbeResult&)> on_probe;           ///< when a probe has finished
};

/// One frame of a deformation run: the grains at a sample boundary (DeformHooks).
struct DeformFrame {
  /// Periodic in x, y, z with the box of that step, positions, radii and materials of the snapshot; contacts:
  /// the grain-grain contacts of that step (embedded: the engine's contacts with their pointers and twist, as
  /// a `compress --periodic --snapshot` file; LAMMPS: the overlapping pairs, compute contact/atom's count,
  /// without contact state). Provenance: snapshot_filling_factor, deform_strain, deform_step.
  aggregate::Aggregate grains;
  long sample = 0;       ///< samples done when it was taken (0: the start state)
  long step = 0;         ///< engine steps done
  double time = 0;       ///< [s] since the start of the deformation
  bool final = false;    ///< the state the run ended in (at its stop rule)
};

/// Observers of a deformation (Engine::deform with hooks). With on_frame set, the engine gives the start state,
/// the state after every `frame_every`-th sample and the final state (one frame when the last sample is also a
/// multiple of frame_every; final = true). The record is the same as without hooks.
struct DeformHooks {
  std::function<void(const DeformFrame&)> on_frame;
  long frame_every = 0;  ///< samples between frames (0: the start and the final state only; >= 0)
  bool empty() const { return !on_frame; }
  /// Whether the state after `sample` samples is a frame (the rule of both engines).
  bool due(long sample, bool final) const;
};

/// A wall compression as run: what the curve files record, the samples, the snapshots.
struct WallRun {
  CompressRunInfo info;
  std::vector<CompressSample> samples;
  std::vector<CompressSnapshot> snapshots;
  bool complete = false;  ///< false: stopped by RunControl::stop_after_steps (a checkpoint holds the rest)
};

/// A periodic-box compression as run.
struct BoxRun {
  IsotropicSetup setup;   ///< as run (from the checkpoint when resumed)
  IsotropicResult result;
  bool complete = false;
};

class Engine {
 public:
  virtual ~Engine() = default;
  /// "embedded" | "lammps" (the --engine keyword, the JSON key "engine").
  virtual std::string name() const = 0;
  virtual EngineFeatures features() const = 0;
  /// What of `requested` the engine runs (substitutions and refusals; no throw).
  virtual ModelUse use_model(const nbody::ModelConfig& requested) const = 0;

  /// Refuse, before any work (reading files, running), what of a set-up the engine cannot run (InputError naming
  /// the option and why); the runs below check the same. Default: everything is accepted.
  virtual void check(const CollideSetup&) const {}
  virtual void check(const CompressSetup&) const {}
  virtual void check(const IsotropicSetup&) const {}

  /// One impact (validated CollideSetup, speed v) -> verdict, restitution, contact time.
  virtual CollisionResult collide(const CollideSetup& s, double v, const std::string& run) = 0;
  /// Grains released from rest; the recorded grain every step (wave chain).
  virtual ReleaseRecord release(const ReleasePlan& p, const std::string& run) = 0;
  /// The vibrating pair every step (vibrate).
  virtual PairRecord vibrate(const VibratePlan& p, const std::string& run) = 0;
  /// A layer pushed by a constant force; the response time of every watched grain in plan.result.grains
  /// (time < 0: none), dt, steps and simulated time filled in (wave AGGREGATE).
  virtual WaveResult push(const aggregate::Aggregate& agg, const WavePlan& plan, const WaveSetup& s,
                          const std::string& run) = 0;
  /// Compression between walls (compress); the snapshot hook writes each snapshot as it is taken.
  virtual WallRun compress_walls(const aggregate::Aggregate& cake, const CompressSetup& s, const RunControl& rc,
                                 const std::function<void(const CompressSnapshot&)>& on_snapshot,
                                 const std::string& run) = 0;
  /// Isotropic compression in a shrinking periodic box (compress --periodic, the table build).
  virtual BoxRun compress_box(const aggregate::Aggregate& agg, const IsotropicSetup& s, const RunControl& rc,
                              const BoxHooks& hooks, const std::string& run) = 0;
  /// A diagonal deformation of a periodic snapshot at constant rate (expansion probe, uniaxial tension, pure
  /// shear): the samples until the plan's stop rule.
  virtual DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const DeformPlan& plan,
                              const std::string& run) = 0;
  /// The same run, with frames of the grains (DeformHooks). Default: without hooks the run above; with them an
  /// InputError (before any work) saying that this engine gives no frames.
  virtual DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const DeformPlan& plan,
                              const DeformHooks& hooks, const std::string& run);
  /// Two grains driven along a prescribed path or by a constant force (experiments/drive.hpp; the contact-law
  /// checks of `dustcake validate`). Default: refused (dustcake::Error saying which engine lacks the protocol).
  virtual DriveRecord drive(const DrivePlan& plan, const std::string& run);
};

/// The model to run on `engine` for a request: a sub-model the engine has no form for is refused (InputError
/// naming its option, e.g. "--asperity = pd08") when its kind is in `explicit_kinds` (asked for on the command
/// line, or by --model), and otherwise switched off ("none") where the engine runs "none" for that kind; each such
/// drop is described in `dropped`. Throws for any other refusal.
struct ModelChoice {
  nbody::ModelConfig config;         ///< what to put in the set-up
  ModelUse use;                      ///< the engine's view of `config`
  std::vector<std::string> dropped;  ///< "--asperity pd08 (the command's default): not in LAMMPS, dropped"
  /// The JSON list "not_mapped": dropped, then substituted.
  std::vector<std::string> not_mapped() const;
};
ModelChoice choose_model(const Engine& engine, const nbody::ModelConfig& requested,
                         const std::vector<nbody::Kind>& explicit_kinds);

/// Refuses the RunControl options an engine cannot honour (checkpoints), naming the option; `resume_path` the
/// checkpoint a run would resume from, refused before it is read.
void require_run_control(const Engine& engine, const RunControl& rc, const std::string& resume_path = "");

}  // namespace dustcake::experiments
