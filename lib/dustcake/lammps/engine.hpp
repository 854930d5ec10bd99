#pragma once
// LAMMPS behind the Engine seam (experiments/engine.hpp): every method writes the matched deck of the experiment
// into <root>/<run> (the root itself for the run ""), runs `lmp` (or `mpirun -np N lmp`) and parses the output into
// the record the experiment's finish step reads (lammps/experiments.hpp). Parse-only mode reads the output of
// decks run elsewhere (the same directories) through the same finish steps. The model is mapped onto
// pair_style granular (lammps::map_model; the registry's LAMMPS forms): sub-models LAMMPS has no form for are
// refused by experiments::choose_model, or by the run itself.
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
  /// No flat walls (trap 11), head-on impacts only, contact events at steps, no checkpoints, probes or snapshots
  /// of a running compression, no energy bookkeeping.
  experiments::EngineFeatures features() const override;
  experiments::ModelUse use_model(const nbody::ModelConfig& requested) const override;
  void check(const experiments::CollideSetup& s) const override;
  void check(const experiments::CompressSetup& s) const override;
  void check(const experiments::IsotropicSetup& s) const override;
  /// <root>/<run> (created unless parse-only), or a fresh temporary directory when root is "".
  std::string run_dir(const std::string& run) const;
  const EngineOptions& options() const { return m_opt; }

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

 private:
  EngineOptions m_opt;
};

}  // namespace dustcake::lammps
