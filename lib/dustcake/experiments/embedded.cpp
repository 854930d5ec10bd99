#include "dustcake/experiments/embedded.hpp"

#include <memory>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

ModelUse EmbeddedEngine::use_model(const nbody::ModelConfig& requested) const {
  ModelUse u;
  u.requested = u.runs = requested;
  return u;
}

CollisionResult EmbeddedEngine::collide(const CollideSetup& s, double v, const std::string&) {
  return simulate_collision(s, v);
}

ReleaseRecord EmbeddedEngine::release(const ReleasePlan& p, const std::string&) { return simulate_release(p); }

PairRecord EmbeddedEngine::vibrate(const VibratePlan& p, const std::string&) { return simulate_pair(p); }

WaveResult EmbeddedEngine::push(const aggregate::Aggregate& agg, const WavePlan& plan, const WaveSetup& s,
                                const std::string&) {
  return simulate_push(agg, plan, s);
}

WallRun EmbeddedEngine::compress_walls(const aggregate::Aggregate& cake, const CompressSetup& s, const RunControl& rc,
                                       const std::function<void(const CompressSnapshot&)>& on_snapshot,
                                       const std::string&) {
  const auto c = rc.resume ? std::make_unique<Compression>(*rc.resume) : std::make_unique<Compression>(cake, s);
  c->on_snapshot = on_snapshot;
  run(*c, rc);
  WallRun r;
  r.info = run_info(*c);
  r.samples = c->samples();
  r.snapshots = c->snapshots();
  r.complete = c->done();
  return r;
}

BoxRun EmbeddedEngine::compress_box(const aggregate::Aggregate& agg, const IsotropicSetup& s, const RunControl& rc,
                                    const BoxHooks& hooks, const std::string&) {
  const auto r = rc.resume ? std::make_unique<IsotropicRun>(*rc.resume) : std::make_unique<IsotropicRun>(agg, s);
  r->on_sample = hooks.on_sample;
  r->on_snapshot = hooks.on_snapshot;
  r->on_probe = hooks.on_probe;
  run(*r, rc);
  return {r->setup(), r->result(), r->done()};
}

DeformRecord EmbeddedEngine::deform(const aggregate::Aggregate& snap, const DeformPlan& plan, const std::string& run) {
  return deform(snap, plan, DeformHooks{}, run);
}

DeformRecord EmbeddedEngine::deform(const aggregate::Aggregate& snap, const DeformPlan& plan, const DeformHooks& hooks,
                                    const std::string&) {
  if (hooks.frame_every < 0) throw InputError("frame interval", std::to_string(hooks.frame_every), ">= 0 samples");
  nbody::EngineOptions opt;
  opt.model = plan.model;
  opt.dt_fraction = plan.dt_fraction;
  nbody::System sys(snap, opt);
  sys.refresh_forces();
  const double vol = grain_volume(snap.radius);
  const double phi = vol / sys.periodic_box().volume();
  const double P = sys.virial_pressure();
  const double coord = 2.0 * static_cast<double>(grain_contacts(sys)) / static_cast<double>(sys.size());
  const double L0 = sys.periodic_box().length().mean();
  // A frame: the system as a periodic snapshot (contacts with their pointers and twist), as the compression's.
  const double t0 = sys.time();
  const auto frame = [&](long sample, long step, bool final) {
    const double phi_now = vol / sys.periodic_box().volume();
    DeformFrame f;
    f.grains = periodic_snapshot(sys, snap, phi_now, sys.virial_pressure());
    f.grains.set_provenance("deform_strain", format_number(sys.periodic_box().length().mean() / L0 - 1.0));
    f.grains.set_provenance("deform_step", std::to_string(step));
    f.sample = sample;
    f.step = step;
    f.time = sys.time() - t0;
    f.final = final;
    hooks.on_frame(f);
  };
  std::function<void(const DeformRecord&)> after;
  if (!hooks.empty()) {
    frame(0, 0, false);
    after = [&](const DeformRecord& r) {
      const auto n = static_cast<long>(r.samples.size());
      const bool final = !r.stop_reason.empty();
      if (hooks.due(n, final)) frame(n, r.steps, final);
    };
  }
  DeformRecord rec = deform_system(sys, vol, plan, after);
  rec.filling_factor = phi;
  rec.pressure = P;
  rec.coordination = coord;
  return rec;
}

DriveRecord EmbeddedEngine::drive(const DrivePlan& plan, const std::string&) { return simulate_drive(plan); }

}  // namespace dustcake::experiments
