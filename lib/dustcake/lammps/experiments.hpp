#pragma once
// The embedded engine's experiments run on LAMMPS (`--engine lammps` of collide, wave chain, wave AGGREGATE,
// compress --periodic; docs/lammps.md "Experiments on LAMMPS"). Each function writes a deck into `dir` (kept),
// runs it with lammps::run_lammps (`lmp`, or `mpirun -np N lmp`) and parses the output into the SAME result
// struct as the embedded experiment, with the same protocol and the same analysis code where there is one:
//   run_collision   nbody::simulate_collision's head-on impact (sphere, wall-grain; the flat wall is refused:
//                   fix wall/gran's JKR contacts never break in this LAMMPS, trap 11)
//   run_chain       nbody::simulate_chain: chain at 2 r - delta0 along x, first grain displaced by A delta0,
//                   released from rest; the last grain recorded every step and timed by nbody::chain_arrivals
//   run_wave        experiments::simulate_wave: the same pushed layer, force per grain, threshold and
//                   in-step interpolation of the response time
//   run_isotropic   experiments::run_isotropic: the same box, shrink law, sample interval, virial pressure
// The contact model is LAMMPS's pair_style granular as mapped by lammps::map_pair (the engine's
// `--model lammps-2021` emulates exactly that); map_model says what of the embedded model is not carried over.
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/runner.hpp"
#include "dustcake/nbody/experiments.hpp"

namespace dustcake::lammps {

/// An embedded-engine model configuration as LAMMPS options, and what of it LAMMPS does not do.
struct ModelMapping {
  MappingOptions mapping;
  /// Sub-models replaced by LAMMPS's own (e.g. "normal jkr: LAMMPS ruptures at delta_p, not -delta_c"); the
  /// run goes on with LAMMPS's form. For the JSON key "not_mapped".
  std::vector<std::string> substituted;
  /// Sub-models LAMMPS cannot do at all (sliding/rolling none, asperity pd08) as "--option value".
  std::vector<std::string> refused;
};
ModelMapping map_model(const nbody::ModelConfig& cfg);

/// Deck options for a model: the mapping, dt fraction and the command line for the header. Throws InputError
/// naming the first refused sub-model when `strict`.
DeckOptions deck_options(const nbody::ModelConfig& cfg, double dt_fraction, bool strict, const std::string& command_line = "");

/// One head-on collision at relative speed v. `dir` receives the deck and output. restitution and
/// contact_time by analyse_collide (LAMMPS's contact rule), steps from the deck; energy_balance_error and
/// final_energies are not available (left 0).
nbody::CollisionResult run_collision(const nbody::CollideSetup& s, double v, const RunOptions& ro, const std::string& dir,
                                     bool strict = true);
/// The v_crit bisection of nbody::find_critical_velocity over LAMMPS runs (one deck per velocity in dir/vNNN).
nbody::CriticalVelocity find_critical_velocity(const nbody::CollideSetup& s, double v_lo, double v_hi,
                                               double rel_precision, const RunOptions& ro, const std::string& dir);

nbody::ChainResult run_chain(const nbody::ChainSetup& s, const RunOptions& ro, const std::string& dir, bool strict = true);

experiments::WaveResult run_wave(const aggregate::Aggregate& agg, const experiments::WaveSetup& s, const RunOptions& ro,
                                 const std::string& dir, bool strict = false);

/// Periodic aggregates (e.g. laterally periodic RBD cakes): their box is kept in the periodic directions and
/// z gets bounding box + margin, as in the embedded run; since LAMMPS forms no contact at r = R_i + R_j
/// (trap 2), positions and box are contracted about the box centre by the factor that brings every listed
/// contact (minimum image) to R_i + R_j - delta0 (exact for equal grains; phi changes by f^-3 - 1 ~ 3 delta0/(2 r0)).
/// Open aggregates: the exporter's trap-2 fix. coordination counts overlapping pairs (compute contact/atom),
/// not the stretched JKR contacts (0 < r - R_i - R_j < delta_p) the embedded engine counts too.
experiments::IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const experiments::IsotropicSetup& s,
                                           const RunOptions& ro, const std::string& dir);

/// Wall compression (experiments::Compression's protocol, wall grains only: flat walls are refused, trap 11):
/// the same wall positions, speed, max-of-N filter, interval-mean force, start at `start_contacts` wall contacts,
/// inner-cylinder filling factor and cross-sections by the same functions, the same stopping rules. Sampling
/// differs in one way: positions are dumped every floor(sample_travel / (v dt)) steps, and each sample is the
/// first dump frame at or after the step the embedded rule would sample at (at most one interval later).
/// Contacts (wall and grain) are counted as overlapping pairs (compute contact/atom). Snapshots are refused.
struct CompressRun {
  experiments::CompressRunInfo info;
  std::vector<experiments::CompressSample> samples;
};
CompressRun run_compress(const aggregate::Aggregate& cake, const experiments::CompressSetup& s, const RunOptions& ro,
                         const std::string& dir);

/// A fresh directory "<parent>/<stem>-lammps-XXXXXX" for a deck (kept after the run).
std::string fresh_deck_dir(const std::string& beside_path, const std::string& stem);

}  // namespace dustcake::lammps
