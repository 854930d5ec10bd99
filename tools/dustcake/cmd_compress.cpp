// `dustcake compress`: the PD08 compression of a cake between two walls (docs/experiments.md).
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/tangential.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/compress.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/plot.hpp"
#include "dustcake/experiments/common.hpp"
#include "experiment_cli.hpp"
#include "engine_options.hpp"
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
  ModelOptions model;
  EngineOptions engine;
};

Json summary_json(const experiments::Compression& c) {
  Json j = Json::object();
  const auto& s = c.setup();
  j["grains"] = static_cast<unsigned long>(c.grains());
  j["walls"] = experiments::to_string(s.walls);
  j["wall_speed_m_per_s"] = s.wall_speed;
  j["wall_radius_m"] = s.wall_radius;
  j["area_mode"] = experiments::to_string(s.area);
  j["pressure_from"] = s.mean_pressure ? "mean" : "max-filter";
  j["filter_steps"] = s.filter_steps;
  j["model"] = nbody::ContactModel(s.model).describe();
  j["dt_s"] = c.system().dt();
  j["steps"] = c.steps();
  j["simulated_time_s"] = c.system().time();
  j["monomer_radius_m"] = c.monomer_radius();
  j["inner_radius_m"] = c.inner_radius();
  j["initial_height_m"] = c.initial_height();
  j["initial_area_m2"] = c.initial_area();
  j["stop_reason"] = c.stop_reason();
  const auto& v = c.samples();
  if (!v.empty()) {
    j["filling_factor_initial"] = v.front().filling_factor;
    j["filling_factor_final"] = v.back().filling_factor;
    double pmax = 0;
    for (const auto& x : v) pmax = std::max(pmax, x.pressure);
    j["pressure_max_Pa"] = pmax;
    j["cross_section_growth_hull"] = v.back().growth_hull;
    j["cross_section_growth_gyration"] = v.back().growth_gyration;
  }
  Json curve = Json::array();
  for (const auto& x : v) {
    Json p = Json::object();
    p["pressure_Pa"] = x.pressure;
    p["filling_factor"] = x.filling_factor;
    p["filling_factor_error"] = x.filling_factor_error;
    p["pressure_mean_Pa"] = x.pressure_mean;
    p["cross_section_growth"] = x.growth_hull;
    curve.push_back(p);
  }
  j["curve"] = curve;
  return j;
}

void plot_curve(const experiments::Compression& c, const std::string& path) {
  io::PlotSpec spec;
  spec.title = "Compression: " + std::to_string(c.grains()) + " grains, " + experiments::to_string(c.setup().walls) +
               " walls, " + format_number(c.setup().wall_speed) + " m/s";
  spec.xlabel = "pressure P [Pa]";
  spec.ylabel = "filling factor (inner cylinder)";
  spec.logx = true;
  io::Series filt, mean;
  filt.label = "P (max-of-" + std::to_string(c.setup().filter_steps) + " filter)";
  filt.line = false;
  filt.markers = true;
  mean.label = "P (interval mean)";
  for (const auto& s : c.samples()) {
    filt.x.push_back(s.pressure);
    filt.y.push_back(s.filling_factor);
    filt.y_lo.push_back(std::min(s.filling_factor, s.filling_factor_narrow));
    filt.y_hi.push_back(std::max(s.filling_factor, s.filling_factor_narrow));
    mean.x.push_back(s.pressure_mean);
    mean.y.push_back(s.filling_factor);
  }
  spec.series = {filt, mean};
  io::write_svg(spec, path);
}

std::string isotropic_csv(const experiments::IsotropicResult& r, double edge_speed, const std::string& note = "") {
  std::ostringstream csv;
  csv.precision(10);
  csv << "# dustcake compress --periodic: " << r.grains << " grains, edge speed " << edge_speed << " m/s, dt " << r.dt
      << " s, virial pressure" << note << "\n";
  csv << "time_s,edge_m,volume_m3,pressure_Pa,filling_factor,coordination\n";
  for (const auto& x : r.samples)
    csv << x.time << "," << x.edge << "," << x.volume << "," << x.pressure << "," << x.filling_factor << ","
        << x.coordination << "\n";
  return csv.str();
}

/// SVG of the periodic-box phi(P) curve (both engines).
void plot_isotropic(const experiments::IsotropicResult& r, double edge_speed, const std::string& title, const std::string& path) {
  io::PlotSpec spec;
  spec.title = title + ": " + std::to_string(r.grains) + " grains";
  spec.xlabel = "pressure P [Pa]";
  spec.ylabel = "filling factor";
  spec.logx = true;
  io::Series ser;
  ser.label = "edge speed " + format_number(edge_speed) + " m/s";
  for (const auto& x : r.samples) {
    ser.x.push_back(x.pressure);
    ser.y.push_back(x.filling_factor);
  }
  spec.series = {ser};
  io::write_svg(spec, path);
}

/// The JSON summary keys common to both engines, with the `curve` [{pressure_Pa, filling_factor, coordination}].
Json isotropic_json(const experiments::IsotropicResult& r, double edge_speed) {
  Json j = Json::object();
  j["mode"] = "periodic";
  j["grains"] = static_cast<unsigned long>(r.grains);
  j["edge_speed_m_per_s"] = edge_speed;
  j["dt_s"] = r.dt;
  j["steps"] = r.steps;
  j["stop_reason"] = r.stop_reason;
  Json curve = Json::array();
  for (const auto& x : r.samples) {
    Json p = Json::object();
    p["pressure_Pa"] = x.pressure;
    p["filling_factor"] = x.filling_factor;
    p["coordination"] = x.coordination;
    curve.push_back(p);
  }
  j["curve"] = curve;
  return j;
}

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

void run_isotropic_lammps(const CompressCli& o) {
  if (o.file.empty()) throw InputError("AGGREGATE", "(none)", "an aggregate file (.h5 or .xyz)");
  if (!o.resume.empty()) throw InputError("--resume", o.resume, "not with --engine lammps (LAMMPS runs are not checkpointed)");
  if (!o.checkpoint.empty()) throw InputError("--checkpoint", o.checkpoint, "not with --engine lammps");
  if (!o.log.empty()) throw InputError("--log", o.log, "not with --engine lammps (LAMMPS writes its own log.lammps)");
  if (!o.snapshots.empty()) throw InputError("--snapshot", "(given)", "not with --engine lammps");
  if (!o.probe_phi.empty()) throw InputError("--probe-phi", "(given)", "not with --engine lammps (probes run on the embedded engine)");
  experiments::IsotropicSetup s;
  s.edge_speed = quantity(o.speed, units::dim::velocity, "--speed");
  s.max_pressure = quantity(o.max_pressure, units::dim::pressure, "--max-pressure");
  s.max_filling_factor = quantity(o.max_filling_factor, units::dim::dimensionless, "--max-filling-factor");
  if (!o.max_time.empty()) s.max_time = quantity(o.max_time, units::dim::time, "--max-time");
  s.model = o.model.config();
  s.dt_fraction = o.model.dt_fraction;
  const auto agg = aggregate::read_aggregate(o.file);
  const Json not_mapped = EngineOptions::check_model(o.model, s.model, s.model);
  const std::string dir = o.engine.dir(o.output, "compress");
  const auto r = lammps::run_isotropic(agg, s, o.engine.run_options(), dir);
  io::write_file_atomic(o.output, isotropic_csv(r, s.edge_speed, ", engine lammps (coordination: overlapping pairs, compute contact/atom)"));
  if (!o.plot.empty()) plot_isotropic(r, s.edge_speed, "Isotropic compression on LAMMPS (periodic box, virial pressure)", o.plot);
  if (o.json) {
    Json j = isotropic_json(r, s.edge_speed);
    o.engine.add_json(j, dir, not_mapped, {});
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "compress --periodic --engine lammps: " << r.grains << " grains, " << r.steps << " steps, "
              << r.samples.size() << " samples -> " << o.output << " (" << r.stop_reason << ")\n";
  }
}

void run_isotropic_cli(const CompressCli& o, const experiments::Checkpoint* resume) {
  std::unique_ptr<experiments::IsotropicRun> run;
  if (resume) {
    run = std::make_unique<experiments::IsotropicRun>(*resume);
  } else {
    if (o.file.empty()) throw InputError("AGGREGATE", "(none)", "an aggregate file (.h5 or .xyz), or --resume CHECKPOINT");
    experiments::IsotropicSetup s;
    s.edge_speed = quantity(o.speed, units::dim::velocity, "--speed");
    s.max_pressure = quantity(o.max_pressure, units::dim::pressure, "--max-pressure");
    s.max_filling_factor = quantity(o.max_filling_factor, units::dim::dimensionless, "--max-filling-factor");
    if (!o.max_time.empty()) s.max_time = quantity(o.max_time, units::dim::time, "--max-time");
    s.model = o.model.config();
    s.dt_fraction = o.model.dt_fraction;
    s.probe_phi = o.probe_phi;
    s.snapshot_phi = o.snapshots;
    if (!o.probe_speed.empty()) s.probe.edge_speed = quantity(o.probe_speed, units::dim::velocity, "--probe-speed");
    s.probe.max_strain = quantity(o.probe_strain, units::dim::dimensionless, "--probe-strain");
    s.probe.modulus_strain = quantity(o.modulus_strain, units::dim::dimensionless, "--modulus-strain");
    s.probe.smoothing_strain = quantity(o.smoothing_strain, units::dim::dimensionless, "--smoothing-strain");
    const auto agg = aggregate::read_aggregate(o.file);
    run = std::make_unique<experiments::IsotropicRun>(agg, s);
  }
  const auto& s = run->setup();
  std::unique_ptr<std::ofstream> log;
  if (!o.log.empty()) {
    log = std::make_unique<std::ofstream>(o.log, resume ? std::ios::app : std::ios::trunc);
    if (!*log) throw IoError("cannot open --log file " + o.log);
    log->precision(10);
    if (!resume) *log << "time_s,edge_m,volume_m3,pressure_Pa,filling_factor,coordination\n";
  }
  run->on_sample = [&log](const experiments::IsotropicSample& x) {
    if (!log) return;
    *log << x.time << "," << x.edge << "," << x.volume << "," << x.pressure << "," << x.filling_factor << ","
         << x.coordination << "\n";
    log->flush();
  };
  const std::string snap_prefix = o.snapshot_prefix.empty() ? o.output + ".phi" : o.snapshot_prefix;
  run->on_snapshot = [&](const experiments::IsotropicSnapshot& x) {
    const std::string name = snap_prefix + fixed3(x.filling_factor) + ".h5";
    aggregate::write_hdf5(x.cake, name);
    if (!o.quiet && !o.json) std::cerr << "snapshot phi = " << x.filling_factor << " -> " << name << "\n";
  };
  experiments::RunControl rc;
  rc.checkpoint_path = o.checkpoint;
  rc.checkpoint_steps = o.checkpoint_every;
  rc.checkpoint_seconds = o.checkpoint.empty() ? 0 : o.checkpoint_seconds;
  rc.progress = !o.quiet;
  rc.stop_after_steps = o.stop_after;
  experiments::run(*run, rc);
  const auto& r = run->result();
  io::write_file_atomic(o.output, isotropic_csv(r, s.edge_speed));
  // Probe curves and their start states (all probes so far, also those restored from a checkpoint).
  const std::string probe_prefix = output_stem(o.output) + ".probe";
  for (const auto& p : r.probes) {
    std::ostringstream csv;
    csv.precision(10);
    csv << "# dustcake compress --periodic probe: expansion from phi " << p.filling_factor << " (P " << p.pressure
        << " Pa) at edge speed " << p.edge_speed << " m/s, " << p.sample_steps << " steps per sample; K "
        << p.bulk_modulus << " +- " << p.bulk_modulus_sigma << " Pa, T " << p.tensile_strength << " Pa\n";
    csv << "time_s,edge_m,strain,volume_m3,pressure_Pa,filling_factor,coordination\n";
    for (const auto& x : p.curve)
      csv << x.time << "," << x.edge << "," << x.strain << "," << x.volume << "," << x.pressure << ","
          << x.filling_factor << "," << x.coordination << "\n";
    io::write_file_atomic(probe_prefix + fixed3(p.filling_factor) + ".csv", csv.str());
    aggregate::write_hdf5(p.snapshot, probe_prefix + fixed3(p.filling_factor) + ".h5");
  }
  if (!o.plot.empty()) plot_isotropic(r, s.edge_speed, "Isotropic compression (periodic box, virial pressure)", o.plot);
  if (o.json) {
    Json j = isotropic_json(r, s.edge_speed);
    j["initial_filling_factor"] = r.initial_filling_factor;
    j["complete"] = run->done();
    Json probes = Json::array();
    for (const auto& p : r.probes) probes.push_back(probe_json(p));
    j["probes"] = probes;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "compress --periodic: " << r.grains << " grains, " << r.steps << " steps, " << r.samples.size()
              << " samples -> " << o.output << " ("
              << (run->done() ? r.stop_reason : "stopped early (resume with --resume " + o.checkpoint + ")") << ")\n";
    for (const auto& p : r.probes)
      std::cout << "  probe phi " << format_number(p.filling_factor) << ": K " << format_number(p.bulk_modulus) << " +- "
                << format_number(p.bulk_modulus_sigma) << " Pa, T " << format_number(p.tensile_strength)
                << " Pa at strain " << format_number(p.tensile_strain) << " -> " << probe_prefix
                << fixed3(p.filling_factor) << ".csv\n";
  }
  if (run->done() && r.probes.size() < s.probe_phi.size() && !o.quiet)
    std::cerr << "warning: the run stopped (" << r.stop_reason << ") before reaching --probe-phi "
              << format_number(s.probe_phi[r.probes.size()]) << "\n";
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
  s.model = o.model.config();
  s.dt_fraction = o.model.dt_fraction;
  return s;
}

void run_walls_lammps(const CompressCli& o) {
  if (!o.resume.empty()) throw InputError("--resume", o.resume, "not with --engine lammps (LAMMPS runs are not checkpointed)");
  if (!o.checkpoint.empty()) throw InputError("--checkpoint", o.checkpoint, "not with --engine lammps");
  if (o.file.empty()) throw InputError("AGGREGATE", "(none)", "an aggregate file (.h5 or .xyz)");
  experiments::CompressSetup s = wall_setup(o);
  if (s.walls != experiments::WallKind::grains)
    throw InputError("--walls", o.walls, "grains with --engine lammps (fix wall/gran's JKR contacts never break in "
                                         "LAMMPS 29 Sep 2021, trap 11)");
  const Json not_mapped = EngineOptions::check_model(o.model, s.model, s.model);
  const auto cake = aggregate::read_aggregate(o.file);
  const std::string dir = o.engine.dir(o.output, "compress");
  const auto r = lammps::run_compress(cake, s, o.engine.run_options(), dir);
  std::ostringstream comment;
  comment.precision(10);
  comment << "dustcake compress --engine lammps: " << r.info.grains << " grains, walls grains, speed " << s.wall_speed
          << " m/s, S0 " << r.info.initial_area << " m^2, inner radius " << r.info.inner_radius << " m, filter "
          << s.filter_steps << " steps, area " << experiments::to_string(s.area) << "; contacts counted as overlaps";
  io::write_file_atomic(o.output, experiments::compress_csv(r.samples, comment.str()));
  if (!o.h5.empty()) experiments::write_compress_hdf5(r.info, r.samples, o.h5, process_command_line());
  if (!o.plot.empty()) {
    io::PlotSpec spec;
    spec.title = "Compression on LAMMPS: " + std::to_string(r.info.grains) + " grains, " + format_number(s.wall_speed) + " m/s";
    spec.xlabel = "pressure P [Pa]";
    spec.ylabel = "filling factor (inner cylinder)";
    spec.logx = true;
    io::Series ser;
    ser.label = "P (max-of-" + std::to_string(s.filter_steps) + " filter)";
    for (const auto& x : r.samples) {
      ser.x.push_back(x.pressure);
      ser.y.push_back(x.filling_factor);
    }
    spec.series = {ser};
    io::write_svg(spec, o.plot);
  }
  if (o.json) {
    Json j = Json::object();
    j["grains"] = static_cast<unsigned long>(r.info.grains);
    j["walls"] = experiments::to_string(s.walls);
    j["wall_speed_m_per_s"] = s.wall_speed;
    j["wall_radius_m"] = s.wall_radius;
    j["area_mode"] = experiments::to_string(s.area);
    j["pressure_from"] = s.mean_pressure ? "mean" : "max-filter";
    j["filter_steps"] = s.filter_steps;
    j["model"] = r.info.model;
    j["dt_s"] = r.info.dt;
    j["steps"] = r.info.steps;
    j["simulated_time_s"] = static_cast<double>(r.info.steps) * r.info.dt;
    j["monomer_radius_m"] = r.info.monomer_radius;
    j["inner_radius_m"] = r.info.inner_radius;
    j["initial_height_m"] = r.info.initial_height;
    j["initial_area_m2"] = r.info.initial_area;
    j["stop_reason"] = r.info.stop_reason;
    o.engine.add_json(j, dir, not_mapped, {"checkpoints", "snapshots"});
    if (!r.samples.empty()) {
      j["filling_factor_initial"] = r.samples.front().filling_factor;
      j["filling_factor_final"] = r.samples.back().filling_factor;
      double pmax = 0;
      for (const auto& x : r.samples) pmax = std::max(pmax, x.pressure);
      j["pressure_max_Pa"] = pmax;
      j["cross_section_growth_hull"] = r.samples.back().growth_hull;
      j["cross_section_growth_gyration"] = r.samples.back().growth_gyration;
    }
    Json curve = Json::array();
    for (const auto& x : r.samples) {
      Json p = Json::object();
      p["pressure_Pa"] = x.pressure;
      p["filling_factor"] = x.filling_factor;
      p["filling_factor_error"] = x.filling_factor_error;
      p["pressure_mean_Pa"] = x.pressure_mean;
      p["cross_section_growth"] = x.growth_hull;
      curve.push_back(p);
    }
    j["curve"] = curve;
    j["complete"] = true;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "compress (LAMMPS, deck in " << dir << "): " << r.info.grains << " grains, " << r.info.steps
              << " steps (dt " << format_number(r.info.dt) << " s), " << r.samples.size() << " samples -> " << o.output
              << "\n  " << r.info.stop_reason << "\n";
  }
}

void run_compress(const CompressCli& o) {
  if (o.engine.lammps() && !o.resume.empty())
    throw InputError("--resume", o.resume, "not with --engine lammps (LAMMPS runs are not checkpointed)");
  std::optional<experiments::Checkpoint> ck;
  if (!o.resume.empty()) ck = experiments::read_checkpoint(o.resume);
  if (o.periodic && o.engine.lammps()) {
    run_isotropic_lammps(o);
    return;
  }
  if (o.periodic || (ck && ck->kind == "compress-periodic")) {
    run_isotropic_cli(o, ck ? &*ck : nullptr);
    return;
  }
  if (!o.probe_phi.empty()) throw InputError("--probe-phi", "(given)", "only with --periodic");
  if (o.engine.lammps()) {
    run_walls_lammps(o);
    return;
  }
  std::unique_ptr<experiments::Compression> c;
  if (ck) {
    c = std::make_unique<experiments::Compression>(*ck);
  } else {
    if (o.file.empty()) throw InputError("AGGREGATE", "(none)", "an aggregate file (.h5 or .xyz), or --resume CHECKPOINT");
    experiments::CompressSetup s = wall_setup(o);
    const auto cake = aggregate::read_aggregate(o.file);
    c = std::make_unique<experiments::Compression>(cake, s);
  }
  if (!o.snapshots.empty() || !o.snapshot_prefix.empty()) {
    const std::string prefix = o.snapshot_prefix.empty() ? o.output + ".phi" : o.snapshot_prefix;
    c->on_snapshot = [prefix, &o](const experiments::CompressSnapshot& s) {
      std::ostringstream name;
      name.precision(3);
      name << prefix << std::fixed << s.filling_factor << ".h5";
      aggregate::write_hdf5(s.cake, name.str());
      if (!o.quiet && !o.json) std::cerr << "snapshot phi = " << s.filling_factor << " -> " << name.str() << "\n";
    };
  }
  experiments::RunControl rc;
  rc.checkpoint_path = o.checkpoint;
  rc.checkpoint_steps = o.checkpoint_every;
  rc.checkpoint_seconds = o.checkpoint.empty() ? 0 : o.checkpoint_seconds;
  rc.progress = !o.quiet;
  rc.stop_after_steps = o.stop_after;
  experiments::run(*c, rc);
  io::write_file_atomic(o.output, experiments::compress_csv(*c));
  if (!o.h5.empty()) experiments::write_compress_hdf5(*c, o.h5, process_command_line());
  if (!o.plot.empty()) plot_curve(*c, o.plot);
  if (o.json) {
    Json j = summary_json(*c);
    j["complete"] = c->done();
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "compress: " << c->grains() << " grains, " << c->steps() << " steps (dt " << format_number(c->system().dt())
              << " s), " << c->samples().size() << " samples -> " << o.output << "\n";
    if (!c->samples().empty()) {
      const auto& a = c->samples().front();
      const auto& b = c->samples().back();
      std::cout << "  phi " << format_number(a.filling_factor) << " -> " << format_number(b.filling_factor)
                << ", P_mean up to " << format_number(b.pressure_mean) << " Pa, cross-section x"
                << format_number(b.growth_hull) << " (hull), x" << format_number(b.growth_gyration) << " (gyration)\n";
    }
    std::cout << "  " << (c->done() ? "finished: " + c->stop_reason() : "stopped early (resume with --resume " + o.checkpoint + ")")
              << "\n";
  }
}

}  // namespace

void setup_compress(CLI::App& app) {
  auto o = std::make_shared<CompressCli>();
  auto* cmd = app.add_subcommand("compress", "Compress a cake between two walls (PD08 sec. 4.3.1): phi(P) curve");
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
  cmd->add_option("--snapshot-prefix", o->snapshot_prefix, "Snapshot file prefix (default: OUTPUT.phi); files PREFIX<phi>.h5");
  cmd->add_option("--checkpoint", o->checkpoint, "Checkpoint file (HDF5, written atomically)");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "Checkpoint every N steps (0 = off)")->capture_default_str();
  cmd->add_option("--checkpoint-seconds", o->checkpoint_seconds, "Checkpoint every N seconds of wall clock")->capture_default_str();
  cmd->add_option("--resume", o->resume, "Continue the run saved in this checkpoint (AGGREGATE and set-up options are taken from it)");
  cmd->add_option("--stop-after", o->stop_after, "Stop after N steps of this call (writes the checkpoint; for tests)")->capture_default_str();
  o->model.bind(cmd, experiments::pd08_model());
  o->engine.bind(cmd);
  cmd->callback([o] { run_compress(*o); });
}

}  // namespace dustcake::cli
