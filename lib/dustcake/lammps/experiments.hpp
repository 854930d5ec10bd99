#pragma once
// The experiments' runs on LAMMPS (the LammpsEngine's methods, lammps/engine.hpp; docs/lammps.md "Experiments on
// LAMMPS"). Each function takes the experiment's plan (experiments/*.hpp), writes a deck into `dir` (kept), runs it
// with lammps::run_lammps (`lmp`, or `mpirun -np N lmp`; with RunOptions::parse_only it only checks the deck in
// `dir` and reads the output of a run made elsewhere) and parses the output into the SAME record the embedded
// engine returns, so the experiment's own finish step analyses both:
//   run_collision   one impact -> verdict, restitution, contact time; on pair_style dustcake the embedded
//                   protocol step for step (sphere with an impact parameter, flat wall at an angle, wall grain);
//                   on stock pair_style granular head-on only (sphere, wall-grain; the flat wall is refused:
//                   fix wall/gran's JKR contacts never break in this LAMMPS, trap 11)
//   run_release     grains released from rest, the recorded grains every step (chain, vibrate)
//   run_push        the pushed layer of the wave experiment, force per grain, threshold and in-step
//                   interpolation of the response time; with the paired zero-push control (the pulse) the
//                   grains and their unpushed twins in one deck, laterally periodic slabs, the bins' stop rule
//   run_isotropic   the periodic-box compression: the same box, shrink law, sample interval, virial pressure
//   run_deform      a diagonal box deformation (probes, tension, shear): the same law, stress diagonal, stop rule
//   run_compress    the wall compression: the same walls, sampling rule and analysis
// The contact model is LAMMPS's pair_style granular as mapped by lammps::map_pair (the engine's
// `--model lammps-2021` emulates exactly that); map_model says what of the embedded model is not carried over.
#include <functional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/runner.hpp"

namespace dustcake::lammps {

/// An embedded-engine model configuration as LAMMPS options, and what of it LAMMPS does not do (from the LAMMPS
/// forms of the registry rows, nbody/registry.cpp).
struct ModelMapping {
  MappingOptions mapping;
  /// The engine sub-models LAMMPS runs instead (the lammps-2021 family).
  nbody::ModelConfig runs;
  /// Sub-models replaced by LAMMPS's own (e.g. "--normal jkr: LAMMPS ruptures at delta_p ...: jkr/lammps-2021");
  /// the run goes on with LAMMPS's form. For the JSON key "not_mapped".
  std::vector<std::string> substituted;
  /// Sub-models LAMMPS cannot do at all (sliding/rolling none, asperity pd08) as "--option value".
  std::vector<std::string> refused;
  std::vector<experiments::ModelUse::Refusal> refused_kinds;
};
ModelMapping map_model(const nbody::ModelConfig& cfg);

/// Deck options for a model: the mapping, dt fraction and the command line for the header. Throws InputError
/// naming the first refused sub-model when `strict`. With `package` the deck runs the model itself through
/// pair_style dustcake (DeckOptions::dustcake_style; nothing is refused or substituted).
DeckOptions deck_options(const nbody::ModelConfig& cfg, double dt_fraction, bool strict, const std::string& command_line = "",
                         bool package = false);

/// The pair_style dustcake arguments of a model: every sub-model keyword and option (lammps/DUSTCAKE/README.md).
std::string dustcake_style_args(const nbody::ModelConfig& cfg);

/// Whether a model runs on pair_style granular as it is (every sub-model of the lammps-2021 family, nothing
/// substituted or refused: map_model). Other models need the DUSTCAKE package (LammpsEngine).
bool maps_exactly(const nbody::ModelConfig& cfg);

/// What the runs below refuse (InputError naming the option and why): on stock pair_style granular (`package`
/// false) flat targets and walls (trap 11) and oblique impacts; unresolved events; snapshots of a running
/// compression; probes without the package; with the package a flat target of a material whose asperity_epsilon
/// or xi_crit is not its built-in's (fix wall/dustcake names the wall's material).
void check_collision(const experiments::CollideSetup& s, bool package = false);
void check_compress(const experiments::CompressSetup& s, bool package = false);
/// Probes (and the forks of the live state) need the package (`package`: the model runs on pair_style dustcake).
void check_isotropic(const experiments::IsotropicSetup& s, bool package = false);

/// One collision at relative speed v (experiments::CollideSetup validated). With the package (RunOptions::package)
/// the embedded protocol and verdict rules on every step's row (build_impact_deck); on stock pair_style granular a
/// head-on deck, restitution and contact_time by analyse_collide (LAMMPS's contact rule), steps from the deck.
/// energy_balance_error and final_energies are not available (left 0).
experiments::CollisionResult run_collision(const experiments::CollideSetup& s, double v, const RunOptions& ro,
                                           const std::string& dir, bool strict = true);
experiments::ReleaseRecord run_release(const experiments::ReleasePlan& p, const RunOptions& ro, const std::string& dir,
                                       bool strict = true);
/// The vibrating pair: run_release of both grains, as overlap and relative normal speed (no dissipation booked).
experiments::PairRecord run_pair(const experiments::VibratePlan& p, const RunOptions& ro, const std::string& dir,
                                 bool strict = true);
experiments::WaveResult run_push(const aggregate::Aggregate& agg, const experiments::WavePlan& plan,
                                 const experiments::WaveSetup& s, const RunOptions& ro, const std::string& dir,
                                 bool strict = false);

/// The chain and wave experiments on LAMMPS (plan, run_release / run_push, finish).
experiments::ChainResult run_chain(const experiments::ChainSetup& s, const RunOptions& ro, const std::string& dir,
                                   bool strict = true);
experiments::WaveResult run_wave(const aggregate::Aggregate& agg, const experiments::WaveSetup& s, const RunOptions& ro,
                                 const std::string& dir, bool strict = false);

/// Periodic aggregates (e.g. laterally periodic RBD cakes) in a LAMMPS box: the box is kept in the periodic
/// directions and the others get bounding box + margin (0 = 2 r0), as in the embedded run; since LAMMPS forms no
/// contact at r = R_i + R_j (trap 2), positions and box are contracted about the box centre by the factor that
/// brings every listed contact (minimum image) to R_i + R_j - delta0 or closer (exact for equal grains; phi changes
/// by f^-3 - 1 ~ 3 delta0/(2 r0)), and the contact list is dropped. Open aggregates: as given (the exporter's
/// trap-2 fix applies).
struct PeriodicGrains {
  aggregate::Aggregate grains;  ///< open flags, positions inside [lo, hi)
  Eigen::Vector3d lo{0, 0, 0}, hi{0, 0, 0};
  bool contracted = false;      ///< periodic input: the touch policy of the deck is `warn`
};
/// With `package` (pair_style dustcake forms contacts at touching and the listed ones from the contacts file)
/// nothing is contracted: the grains are wrapped into the box and the contact list is kept.
PeriodicGrains prepare_periodic(const aggregate::Aggregate& agg, const std::vector<Material>& materials,
                                const contact::PairOptions& pair, double margin, bool package = false);

/// The periodic-box compression. coordination counts overlapping pairs (compute contact/atom), not the stretched
/// JKR contacts (0 < r - R_i - R_j < delta_p) the embedded engine counts too. `on_sample` is called for every
/// sample kept, after the run.
/// Probes (s.probe_phi, with s.strength and s.moduli: the package only): the deck writes a restart (with fix
/// dustcake/resume: the forces too) at the sample step where phi first reaches each probe phi (predicted from the
/// box law), and after the compression every run of experiments::fork_probe -- the expansion, the strength forks,
/// the moduli forks -- is a LAMMPS run from that restart (run_deform_from, in <dir>/probe<k>-<tag>), its records
/// analysed by the embedded engine's code. ProbeResult::snapshot: the frame the deck writes with the restart
/// (IsotropicSpec::restart_frames: positions wrapped as the engine wraps them, the JKR contacts the package holds;
/// no pointer state), the start of the pulse (experiments::measure_pulse).
experiments::IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const experiments::IsotropicSetup& s,
                                           const RunOptions& ro, const std::string& dir,
                                           const std::function<void(const experiments::IsotropicSample&)>& on_sample = {});
/// A diagonal deformation of a periodic snapshot (x, y, z periodic), run to the plan's maximum strain and cut at
/// its stop rule (experiments::DeformStopRule) but for "no contacts left": the coordination counts overlapping
/// pairs as in run_isotropic, which a stretched sample loses long before its bonds break.
/// With hooks (Engine::deform's frames) the deck dumps the grains every sample (kDeformFramesDump) and the frames
/// of the samples kept are given after the run: positions and box of that step, contacts the overlapping pairs
/// (LAMMPS exports no pair list: the stretched bonds pair_style dustcake still holds are not among them), no
/// contact state.
experiments::DeformRecord run_deform(const aggregate::Aggregate& snapshot, const experiments::DeformPlan& plan,
                                     const RunOptions& ro, const std::string& dir,
                                     const experiments::DeformHooks& hooks = {});

/// Where a fork of the live state starts: the restart the compression wrote (a path as the fork deck's
/// read_restart gives it, relative to its directory) and the box edges there (the compression's row, 17 digits).
struct ForkStart {
  std::string restart;
  Eigen::Vector3d lengths{0, 0, 0};
};
/// run_deform on the grains `snap` with materials `mats`; with `fork`, the run continues the restart (a deck from
/// read_restart with fix dustcake/resume: the package only; `snap` the compression deck's grains, for the types and
/// the time step) instead of starting from the snapshot.
experiments::DeformRecord run_deform_from(const aggregate::Aggregate& snap, const std::vector<Material>& mats,
                                          const experiments::DeformPlan& plan, const RunOptions& ro,
                                          const std::string& dir, const experiments::DeformHooks& hooks,
                                          const ForkStart* fork);

/// Wall compression (experiments::Compression's protocol, wall grains only: flat walls are refused, trap 11):
/// the same wall positions (experiments::plan_walls), speed, max-of-N filter, interval-mean force, start at
/// `start_contacts` wall contacts, the same sample analysis (experiments::wall_sample) and stopping rules.
/// Sampling differs in one way: positions are dumped every floor(sample_travel / (4 v dt)) steps, and each sample
/// is the first dump frame at or after the step the embedded rule would sample at (at most a quarter interval
/// later). Contacts (wall and grain) are counted as overlapping pairs (compute contact/atom). Snapshots are refused.
experiments::WallRun run_compress(const aggregate::Aggregate& cake, const experiments::CompressSetup& s,
                                  const RunOptions& ro, const std::string& dir);

/// A fresh directory "<parent>/<stem>-lammps-XXXXXX" for a deck (kept after the run).
std::string fresh_deck_dir(const std::string& beside_path, const std::string& stem);

}  // namespace dustcake::lammps
