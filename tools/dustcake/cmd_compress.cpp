// `dustcake compress`: the PD08 compression of a cake between two walls, or the isotropic compression in a
// shrinking periodic box (docs/experiments.md). Library: experiments/compress.hpp, experiments/isotropic.hpp.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_paths.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/aggregate/view.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/report.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "engine_options.hpp"
#include "experiment_cli.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {

struct CompressCli {
  std::string file, output, h5, plot, resume, checkpoint;
  bool json = false, quiet = false, periodic = false;
  std::string max_filling_factor = "0.5";
  std::string walls = "grains", wall_radius = "100um", speed = "0.05m/s", gap = "0m", inner_radius;
  int filter = 10, start_contacts = 5;
  std::string area = "initial", pressure = "max-filter";
  std::string max_pressure = "3e4Pa", sample, max_time;
  double max_compression = 0.8;
  long checkpoint_every = 0, stop_after = 0;
  double checkpoint_seconds = 600;
  std::vector<double> snapshots, probe_phi;
  std::string snapshot_prefix, log;
  std::string probe_speed, probe_strain = "0.08", modulus_strain = "2e-3", smoothing_strain = "2e-3";
  std::string trajectory;  ///< viewer frames: .xyz/.extxyz (OVITO) or .pvd (ParaView)
  ModelOptions model;
  EngineOptions engine;
  CLI::App* cmd = nullptr;
  bool given(const std::string& name) const { return cmd && cmd->get_option(name)->count() > 0; }
};

std::string fixed3(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << v;
  return os.str();
}

/// OUTPUT without a trailing ".csv".
std::string output_stem(const std::string& out) {
  if (out.size() > 4 && out.compare(out.size() - 4, 4, ".csv") == 0) return out.substr(0, out.size() - 4);
  return out;
}

experiments::RunControl run_control(const CompressCli& o, const experiments::Checkpoint* resume) {
  experiments::RunControl rc;
  rc.checkpoint_path = o.checkpoint;
  rc.checkpoint_steps = o.checkpoint_every;
  rc.checkpoint_seconds = o.checkpoint.empty() ? 0 : o.checkpoint_seconds;
  rc.progress = !o.quiet;
  rc.stop_after_steps = o.stop_after;
  rc.resume = resume;
  return rc;
}

std::string stopped_text(bool complete, const std::string& reason, const std::string& checkpoint) {
  return complete ? reason : "stopped early (resume with --resume " + checkpoint + ")";
}

experiments::IsotropicSetup isotropic_setup(const CompressCli& o) {
  experiments::IsotropicSetup s;
  s.edge_speed = quantity(o.speed, units::dim::velocity, "--speed");
  s.max_pressure = quantity(o.max_pressure, units::dim::pressure, "--max-pressure");
  s.max_filling_factor = quantity(o.max_filling_factor, units::dim::dimensionless, "--max-filling-factor");
  if (!o.max_time.empty()) s.max_time = quantity(o.max_time, units::dim::time, "--max-time");
  s.dt_fraction = o.model.dt_fraction;
  s.probe_phi = o.probe_phi;
  s.snapshot_phi = o.snapshots;
  if (!o.probe_speed.empty()) s.probe.edge_speed = quantity(o.probe_speed, units::dim::velocity, "--probe-speed");
  s.probe.max_strain = quantity(o.probe_strain, units::dim::dimensionless, "--probe-strain");
  s.probe.modulus_strain = quantity(o.modulus_strain, units::dim::dimensionless, "--modulus-strain");
  s.probe.smoothing_strain = quantity(o.smoothing_strain, units::dim::dimensionless, "--smoothing-strain");
  return s;
}

/// A new run: the set-up checked by the engine before the cake is read, the model for its material as the engine
/// runs it; returns the JSON list "not_mapped".
template <class Setup>
std::vector<std::string> prepare(const CompressCli& o, const experiments::Engine& engine, const Setup& setup, Setup& s,
                                 aggregate::Aggregate& cake) {
  if (o.file.empty()) throw InputError("AGGREGATE", "(none)", "an aggregate file (.h5 or .xyz), or --resume CHECKPOINT");
  s = setup;
  s.model = o.model.requested();  // what the engine refuses for the model asked for (e.g. --walls flat on stock LAMMPS)
  engine.check(s);
  cake = aggregate::read_aggregate(o.file);
  const auto choice = experiments::choose_model(engine, o.model.config(cake.materials), o.model.explicit_kinds());
  s.model = choice.config;
  engine.check(s);
  return choice.not_mapped();
}

void run_periodic(CompressCli& o, experiments::Engine& engine, const experiments::Checkpoint* resume) {
  experiments::IsotropicSetup s;
  aggregate::Aggregate agg;
  std::vector<std::string> not_mapped;
  if (!resume) not_mapped = prepare(o, engine, isotropic_setup(o), s, agg);
  std::unique_ptr<std::ofstream> log;
  if (!o.log.empty()) {
    log = std::make_unique<std::ofstream>(o.log, resume ? std::ios::app : std::ios::trunc);
    if (!*log) throw IoError("cannot open --log file " + o.log);
    if (!resume) *log << experiments::isotropic_csv_header();
  }
  experiments::BoxHooks hooks;
  hooks.on_sample = [&log](const experiments::IsotropicSample& x) {
    if (!log) return;
    *log << experiments::isotropic_csv_row(x);
    log->flush();
  };
  const std::string snap_prefix = o.snapshot_prefix.empty() ? o.output + ".phi" : o.snapshot_prefix;
  std::unique_ptr<aggregate::Trajectory> traj;
  if (!o.trajectory.empty()) {
    traj = std::make_unique<aggregate::Trajectory>(o.trajectory);
    if (!resume) traj->add(agg);
  }
  hooks.on_snapshot = [&](const experiments::IsotropicSnapshot& x) {
    const std::string name = snap_prefix + fixed3(x.filling_factor) + ".h5";
    aggregate::write_hdf5(x.cake, name);
    if (traj) traj->add(x.cake);
    if (!o.quiet && !o.json) std::cerr << "snapshot phi = " << x.filling_factor << " -> " << name << "\n";
  };
  const auto run = engine.compress_box(agg, s, run_control(o, resume), hooks, "");
  if (traj) traj->finish();
  const auto& r = run.result;
  const double speed = run.setup.edge_speed;
  io::write_file_atomic(o.output, experiments::isotropic_csv(r, speed));
  // Probe curves and their start states (all probes so far, also those restored from a checkpoint).
  const std::string probe_prefix = output_stem(o.output) + ".probe";
  for (const auto& p : r.probes) {
    std::ostringstream comment;
    comment.precision(10);
    comment << "dustcake compress --periodic probe: expansion from phi " << p.filling_factor << " (P " << p.pressure
            << " Pa) at edge speed " << p.edge_speed << " m/s, " << p.sample_steps << " steps per sample; K "
            << p.bulk_modulus << " +- " << p.bulk_modulus_sigma << " Pa, T " << p.tensile_strength << " Pa";
    io::write_file_atomic(probe_prefix + fixed3(p.filling_factor) + ".csv", experiments::probe_csv(p, comment.str()));
    if (p.snapshot.size() > 0)  // (LAMMPS: the probe's frame, with the JKR contacts and no pointer state)
      aggregate::write_hdf5(p.snapshot, probe_prefix + fixed3(p.filling_factor) + ".h5");
  }
  if (!o.plot.empty())
    experiments::plot_isotropic(r, speed, "Isotropic compression (" + engine.name() + " engine, periodic box, virial pressure)",
                                o.plot);
  if (o.json) {
    std::cout << experiments::isotropic_json(run, speed, o.engine.json(engine, not_mapped, {})).dump() << "\n";
  } else {
    std::cout << "compress --periodic: " << r.grains << " grains, " << r.steps << " steps, " << r.samples.size()
              << " samples -> " << o.output << " (" << stopped_text(run.complete, r.stop_reason, o.checkpoint) << ")\n";
    if (const auto line = o.engine.describe(engine); !line.empty()) std::cout << "  " << line << "\n";
    for (const auto& p : r.probes)
      std::cout << "  probe phi " << format_number(p.filling_factor) << ": K " << format_number(p.bulk_modulus) << " +- "
                << format_number(p.bulk_modulus_sigma) << " Pa, T " << format_number(p.tensile_strength)
                << " Pa at strain " << format_number(p.tensile_strain) << " -> " << probe_prefix
                << fixed3(p.filling_factor) << ".csv\n";
  }
  const auto& probe_phi = run.setup.probe_phi;
  if (run.complete && r.probes.size() < probe_phi.size() && !o.quiet)
    std::cerr << "warning: the run stopped (" << r.stop_reason << ") before reaching --probe-phi "
              << format_number(probe_phi[r.probes.size()]) << "\n";
}

experiments::CompressSetup wall_setup(const CompressCli& o) {
  experiments::CompressSetup s;
  s.walls = experiments::parse_wall_kind(o.walls);
  s.wall_radius = quantity(o.wall_radius, units::dim::length, "--wall-radius");
  s.wall_speed = quantity(o.speed, units::dim::velocity, "--speed");
  s.wall_gap = quantity(o.gap, units::dim::length, "--gap");
  if (!o.inner_radius.empty()) s.inner_radius = quantity(o.inner_radius, units::dim::length, "--inner-radius");
  s.filter_steps = o.filter;
  s.area = experiments::parse_area_mode(o.area);
  if (o.pressure != "max-filter" && o.pressure != "mean") throw InputError("--pressure", o.pressure, "max-filter or mean");
  s.mean_pressure = o.pressure == "mean";
  s.start_contacts = o.start_contacts;
  s.max_pressure = quantity(o.max_pressure, units::dim::pressure, "--max-pressure");
  s.max_compression = o.max_compression;
  if (!o.sample.empty()) s.sample_travel = quantity(o.sample, units::dim::length, "--sample");
  if (!o.max_time.empty()) s.max_time = quantity(o.max_time, units::dim::time, "--max-time");
  s.snapshot_filling_factors = o.snapshots;
  s.dt_fraction = o.model.dt_fraction;
  return s;
}

void run_walls(CompressCli& o, experiments::Engine& engine, const experiments::Checkpoint* resume) {
  if (!o.probe_phi.empty()) throw InputError("--probe-phi", "(given)", "only with --periodic");
  experiments::CompressSetup s;
  aggregate::Aggregate cake;
  std::vector<std::string> not_mapped;
  if (!resume) not_mapped = prepare(o, engine, wall_setup(o), s, cake);
  std::function<void(const experiments::CompressSnapshot&)> on_snapshot;
  std::unique_ptr<aggregate::Trajectory> traj;
  if (!o.trajectory.empty()) {
    traj = std::make_unique<aggregate::Trajectory>(o.trajectory);
    if (!resume) traj->add(cake);
  }
  if (!o.snapshots.empty() || !o.snapshot_prefix.empty()) {
    const std::string prefix = o.snapshot_prefix.empty() ? o.output + ".phi" : o.snapshot_prefix;
    on_snapshot = [prefix, &o, &traj](const experiments::CompressSnapshot& x) {
      const std::string name = prefix + fixed3(x.filling_factor) + ".h5";
      aggregate::write_hdf5(x.cake, name);
      if (traj) traj->add(x.cake);
      if (!o.quiet && !o.json) std::cerr << "snapshot phi = " << x.filling_factor << " -> " << name << "\n";
    };
  }
  const auto r = engine.compress_walls(cake, s, run_control(o, resume), on_snapshot, "");
  if (traj) traj->finish();
  io::write_file_atomic(o.output, experiments::wall_csv(r));
  if (!o.h5.empty()) experiments::write_compress_hdf5(r.info, r.samples, o.h5, process_command_line());
  if (!o.plot.empty()) experiments::plot_walls(r, o.plot);
  if (o.json) {
    std::cout << experiments::wall_json(r, o.engine.json(engine, not_mapped, engine.features().checkpoints
                                                                               ? std::vector<std::string>{}
                                                                               : std::vector<std::string>{"checkpoints", "snapshots"}))
                     .dump()
              << "\n";
    return;
  }
  std::cout << "compress: " << r.info.grains << " grains, " << r.info.steps << " steps (dt " << format_number(r.info.dt)
            << " s), " << r.samples.size() << " samples -> " << o.output << "\n";
  if (const auto line = o.engine.describe(engine); !line.empty()) std::cout << "  " << line << "\n";
  if (!r.samples.empty()) {
    const auto& a = r.samples.front();
    const auto& b = r.samples.back();
    std::cout << "  phi " << format_number(a.filling_factor) << " -> " << format_number(b.filling_factor)
              << ", P_mean up to " << format_number(b.pressure_mean) << " Pa, cross-section x"
              << format_number(b.growth_hull) << " (hull), x" << format_number(b.growth_gyration) << " (gyration)\n";
  }
  std::cout << "  " << (r.complete ? "finished: " + r.info.stop_reason : stopped_text(false, "", o.checkpoint)) << "\n";
}

/// The options that --periodic or the walls ignore, the counts and times of the run control: refused before any
/// work (docs/cli.md).
void check_options(const CompressCli& o) {
  Files f;
  f.in("AGGREGATE", o.file).in("--resume", o.resume);
  f.out("--output", o.output).out("--h5", o.h5).out("--plot", o.plot).out("--log", o.log);
  if (o.checkpoint != o.resume) f.out("--checkpoint", o.checkpoint);  // resuming into the same checkpoint is allowed
  f.out("--trajectory", o.trajectory).out_dir("--lammps-dir", o.engine.lammps_dir);
  f.check();
  if (o.stop_after < 0) throw InputError("--stop-after", std::to_string(o.stop_after), ">= 0 steps (0 = off)");
  if (o.checkpoint_every < 0)
    throw InputError("--checkpoint-every", std::to_string(o.checkpoint_every), ">= 0 steps (0 = off)");
  if (!(o.checkpoint_seconds > 0) || !std::isfinite(o.checkpoint_seconds))
    throw InputError("--checkpoint-seconds", format_number(o.checkpoint_seconds), "> 0 s and finite");
  check_trajectory_path("--trajectory", o.trajectory);
  if (!o.max_time.empty()) require_positive("--max-time", quantity(o.max_time, units::dim::time, "--max-time"), "s");
  if (!(o.max_compression > 0 && o.max_compression < 1))
    throw InputError("--max-compression", format_number(o.max_compression), "0 < fraction < 1");
  const double phi_max = quantity(o.max_filling_factor, units::dim::dimensionless, "--max-filling-factor");
  require_in_range("--max-filling-factor", phi_max, 0.0, 0.74, "", false, true);
}

/// The options of the other mode: refused once the mode is known (--periodic, or the checkpoint's).
void check_mode(const CompressCli& o, bool periodic) {
  if (periodic) {
    // Options of the wall compression that the periodic box has no use for: an error, never silently ignored.
    for (const char* name : {"--h5", "--walls", "--wall-radius", "--gap", "--inner-radius", "--filter", "--area",
                             "--pressure", "--start-contacts", "--max-compression", "--sample"})
      if (o.given(name)) throw InputError(name, "(given)", "only without --periodic (the wall compression)");
  } else {
    for (const char* name : {"--max-filling-factor", "--log", "--probe-speed", "--probe-strain", "--smoothing-strain",
                             "--modulus-strain"})
      if (o.given(name)) throw InputError(name, "(given)", "only with --periodic");
  }
}

void run_compress(CompressCli& o) {
  check_options(o);
  const auto engine = o.engine.make(o.output, "compress");
  std::optional<experiments::Checkpoint> ck;
  experiments::require_run_control(*engine, run_control(o, nullptr), o.resume);
  if (!o.resume.empty()) ck = experiments::read_checkpoint(o.resume);
  const experiments::Checkpoint* resume = ck ? &*ck : nullptr;
  const bool periodic = o.periodic || (ck && experiments::is_periodic_checkpoint(*ck));
  check_mode(o, periodic);
  if (periodic)
    run_periodic(o, *engine, resume);
  else
    run_walls(o, *engine, resume);
}

}  // namespace

void setup_compress(CLI::App& app) {
  auto o = std::make_shared<CompressCli>();
  auto* cmd = app.add_subcommand("compress", "Compress a cake between two walls (PD08 sec. 4.3.1): phi(P) curve");
  o->cmd = cmd;
  cmd->add_option("AGGREGATE", o->file, "Cake file (.h5 or .xyz; axis z)");
  cmd->add_option("--output,-o", o->output, "Output CSV of the phi(P) curve")->required();
  cmd->add_option("--h5", o->h5, "Also write the curve and the run's parameters as HDF5");
  cmd->add_option("--plot", o->plot, "Also write an SVG plot of phi(P)");
  cmd->add_flag("--json", o->json, "Print a JSON summary with the curve [{pressure_Pa, filling_factor}]");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress display");
  cmd->add_flag("--periodic", o->periodic,
                "Isotropic compression in a shrinking periodic box (virial pressure) instead of walls; --speed is "
                "the shrink rate of each box edge");
  cmd->add_option("--max-filling-factor", o->max_filling_factor, "--periodic: stop at this filling factor")
      ->capture_default_str();
  cmd->add_option("--log", o->log,
                  "--periodic: append each sample to this CSV as it is taken (a live log for long runs; the result is "
                  "still written atomically to --output at the end)");
  cmd->add_option("--probe-phi", o->probe_phi,
                  "--periodic: expansion probe (unloading bulk modulus, tensile strength) when phi first reaches each "
                  "of these; writes OUTPUT.probe<phi>.csv and .h5, adds `probes` to --json")
      ->delimiter(',');
  cmd->add_option("--probe-speed", o->probe_speed, "--periodic: edge growth speed of the probes (default: --speed)");
  cmd->add_option("--probe-strain", o->probe_strain, "--periodic: stop each probe at this linear strain")
      ->capture_default_str();
  cmd->add_option("--smoothing-strain", o->smoothing_strain,
                  "--periodic: the probe's tensile strength is the maximum of -P averaged over this strain window (0 = "
                  "raw samples)")
      ->capture_default_str();
  cmd->add_option("--modulus-strain", o->modulus_strain,
                  "--periodic: the probe's bulk modulus is fitted over the first this much linear strain")
      ->capture_default_str();
  cmd->add_option("--walls", o->walls, "grains (PD08 wall grains) or flat")->capture_default_str();
  cmd->add_option("--wall-radius", o->wall_radius, "Wall-grain radius (PD08: diameter 2e-2 cm)")->capture_default_str();
  cmd->add_option("--speed", o->speed, "Speed of the moving (upper) wall")->capture_default_str();
  cmd->add_option("--gap", o->gap, "Initial gap between each wall and the cake")->capture_default_str();
  cmd->add_option("--inner-radius", o->inner_radius, "Inner-cylinder radius (default: cut radius - r0 = 6um for the PD08 cake)");
  cmd->add_option("--filter", o->filter, "Max-of-N filter of the wall force in steps (1 = off)")->capture_default_str();
  cmd->add_option("--area", o->area, "Area S in P = F/S: initial (cut cross-section) or current (hull)")->capture_default_str();
  cmd->add_option("--pressure", o->pressure, "Reported P from max-filter (PD08) or mean (interval mean)")->capture_default_str();
  cmd->add_option("--start-contacts", o->start_contacts, "Wall contacts that start the curve (PD08: 5)")->capture_default_str();
  cmd->add_option("--max-pressure", o->max_pressure, "Stop when the interval-mean pressure reaches this")->capture_default_str();
  cmd->add_option("--max-compression", o->max_compression, "Stop when the height has shrunk by this fraction")->capture_default_str();
  cmd->add_option("--sample", o->sample, "Wall travel between samples (default: initial height / 500)");
  cmd->add_option("--max-time", o->max_time, "Stop after this simulated time");
  cmd->add_option("--snapshot", o->snapshots, "Write the cake when phi first reaches each of these values (--periodic: periodic snapshot with its box)")->delimiter(',');
  cmd->add_option("--trajectory", o->trajectory,
                  "Viewer frames of the cake (per-grain coordination): the start and every --snapshot; .xyz/.extxyz "
                  "(extended XYZ, OVITO) or .pvd (ParaView collection of .vtp frames beside it)");
  cmd->add_option("--snapshot-prefix", o->snapshot_prefix, "Snapshot file prefix (default: OUTPUT.phi); files PREFIX<phi>.h5");
  cmd->add_option("--checkpoint", o->checkpoint, "Checkpoint file (HDF5, written atomically)");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "Checkpoint every N steps (0 = off)")->capture_default_str();
  cmd->add_option("--checkpoint-seconds", o->checkpoint_seconds, "Checkpoint every N seconds of wall clock")->capture_default_str();
  cmd->add_option("--resume", o->resume, "Continue the run saved in this checkpoint (AGGREGATE and set-up options are taken from it)");
  cmd->add_option("--stop-after", o->stop_after, "Stop after N steps of this call (writes the checkpoint; for tests)")->capture_default_str();
  o->model.bind(cmd);
  o->engine.bind(cmd);
  cmd->callback([o] { run_compress(*o); });
}

}  // namespace dustcake::cli
