#include "dustcake/lammps/engine.hpp"

#include <filesystem>

#include "dustcake/core/error.hpp"
#include "dustcake/lammps/experiments.hpp"

namespace dustcake::lammps {

LammpsEngine::LammpsEngine(EngineOptions o) : m_opt(std::move(o)) {
  if (m_opt.run.ranks < 1 || m_opt.run.ranks > 4096) throw InputError("--ranks", std::to_string(m_opt.run.ranks), "1 .. 4096");
  if (m_opt.run.parse_only && m_opt.root.empty())
    throw InputError("--parse-only", "(no directory)", "the directory of the runs made elsewhere");
}

experiments::EngineFeatures LammpsEngine::features() const {
  experiments::EngineFeatures f;
  f.flat_walls = true;       // with the package (fix wall/dustcake; check refuses them on stock pair granular)
  f.oblique_impacts = true;  // with the package (the embedded impact deck; check refuses them on stock pair granular)
  f.unresolved_events = false;
  f.checkpoints = false;
  f.probes = true;  // with the package (check refuses them on stock pair granular): the forks from restarts
  f.snapshots = false;
  f.energy_balance = false;
  f.resolved_events = false;  // lmp forms and breaks contacts at its steps
  f.two_grain_drive = false;  // no deck for prescribed two-grain paths (Engine::drive refuses)
  f.paired_control = true;   // with the package: the pushed grains and their unpushed twins in one deck (run_push)
  // Ramp and hold: the ramp's run ends at its strain (fix halt), then fix deform is removed and a second run holds
  // the box (with the package a fresh compute dustcake/box on the ramp's end box; build_isotropic_deck).
  f.ramp_hold = true;
  return f;
}

bool LammpsEngine::uses_package(const nbody::ModelConfig& model) { return !maps_exactly(model); }

RunOptions LammpsEngine::run_options(const nbody::ModelConfig& model) const {
  RunOptions ro = m_opt.run;
  if (!uses_package(model)) return ro;
  ro.package = true;
  if (ro.parse_only) return ro;
  std::call_once(m_pkg->once, [&] { m_pkg->path = find_package_lmp(m_opt.run.lmp); });
  if (!m_pkg->path)
    throw Error(package_missing_message(
        (m_opt.run.lmp.empty() ? std::string() : "--lmp " + m_opt.run.lmp + " has no pair_style dustcake; ") +
        "the model " + nbody::describe(model) + " is not LAMMPS's pair_style granular and runs on pair_style dustcake"));
  ro.lmp = *m_pkg->path;
  return ro;
}

experiments::ModelUse LammpsEngine::use_model(const nbody::ModelConfig& requested) const {
  if (uses_package(requested)) {  // pair_style dustcake runs every sub-model of the registry as it is
    run_options(requested);       // no package: the error, before any work
    experiments::ModelUse u;
    u.requested = requested;
    u.runs = requested;
    return u;
  }
  const ModelMapping m = map_model(requested);
  experiments::ModelUse u;
  u.requested = requested;
  u.runs = m.runs;
  u.substituted = m.substituted;
  u.refused = m.refused_kinds;
  return u;
}

void LammpsEngine::check(const experiments::CollideSetup& s) const { check_collision(s, uses_package(s.model)); }
void LammpsEngine::check(const experiments::CompressSetup& s) const { check_compress(s, uses_package(s.model)); }
void LammpsEngine::check(const experiments::IsotropicSetup& s) const { check_isotropic(s, uses_package(s.model)); }

std::string LammpsEngine::run_dir(const std::string& run) const {
  namespace fs = std::filesystem;
  if (m_opt.root.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "dustcake-lammps-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw IoError("cannot create a LAMMPS run directory from " + tmpl);
    return tmpl;
  }
  return run.empty() ? m_opt.root : (fs::path(m_opt.root) / run).string();
}

experiments::CollisionResult LammpsEngine::collide(const experiments::CollideSetup& s, double v, const std::string& run) {
  return run_collision(s, v, run_options(s.model), run_dir(run));
}

experiments::ReleaseRecord LammpsEngine::release(const experiments::ReleasePlan& p, const std::string& run) {
  return run_release(p, run_options(p.model), run_dir(run));
}

experiments::PairRecord LammpsEngine::vibrate(const experiments::VibratePlan& p, const std::string& run) {
  return run_pair(p, run_options(p.model), run_dir(run));
}

experiments::WaveResult LammpsEngine::push(const aggregate::Aggregate& agg, const experiments::WavePlan& plan,
                                           const experiments::WaveSetup& s, const std::string& run) {
  return run_push(agg, plan, s, run_options(s.model), run_dir(run), true);
}

experiments::WallRun LammpsEngine::compress_walls(const aggregate::Aggregate& cake, const experiments::CompressSetup& s,
                                                  const experiments::RunControl& rc,
                                                  const std::function<void(const experiments::CompressSnapshot&)>&,
                                                  const std::string& run) {
  experiments::require_run_control(*this, rc);
  return run_compress(cake, s, run_options(s.model), run_dir(run));
}

experiments::BoxRun LammpsEngine::compress_box(const aggregate::Aggregate& agg, const experiments::IsotropicSetup& s,
                                               const experiments::RunControl& rc, const experiments::BoxHooks& hooks,
                                               const std::string& run) {
  experiments::require_run_control(*this, rc);
  return {s, run_isotropic(agg, s, run_options(s.model), run_dir(run), hooks.on_sample), true};
}

experiments::DeformRecord LammpsEngine::deform(const aggregate::Aggregate& snap, const experiments::DeformPlan& plan,
                                               const std::string& run) {
  return run_deform(snap, plan, run_options(plan.model), run_dir(run));
}

experiments::DeformRecord LammpsEngine::deform(const aggregate::Aggregate& snap, const experiments::DeformPlan& plan,
                                               const experiments::DeformHooks& hooks, const std::string& run) {
  return run_deform(snap, plan, run_options(plan.model), run_dir(run), hooks);
}

}  // namespace dustcake::lammps
