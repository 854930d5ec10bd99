#pragma once
// The embedded engine behind the Engine seam (engine.hpp): dustcake's own N-body engine (nbody::System). Each
// method is the experiment's embedded run (simulate_collision, simulate_release, simulate_pair, simulate_push,
// Compression, IsotropicRun, deform_system); it honours every EngineFeatures item and ignores the run names.
#include "dustcake/experiments/engine.hpp"

namespace dustcake::experiments {

class EmbeddedEngine final : public Engine {
 public:
  std::string name() const override { return "embedded"; }
  EngineFeatures features() const override { return {}; }
  /// Runs exactly what is requested.
  ModelUse use_model(const nbody::ModelConfig& requested) const override;

  CollisionResult collide(const CollideSetup& s, double v, const std::string& run) override;
  ReleaseRecord release(const ReleasePlan& p, const std::string& run) override;
  PairRecord vibrate(const VibratePlan& p, const std::string& run) override;
  WaveResult push(const aggregate::Aggregate& agg, const WavePlan& plan, const WaveSetup& s,
                  const std::string& run) override;
  WallRun compress_walls(const aggregate::Aggregate& cake, const CompressSetup& s, const RunControl& rc,
                         const std::function<void(const CompressSnapshot&)>& on_snapshot,
                         const std::string& run) override;
  BoxRun compress_box(const aggregate::Aggregate& agg, const IsotropicSetup& s, const RunControl& rc,
                      const BoxHooks& hooks, const std::string& run) override;
  DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const DeformPlan& plan,
                      const std::string& run) override;
  DeformRecord deform(const aggregate::Aggregate& periodic_snapshot, const DeformPlan& plan, const DeformHooks& hooks,
                      const std::string& run) override;
  DriveRecord drive(const DrivePlan& plan, const std::string& run) override;
};

}  // namespace dustcake::experiments
