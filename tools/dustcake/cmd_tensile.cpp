// `dustcake tensile`: a periodic snapshot pulled apart at constant rate (docs/experiments.md "Deforming a periodic
// box"): --mode isotropic (the expansion probe: unloading bulk modulus and tensile strength; the default),
// uniaxial (one axis stretched, the other two fixed) or shear (pure shear: one axis stretched, the next one
// shrunk), each until its stop rule. Library: experiments/isotropic.hpp (probe), experiments/deform.hpp.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/aggregate/view.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/deform.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/experiments/relax.hpp"
#include "dustcake/experiments/report.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {

struct TensileCli {
  std::string file, output, speed = "0.05m/s", max_strain = "0.08", modulus_strain = "2e-3", smoothing_strain = "2e-3";
  std::string mode = "isotropic", axis = "z", stress_fraction = "0", amplitude = "5e-4", strain_rate = "1e3", min_strain = "0";
  bool no_convergence = false;
  long sample_steps = 0;
  // --mode relaxation
  std::string amplitudes = "1e-4", rise_time = "10ns", hold_time = "10us", period = "0s", settle_time = "0s";
  std::string relax_modes = "bulk,shear";
  int samples_per_decade = 10;
  bool no_slips = false;
  std::string snapshot, trajectory;  ///< the final state (HDF5 snapshot); viewer frames (.xyz/.extxyz, .pvd)
  long frame_every = 20;             ///< samples between trajectory frames
  bool json = false;
  ModelOptions model;
  EngineOptions engine;
};

int parse_axis(const std::string& a) {
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  throw InputError("--axis", a, "x, y or z");
}

void run_moduli(TensileCli& o) {
  const auto snap = aggregate::read_aggregate(o.file);
  experiments::require_periodic_snapshot(snap);
  const auto engine = o.engine.make(o.output, "tensile");
  const auto choice = experiments::choose_model(*engine, o.model.config(snap.materials), o.model.explicit_kinds());
  experiments::ModulusSetup s;
  s.model = choice.config;
  s.dt_fraction = o.model.dt_fraction;
  s.amplitude = quantity(o.amplitude, units::dim::dimensionless, "--amplitude");
  s.strain_rate = std::stod(o.strain_rate);
  s.axis = parse_axis(o.axis);
  s.convergence = !o.no_convergence;
  s.uniaxial = true;
  const auto r = experiments::moduli(*engine, snap, s, "");
  if (o.json) {
    Json j = experiments::moduli_json(r);
    j["grains"] = static_cast<unsigned long>(snap.size());
    merge_json(j, o.engine.json(*engine, choice.not_mapped(), {}));
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << "tensile --mode moduli: " << snap.size() << " grains, phi " << format_number(r.filling_factor)
            << ", amplitude " << format_number(r.amplitude) << " at " << format_number(r.strain_rate) << " /s (probe "
            << format_number(r.duration) << " s): K " << format_number(r.bulk.modulus) << " +- " << format_number(r.bulk.sigma)
            << " Pa, G " << format_number(r.shear.modulus) << " +- " << format_number(r.shear.sigma) << " Pa, M "
            << format_number(r.uniaxial.modulus) << " Pa (K + 4G/3 = " << format_number(r.bulk.modulus + 4.0 / 3.0 * r.shear.modulus)
            << "); drift/response K " << format_number(r.bulk.drift / r.bulk.response) << ", G "
            << format_number(r.shear.drift / r.shear.response);
  if (s.convergence)
    std::cout << "; halved: K " << format_number(r.bulk_half.modulus) << " (" << format_number(100 * r.bulk_change)
              << " %), G " << format_number(r.shear_half.modulus) << " (" << format_number(100 * r.shear_change) << " %)"
              << (r.converged ? ", converged" : ", NOT converged (> 10 %)");
  std::cout << " (" << r.steps << " steps)\n";
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void run_relaxation(TensileCli& o) {
  const auto snap = aggregate::read_aggregate(o.file);
  experiments::require_periodic_snapshot(snap);
  const auto engine = o.engine.make(o.output, "tensile");
  if (engine->name() != "embedded")
    throw InputError("--engine", engine->name(), "embedded (--mode relaxation reads the engine's per-channel "
                                                 "dissipation and per-contact slips: embedded engine only)");
  const auto choice = experiments::choose_model(*engine, o.model.config(snap.materials), o.model.explicit_kinds());
  experiments::RelaxationSetup s;
  s.model = choice.config;
  s.dt_fraction = o.model.dt_fraction;
  s.amplitudes.clear();
  for (const auto& a : split_commas(o.amplitudes)) s.amplitudes.push_back(quantity(a, units::dim::dimensionless, "--amplitudes"));
  s.bulk = s.shear = false;
  for (const auto& m : split_commas(o.relax_modes)) {
    if (m == "bulk") s.bulk = true;
    else if (m == "shear") s.shear = true;
    else throw InputError("--relaxation-modes", m, "bulk and/or shear, comma-separated");
  }
  s.axis = parse_axis(o.axis);
  s.rise_time = quantity(o.rise_time, units::dim::time, "--rise-time");
  s.hold_time = quantity(o.hold_time, units::dim::time, "--hold-time");
  s.period = quantity(o.period, units::dim::time, "--period");
  s.settle_time = quantity(o.settle_time, units::dim::time, "--settle-time");
  s.samples_per_decade = o.samples_per_decade;
  s.slips = !o.no_slips;
  const auto r = experiments::relaxation(snap, s);
  if (!o.output.empty()) {
    std::ostringstream comment;
    comment.precision(10);
    comment << "dustcake tensile --mode relaxation " << o.file << ": phi " << r.filling_factor << ", P " << r.pressure
            << " Pa, rise " << s.rise_time << " s, hold " << s.hold_time << " s, period " << s.period << " s, settle "
            << s.settle_time << " s, dt " << r.dt << " s, volume " << r.volume << " m^3, affine K " << r.affine_bulk
            << " Pa, affine G " << r.affine_shear << " Pa; modulus = K (bulk) or G (shear) "
            << "from the +/- pair, the control subtracted; excess = beyond the control's, mean of + and -";
    io::write_file_atomic(o.output, experiments::relaxation_csv(r, comment.str()));
  }
  if (o.json) {
    Json j = experiments::relaxation_json(r);
    merge_json(j, o.engine.json(*engine, choice.not_mapped(), {}));
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << "tensile --mode relaxation: " << r.grains << " grains, phi " << format_number(r.filling_factor) << ", P "
            << format_number(r.pressure) << " Pa (settling moved it " << format_number(r.settle_drift) << " Pa), "
            << r.steps << " steps; affine (normal springs) K " << format_number(r.affine_bulk) << " Pa, G "
            << format_number(r.affine_shear) << " Pa\n";
  for (const auto& c : r.curves) {
    std::cout << "  " << (c.mode == experiments::DeformMode::isotropic ? "K" : "G") << " at amplitude "
              << format_number(c.amplitude) << ": ";
    if (s.period > 0)
      std::cout << "storage " << format_number(c.storage) << " Pa, loss " << format_number(c.loss) << " Pa";
    else
      std::cout << "instant " << format_number(c.instant) << " Pa, final " << format_number(c.final)
                << " Pa, half-way at " << format_number(c.half_time) << " s, released " << format_number(c.released) << " J";
    const auto& d = c.excess.back();
    std::cout << "; excess dissipation rolling " << format_number(d.rolling) << ", sliding " << format_number(d.sliding)
              << ", twisting " << format_number(d.twisting) << ", damping " << format_number(d.damping)
              << " J; slipped contacts " << format_number(c.slips_rolling.back()) << " / "
              << format_number(c.slips_sliding.back()) << " / " << format_number(c.slips_twisting.back()) << "\n";
  }
}

/// The frames of a deformation: --trajectory gets every one, --snapshot the final state (written when the run
/// has ended, atomically).
struct FrameOutputs {
  std::unique_ptr<aggregate::Trajectory> traj;
  aggregate::Aggregate final_state;
  bool have_final = false;
  experiments::DeformHooks hooks;

  FrameOutputs(const TensileCli& o) {
    if (o.snapshot.empty() && o.trajectory.empty()) return;
    if (!o.trajectory.empty()) traj = std::make_unique<aggregate::Trajectory>(o.trajectory);
    hooks.frame_every = o.trajectory.empty() ? 0 : o.frame_every;
    hooks.on_frame = [this](const experiments::DeformFrame& f) {
      if (traj) {
        aggregate::GrainFields g;
        g.time = f.time;
        traj->add(f.grains, g);
      }
      if (f.final) {
        final_state = f.grains;
        have_final = true;
      }
    };
  }
  /// After the run: the trajectory renamed to its name, the snapshot written.
  void finish(const TensileCli& o, const std::string& what) {
    if (traj) traj->finish();
    if (o.snapshot.empty()) return;
    if (!have_final) throw Error("tensile: the engine gave no final state for --snapshot");
    final_state.set_provenance("deform_source", o.file);
    final_state.set_provenance("deform_mode", what);
    aggregate::write_hdf5(final_state, o.snapshot);
  }
  /// JSON keys "snapshot", "trajectory", "trajectory_frames" (when written).
  void json(const TensileCli& o, Json& j) const {
    if (!o.snapshot.empty()) j["snapshot"] = o.snapshot;
    if (traj) {
      j["trajectory"] = o.trajectory;
      j["trajectory_frames"] = static_cast<unsigned long>(traj->frames());
    }
  }
};

void run_tensile(TensileCli& o) {
  Files()
      .in("SNAPSHOT", o.file)
      .out("--output", o.output)
      .out("--snapshot", o.snapshot)
      .out("--trajectory", o.trajectory)
      .out_dir("--lammps-dir", o.engine.lammps_dir)
      .check();
  check_trajectory_path("--trajectory", o.trajectory);
  if (!o.snapshot.empty()) {
    const auto ext = std::filesystem::path(o.snapshot).extension().string();
    if (ext != ".h5" && ext != ".hdf5") throw InputError("--snapshot", o.snapshot, "a .h5/.hdf5 path (an aggregate snapshot)");
  }
  if (o.frame_every < 1) throw InputError("--frame-every", std::to_string(o.frame_every), ">= 1 sample");
  if (o.mode == "moduli" && (!o.snapshot.empty() || !o.trajectory.empty()))
    throw InputError(!o.snapshot.empty() ? "--snapshot" : "--trajectory", !o.snapshot.empty() ? o.snapshot : o.trajectory,
                     "not with --mode moduli (its +/- probes each start from SNAPSHOT and end at a small strain: there is "
                     "no one final state; use --mode isotropic, uniaxial or shear)");
  if (o.mode == "moduli") return run_moduli(o);
  if (o.mode == "relaxation") {
    if (!o.snapshot.empty() || !o.trajectory.empty())
      throw InputError(!o.snapshot.empty() ? "--snapshot" : "--trajectory", !o.snapshot.empty() ? o.snapshot : o.trajectory,
                       "not with --mode relaxation (its runs each start from the settled SNAPSHOT)");
    return run_relaxation(o);
  }
  const auto mode = experiments::parse_deform_mode(o.mode);
  if (o.sample_steps < 0) throw InputError("--sample-steps", std::to_string(o.sample_steps), ">= 0 (0 = automatic)");
  const double speed = quantity(o.speed, units::dim::velocity, "--speed");
  const double max_strain = quantity(o.max_strain, units::dim::dimensionless, "--max-strain");
  require_in_range("--max-strain", max_strain, 0.0, 1.0, "", false, true);
  const auto snap = aggregate::read_aggregate(o.file);
  experiments::require_periodic_snapshot(snap);
  const auto engine = o.engine.make(o.output, "tensile");
  const auto choice = experiments::choose_model(*engine, o.model.config(snap.materials), o.model.explicit_kinds());
  const Json engine_keys = o.engine.json(*engine, choice.not_mapped(), {});
  if (mode == experiments::DeformMode::isotropic) {
    experiments::IsotropicSetup s;
    s.edge_speed = speed;
    s.model = choice.config;
    s.dt_fraction = o.model.dt_fraction;
    experiments::ProbeSetup p;
    p.max_strain = max_strain;
    p.modulus_strain = quantity(o.modulus_strain, units::dim::dimensionless, "--modulus-strain");
    require_in_range("--modulus-strain", p.modulus_strain, 0.0, p.max_strain, "", false, true);
    p.smoothing_strain = quantity(o.smoothing_strain, units::dim::dimensionless, "--smoothing-strain");
    require_in_range("--smoothing-strain", p.smoothing_strain, 0.0, p.max_strain, "", true, false);
    p.sample_steps = o.sample_steps;
    s.sample_steps = 200;
    FrameOutputs frames(o);
    const auto r = experiments::probe(*engine, snap, p, s, frames.hooks, "");
    frames.finish(o, "isotropic");
    if (!o.output.empty()) {
      std::ostringstream comment;
      comment.precision(10);
      comment << "dustcake tensile " << o.file << ": expansion from phi " << r.filling_factor << " at edge speed "
              << r.edge_speed << " m/s, " << r.sample_steps << " steps per sample";
      io::write_file_atomic(o.output, experiments::probe_csv(r, comment.str()));
    }
    if (o.json) {
      Json j = experiments::probe_json(r);
      j["grains"] = static_cast<unsigned long>(snap.size());
      j["mode"] = experiments::to_string(mode);
      frames.json(o, j);
      merge_json(j, engine_keys);
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "tensile: " << snap.size() << " grains, phi " << format_number(r.filling_factor) << ", P0 "
                << format_number(r.pressure) << " Pa: K " << format_number(r.bulk_modulus) << " +- "
                << format_number(r.bulk_modulus_sigma) << " Pa, T " << format_number(r.tensile_strength)
                << " Pa at strain " << format_number(r.tensile_strain) << " (" << r.steps << " steps, "
                << r.stop_reason << ")\n";
    }
    return;
  }
  experiments::StrengthSetup s;
  s.mode = mode;
  s.axis = parse_axis(o.axis);
  s.edge_speed = speed;
  s.max_strain = max_strain;
  s.stress_fraction = quantity(o.stress_fraction, units::dim::dimensionless, "--stress-fraction");
  s.min_strain = quantity(o.min_strain, units::dim::dimensionless, "--min-strain");
  require_in_range("--min-strain", s.min_strain, 0.0, max_strain, "", true, false);
  s.sample_steps = o.sample_steps;
  s.model = choice.config;
  s.dt_fraction = o.model.dt_fraction;
  FrameOutputs frames(o);
  const auto r = experiments::strength(*engine, snap, s, frames.hooks, "");
  frames.finish(o, experiments::to_string(mode));
  if (!o.output.empty()) {
    std::ostringstream comment;
    comment.precision(10);
    comment << "dustcake tensile --mode " << experiments::to_string(mode) << " " << o.file << ": axis " << o.axis
            << ", edge speed " << speed << " m/s, " << r.plan.sample_steps << " steps per sample; stresses compressive "
            << "positive, response = the tensile stress conjugate to the deformation";
    io::write_file_atomic(o.output, experiments::strength_csv(r, comment.str()));
  }
  if (o.json) {
    Json j = experiments::strength_json(r);
    j["grains"] = static_cast<unsigned long>(snap.size());
    frames.json(o, j);
    merge_json(j, engine_keys);
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "tensile --mode " << experiments::to_string(mode) << ": " << snap.size() << " grains, phi "
              << format_number(r.record.filling_factor) << ": peak " << format_number(r.peak_stress) << " Pa at strain "
              << format_number(r.peak_strain) << (r.peak_passed ? "" : " (still rising: a lower bound)") << ", modulus "
              << format_number(r.modulus) << " Pa (" << r.record.steps << " steps, " << r.record.stop_reason << ")\n";
  }
}

}  // namespace

void setup_tensile(CLI::App& app) {
  auto o = std::make_shared<TensileCli>();
  auto* cmd = app.add_subcommand(
      "tensile", "Pull a periodic snapshot apart: isotropic (bulk modulus, tensile strength), uniaxial or shear");
  cmd->add_option("SNAPSHOT", o->file, "Periodic aggregate (x, y, z periodic: compress --periodic --snapshot or "
                                       "--probe-phi files, periodic lattices)")
      ->required();
  cmd->add_option("--output,-o", o->output, "Write the curve (isotropic: P(strain); else the stress diagonal) as CSV");
  cmd->add_option("--mode", o->mode, "isotropic (expansion probe), uniaxial (one axis stretched, the others fixed) or "
                                     "shear (pure shear: --axis stretched, the next axis shrunk, volume kept); moduli (K, G, M from +/- "
                                     "small-amplitude probes, with the halved-amplitude-and-rate check); relaxation (a step or "
                                     "oscillatory strain held, K(t) and G(t) against a held control, the dissipation per "
                                     "channel and the contacts that slipped; embedded engine)")
      ->capture_default_str();
  cmd->add_option("--min-strain", o->min_strain,
                  "uniaxial/shear: seek the peak (and apply --stress-fraction) only from this strain on (0 = from the start)")
      ->capture_default_str();
  cmd->add_option("--amplitude", o->amplitude, "moduli: linear strain of each +/- probe")->capture_default_str();
  cmd->add_option("--strain-rate", o->strain_rate, "moduli: strain rate of the probes [1/s]")->capture_default_str();
  cmd->add_option("--amplitudes", o->amplitudes, "relaxation: the step strains, comma-separated (a +/- pair each)")
      ->capture_default_str();
  cmd->add_option("--relaxation-modes", o->relax_modes, "relaxation: bulk and/or shear, comma-separated")
      ->capture_default_str();
  cmd->add_option("--rise-time", o->rise_time, "relaxation: the ramp of the step")->capture_default_str();
  cmd->add_option("--hold-time", o->hold_time, "relaxation: the run after the ramp (with --period: the whole run)")
      ->capture_default_str();
  cmd->add_option("--period", o->period, "relaxation: > 0: an oscillatory strain of this period instead of a step "
                                         "(storage and loss moduli over the periods after the first)")
      ->capture_default_str();
  cmd->add_option("--settle-time", o->settle_time, "relaxation: hold the box this long before the fork (a snapshot "
                                                   "released from rest rings)")
      ->capture_default_str();
  cmd->add_option("--samples-per-decade", o->samples_per_decade, "relaxation: of the logarithmic time grid")
      ->capture_default_str();
  cmd->add_flag("--no-slips", o->no_slips, "relaxation: do not count the contacts that slipped (faster)");
  cmd->add_flag("--no-convergence", o->no_convergence, "moduli: skip the repeat with amplitude and rate halved");
  cmd->add_option("--axis", o->axis, "uniaxial/shear: the stretched axis (x, y, z)")->capture_default_str();
  cmd->add_option("--speed", o->speed, "Speed of the moving edges (mean-edge units; strain rate = speed / edge)")
      ->capture_default_str();
  cmd->add_option("--max-strain", o->max_strain, "Stop at this linear strain (isotropic: of the mean edge)")
      ->capture_default_str();
  cmd->add_option("--stress-fraction", o->stress_fraction,
                  "uniaxial/shear: also stop when the tensile stress fell below this fraction of its peak (0 = off)")
      ->capture_default_str();
  cmd->add_option("--modulus-strain", o->modulus_strain, "isotropic: fit the bulk modulus over the first this much strain")
      ->capture_default_str();
  cmd->add_option("--smoothing-strain", o->smoothing_strain,
                  "isotropic: T = maximum of -P averaged over this strain window (0 = raw samples)")
      ->capture_default_str();
  cmd->add_option("--sample-steps", o->sample_steps,
                  "Steps per sample (stresses averaged over them); 0 = automatic (isotropic: 20 samples over "
                  "--modulus-strain, at most 200; else 200 samples up to --max-strain, at most 200 steps)")
      ->capture_default_str();
  cmd->add_option("--snapshot", o->snapshot,
                  "Write the final state (the grains where the run stopped) as a periodic aggregate snapshot (.h5: "
                  "`dustcake wave`, `tensile`, `aggregate stats` read it); not with --mode moduli");
  cmd->add_option("--trajectory", o->trajectory,
                  "Viewer frames with per-grain coordination: the start, every --frame-every samples and the final "
                  "state; .xyz/.extxyz (extended XYZ, OVITO) or .pvd (ParaView collection of .vtp frames)");
  cmd->add_option("--frame-every", o->frame_every, "Samples between --trajectory frames")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  o->model.bind(cmd);
  o->engine.bind(cmd);
  cmd->callback([o] { run_tensile(*o); });
}

}  // namespace dustcake::cli
