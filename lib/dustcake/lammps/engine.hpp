#pragma once
// LAMMPS behind the Engine seam (experiments/engine.hpp): every method writes the matched deck of the experiment
// into <root>/<run> (the root itself for the run ""), runs `lmp` (or `mpirun -np N lmp`) and parses the output into
// the record the experiment's finish step reads (lammps/experiments.hpp). Parse-only mode reads the output of
// decks run elsewhere (the same directories) through the same finish steps. Which pair style runs the model:
//   * a model LAMMPS's pair_style granular has exactly (every sub-model of the lammps-2021 family:
//     lammps::maps_exactly, `--model lammps-2021`) runs on stock pair_style granular, mapped by
//     lammps::map_model, on any `lmp`;
//   * every other model (the paper's `default` first of all) runs as it is through pair_style dustcake, the
//     DUSTCAKE package (lammps/DUSTCAKE/), on a binary that has it (lammps::find_package_lmp: build/lammps/lmp
//     of scripts/build-lammps.sh, --lmp, $DUSTCAKE_PKG_LMP); without one, use_model throws an Error saying how
//     to build it.
// The choice depends on the model only (not on what is installed), so a parse-only run reads the same decks.
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dustcake/experiments/engine.hpp"
#include "dustcake/lammps/runner.hpp"

namespace dustcake::lammps {

struct EngineOptions {
  RunOptions run;        ///< ranks, binaries, parse_only
  /// Directory of the runs; "" = a fresh directory per run in the system temporary directory (kept).
  std::string root;
};

class LammpsEngine final : public experiments::Engine {
 public:
  explicit LammpsEngine(EngineOptions o);
  std::string name() const override { return "lammps"; }
  /// With the package: flat walls (fix wall/dustcake), oblique impacts, probes and the forks of the live state
  /// from restarts, and the pulse's paired zero-push control (the pushed grains and their unpushed twins in one
  /// deck, lammps::run_push); check refuses these on stock pair_style granular (flat walls never break there, trap
  /// 11; head-on decks only). Contact events at steps (the stock mapping; the package resolves them inside the
  /// step), no checkpoints or snapshots of a running compression, no energy bookkeeping.
  experiments::EngineFeatures features() const override;
  experiments::ModelUse use_model(const nbody::ModelConfig& requested) const override;
  void check(const experiments::CollideSetup& s) const override;
  void check(const experiments::CompressSetup& s) const override;
  void check(const experiments::IsotropicSetup& s) const override;
  /// <root>/<run> (created unless parse-only), or a fresh temporary directory when root is "".
  std::string run_dir(const std::string& run) const;
  const EngineOptions& options() const { return m_opt; }
  /// Whether `model` runs on pair_style dustcake (the package) rather than the stock pair_style granular.
  static bool uses_package(const nbody::ModelConfig& model);
  /// The run options of a run of `model`: RunOptions::package and the package's binary when it needs it
  /// (throws Error with package_missing_message when there is none, unless parse-only).
  RunOptions run_options(const nbody::ModelConfig& model) const;

  experiments::CollisionResult collide(const experiments::CollideSetup& s, double v, const std::string& run) override;
  experiments::ReleaseRecord release(const experiments::ReleasePlan& p, const std::string& run) override;
  experiments::PairRecord vibrate(const experiments::VibratePlan& p, const std::string& run) override;
  experiments::WaveResult push(const aggregate::Aggregate& agg, const experiments::WavePlan& plan,
                               const experiments::WaveSetup& s, const std::string& run) override;
  experiments::WallRun compress_walls(const aggregate::Aggregate& cake, const experiments::CompressSetup& s,
                                      const experiments::RunControl& rc,
                                      const std::function<void(const experiments::CompressSnapshot&)>& on_snapshot,
                                      const std::string& run) override;
  experiments::BoxRun compress_box(const aggregate::Aggregate& agg, const experiments::IsotropicSetup& s,
                                   const experiments::RunControl& rc, const experiments::BoxHooks& hooks,
                                   const std::string& run) override;
  experiments::DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const experiments::DeformPlan& plan,
                                   const std::string& run) override;
  /// Frames from a dump of every sample (run_deform): positions and box; contacts the overlapping pairs.
  experiments::DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const experiments::DeformPlan& plan,
                                   const experiments::DeformHooks& hooks, const std::string& run) override;

 private:
  EngineOptions m_opt;
  struct PackageBinary {  // looked up once, on first need (a `lmp -h` probe); shared by copies
    std::once_flag once;
    std::optional<std::string> path;
  };
  std::shared_ptr<PackageBinary> m_pkg = std::make_shared<PackageBinary>();
};

}  // namespace dustcake::lammps
