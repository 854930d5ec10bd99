#include "dustcake/experiments/engine.hpp"

#include <algorithm>

#include "dustcake/core/error.hpp"

namespace dustcake::experiments {

DriveRecord Engine::drive(const DrivePlan&, const std::string&) {
  throw Error("the two-grain drive protocol (prescribed paths, experiments/drive.hpp) is not implemented on the " +
              name() + " engine");
}

DeformRecord Engine::deform(const aggregate::Aggregate& snap, const DeformPlan& plan, const DeformHooks& hooks,
                            const std::string& run) {
  if (!hooks.empty())
    throw InputError("deformation frames (--snapshot, --trajectory)", "requested",
                     "an engine that gives them (the " + name() + " engine gives no frames of a deformation)");
  return deform(snap, plan, run);
}

bool DeformHooks::due(long sample, bool final) const {
  return final || sample == 0 || (frame_every > 0 && sample % frame_every == 0);
}

std::vector<std::string> ModelChoice::not_mapped() const {
  std::vector<std::string> v = dropped;
  v.insert(v.end(), use.substituted.begin(), use.substituted.end());
  return v;
}

ModelChoice choose_model(const Engine& engine, const nbody::ModelConfig& requested,
                         const std::vector<nbody::Kind>& explicit_kinds) {
  ModelChoice c;
  c.config = requested;
  const ModelUse first = engine.use_model(requested);
  for (const auto& [k, why] : first.refused) {
    const std::string option = "--" + std::string(nbody::to_string(k));
    const bool asked = std::find(explicit_kinds.begin(), explicit_kinds.end(), k) != explicit_kinds.end();
    // A channel the user did not ask for may be switched off, where the engine runs "off" for that kind.
    nbody::ModelConfig off = c.config;
    off[k] = "none";
    const ModelUse without = engine.use_model(off);
    const bool can_drop = std::none_of(without.refused.begin(), without.refused.end(),
                                       [k = k](const ModelUse::Refusal& r) { return r.kind == k; });
    if (asked || !can_drop)
      throw InputError(option, requested[k],
                       "a sub-model the " + engine.name() + " engine runs, with --engine " + engine.name() + " (" + why + ")");
    c.dropped.push_back(option + " " + requested[k] + " (the command's default): not in " + engine.name() + ", dropped");
    c.config = off;
  }
  c.use = engine.use_model(c.config);
  return c;
}

void require_run_control(const Engine& engine, const RunControl& rc, const std::string& resume_path) {
  if (engine.features().checkpoints) return;
  const std::string why = "not with --engine " + engine.name() + " (its runs are not checkpointed)";
  if (!resume_path.empty()) throw InputError("--resume", resume_path, why);
  if (rc.resume) throw InputError("--resume", "(given)", why);
  if (!rc.checkpoint_path.empty()) throw InputError("--checkpoint", rc.checkpoint_path, why);
  if (rc.stop_after_steps > 0) throw InputError("--stop-after", std::to_string(rc.stop_after_steps), why);
}

}  // namespace dustcake::experiments
