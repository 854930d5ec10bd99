// `dustcake wave AGGREGATE... --force F`: push a cake from one side and time each grain's response
// (PD08 sec. 4.3.2; docs/experiments.md "Sound speed in an aggregate"). Several files (e.g. compression
// snapshots) give the sound speed versus filling factor. Attaches to the `wave` group of cmd_wave.cpp
// (`wave chain` keeps working).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "dustcake/aggregate/view.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/aggregate/stats.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/report.hpp"
#include "dustcake/experiments/wave.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/plot.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct WaveAggOptions {
  std::vector<std::string> files;
  std::vector<std::string> forces{"5e-8N"};
  std::string direction = "z", push_depth, criterion = "displacement", threshold, duration;
  double far_fraction = 0.1, rolling_multiplier = 1;
  std::string csv, plot, plot_speeds;
  std::string trajectory;  ///< viewer frames, one per run: .xyz/.extxyz or .pvd
  bool json = false, control = false;
  ModelOptions model;
  EngineOptions engine;
};

Eigen::Vector3d parse_direction(const std::string& s) {
  if (s == "x" || s == "+x") return Eigen::Vector3d::UnitX();
  if (s == "y" || s == "+y") return Eigen::Vector3d::UnitY();
  if (s == "z" || s == "+z") return Eigen::Vector3d::UnitZ();
  if (s == "-x") return -Eigen::Vector3d::UnitX();
  if (s == "-y") return -Eigen::Vector3d::UnitY();
  if (s == "-z") return -Eigen::Vector3d::UnitZ();
  throw InputError("--direction", s, "x, y, z, -x, -y or -z (the push direction)");
}

double cake_filling_factor(const aggregate::Aggregate& a) {
  const std::string p = a.provenance_value("snapshot_filling_factor");
  if (!p.empty()) return std::stod(p);
  return aggregate::compute_stats(a).filling_factor;
}

void run_wave_aggregate(WaveAggOptions& o) {
  {
    Files f;
    for (const auto& x : o.files) f.in("AGGREGATE", x);
    f.out("--csv", o.csv).out("--plot", o.plot).out("--plot-speeds", o.plot_speeds).out("--trajectory", o.trajectory);
    f.out_dir("--lammps-dir", o.engine.lammps_dir).check();
    check_trajectory_path("--trajectory", o.trajectory);
  }
  experiments::WaveSetup s;
  s.direction = parse_direction(o.direction);
  if (!o.push_depth.empty()) s.push_depth = quantity(o.push_depth, units::dim::length, "--push-depth");
  s.criterion = experiments::parse_response(o.criterion);
  if (!o.threshold.empty())
    s.threshold = quantity(o.threshold, s.criterion == experiments::Response::displacement ? units::dim::length
                                                                                          : units::dim::velocity,
                           "--threshold");
  if (!o.duration.empty()) s.duration = quantity(o.duration, units::dim::time, "--duration");
  s.far_fraction = o.far_fraction;
  s.rolling_multiplier = o.rolling_multiplier;
  s.dt_fraction = o.model.dt_fraction;
  if (o.control && s.direction != Eigen::Vector3d::UnitZ())
    throw InputError("--direction", o.direction, "z with --control (a periodic snapshot opened along z, pushed along +z)");
  if (o.forces.empty()) throw InputError("--force", "(none)", "one or more forces with unit, e.g. 5e-8N");
  std::vector<double> forces;
  for (const auto& f : o.forces) forces.push_back(quantity(f, units::dim::force, "--force"));
  std::unique_ptr<aggregate::Trajectory> traj;
  if (!o.trajectory.empty()) traj = std::make_unique<aggregate::Trajectory>(o.trajectory);
  std::vector<aggregate::Aggregate> cakes;
  for (const auto& file : o.files) cakes.push_back(aggregate::read_aggregate(file));
  const auto engine = o.engine.make(o.csv, "wave");
  // The model for each cake's material (the preset's asperities need a calibrated material), as the engine runs it.
  std::vector<experiments::ModelChoice> choices;
  for (const auto& agg : cakes)
    choices.push_back(experiments::choose_model(*engine, o.model.config(agg.materials), o.model.explicit_kinds()));
  Json out = Json::object();
  out["command"] = "wave AGGREGATE";
  out["criterion"] = experiments::to_string(s.criterion);
  out["model"] = experiments::model_json(choices.front().config, s.dt_fraction, o.model.preset);
  out["rolling_multiplier"] = s.rolling_multiplier;
  merge_json(out, o.engine.json(*engine, choices.front().not_mapped(), {}));
  int run_no = 0;
  Json runs = Json::array();
  std::string csv = experiments::wave_csv_header();
  io::PlotSpec spec;
  spec.title = "Sound speed versus distance from the pushed side";
  spec.xlabel = "distance [m]";
  spec.ylabel = "distance / response time [m/s]";
  spec.logy = true;
  Json curve = Json::array();
  std::vector<io::Series> by_force(forces.size());
  for (std::size_t k = 0; k < forces.size(); ++k) {
    by_force[k].label = "measured far-end speed, F = " + format_number(forces[k]) + " N";
    by_force[k].markers = true;
  }
  experiments::ReferenceSpeeds ref_last;
  for (std::size_t kf = 0; kf < o.files.size(); ++kf) {
    const auto& file = o.files[kf];
    auto agg = cakes[kf];
    s.model = choices[kf].config;
    const double phi = cake_filling_factor(agg);
    if (o.control && !agg.periodic[2])
      throw InputError("AGGREGATE", file, "a snapshot periodic along z with --control (compress --periodic --snapshot)");
    for (int d = 0; d < 3 && !o.control; ++d)
      if (agg.periodic[static_cast<std::size_t>(d)] && s.direction[d] != 0.0) {
        // A periodic snapshot (compress --periodic --snapshot): a slab open along the push axis, periodic across.
        agg = experiments::open_slab(agg, d);
        if (!o.json) std::cerr << file << ": periodic along the push axis; opened into a slab (contacts across the boundary cut)\n";
      }
    for (std::size_t k = 0; k < forces.size(); ++k) {
      const double F = forces[k];
      s.force = F;
      const std::string run = "run" + std::to_string(run_no++);
      experiments::PulseResult pulse;
      if (o.control) {
        experiments::PulseSetup ps;
        ps.wave = s;
        pulse = experiments::measure_pulse(*engine, agg, ps, run);
      }
      const auto r = o.control ? pulse.wave : experiments::wave(*engine, agg, s, run);
      if (traj) {
        // One frame per run: the cake as pushed, with each grain's response time [s] (-1: pushed, isolated or no
        // response) and its distance from the pushed side [m]; the viewer adds the coordination.
        aggregate::GrainFields fields;
        std::vector<double> t(agg.size(), -1.0), dist(agg.size(), 0.0);
        for (const auto& g : r.grains) {
          t[static_cast<std::size_t>(g.index)] = g.time;
          dist[static_cast<std::size_t>(g.index)] = g.distance;
        }
        fields.scalars = {{"response_time", t}, {"distance", dist}};
        traj->add(agg, fields);
      }
      const auto ref = experiments::reference_speeds(find_material(agg.materials.front()), r.monomer_radius,
                                                     s.model.pair_options);
      Json j = experiments::wave_run_json(file, agg.size(), phi, F, r, ref);
      if (o.control) merge_json(j, experiments::pulse_json(pulse));
      merge_json(j, o.engine.run_json(*engine, run));
      io::Series ser;
      ser.label = file + ", F = " + format_number(F) + " N";
      ser.markers = true;
      for (const auto& b : r.profile)
        if (b.grains) {
          ser.x.push_back(b.distance);
          ser.y.push_back(b.mean_speed);
        }
      spec.series.push_back(ser);
      csv += experiments::wave_csv_rows(file, F, r);
      by_force[k].x.push_back(phi);
      by_force[k].y.push_back(r.far_mean_speed);
      ref_last = ref;
      Json c = Json::object();
      c["filling_factor"] = phi;
      c["force_N"] = F;
      c["far_mean_speed_m_per_s"] = r.far_mean_speed;
      curve.push_back(c);
      runs.push_back(j);
      if (!o.json && o.control)
        std::cout << file << " (" << agg.size() << " grains, phi " << format_number(phi) << "), F = " << format_number(F)
                  << " N, paired zero-push control: "
                  << (pulse.measured ? "pulse speed " + format_number(pulse.speed) + " +- " + format_number(pulse.speed_sigma) +
                                           " m/s (time of flight over " + std::to_string(pulse.bins_arrived - pulse.outliers) + " depth bins, " +
                                           std::to_string(pulse.outliers) + " off the line)"
                                     : "no pulse speed (" + pulse.note + ")")
                  << "; " << r.responded << "/" << r.grains.size() << " grains reached by the pushed signal (chain "
                  << format_number(ref.chain) << " m/s analytic)\n";
      else if (!o.json)
        std::cout << file << " (" << agg.size() << " grains, phi " << format_number(phi) << "), F = " << format_number(F)
                  << " N: far-end mean speed " << format_number(r.far_mean_speed) << " m/s, front fit "
                  << format_number(r.front_speed) << " m/s (" << r.responded << "/" << r.grains.size()
                  << " grains responded; rolling " << format_number(ref.rolling) << " m/s, chain "
                  << format_number(ref.chain) << " m/s analytic)\n";
    }
  }
  const double c_roll_ref = ref_last.rolling, c_chain_ref = ref_last.chain;
  out["runs"] = runs;
  out["speed_vs_filling_factor"] = curve;
  if (!o.csv.empty()) io::write_file_atomic(o.csv, csv);
  if (traj) traj->finish();
  if (!o.plot.empty()) io::write_svg(spec, o.plot);
  if (!o.plot_speeds.empty()) {
    // The three-speed picture (PD08 conclusions): analytic rolling and chain speeds against the measured ones.
    io::PlotSpec p;
    p.title = "Sound speeds: rolling (analytic), aggregates (measured), chain (analytic)";
    p.xlabel = "filling factor";
    p.ylabel = "sound speed [m/s]";
    p.logy = true;
    p.xmin = 0.0;
    p.xmax = 0.75;
    io::Series roll, chain;
    roll.label = "rolling, PD08 eq. 4.33 (6 pi gamma, n -> inf): " + format_number(c_roll_ref) + " m/s";
    chain.label = "chain, PD08 eq. 4.29 (n -> inf): " + format_number(c_chain_ref) + " m/s";
    roll.dashed = chain.dashed = true;
    roll.x = chain.x = {0.0, 0.75};
    roll.y = {c_roll_ref, c_roll_ref};
    chain.y = {c_chain_ref, c_chain_ref};
    p.series = {roll, chain};
    for (auto& b : by_force) p.series.push_back(b);
    io::write_svg(p, o.plot_speeds);
  }
  if (o.json) std::cout << out.dump() << "\n";
}
}  // namespace

void setup_wave_aggregate(CLI::App* wave) {
  auto o = std::make_shared<WaveAggOptions>();
  wave->require_subcommand(0, 1);  // `wave chain ...` or `wave AGGREGATE...`
  wave->add_option("AGGREGATE", o->files,
                   "Cake file(s) (.h5/.xyz) to push (several, e.g. compression snapshots: sound speed vs filling factor)");
  wave->add_option("--force", o->forces, "Total push force(s) with unit (PD08: 5e-8N and 5e-6N)")
      ->delimiter(',')
      ->capture_default_str();
  wave->add_option("--direction", o->direction, "Push direction: x, y, z, -x, -y, -z")->capture_default_str();
  wave->add_option("--push-depth", o->push_depth, "Thickness of the pushed layer (default r0)");
  wave->add_option("--criterion", o->criterion, "Response: displacement (> threshold) or velocity (> threshold)")
      ->capture_default_str();
  wave->add_option("--threshold", o->threshold, "Response threshold with unit (default 0.1nm ~ delta0/2, or 1mm/s for velocity)");
  wave->add_option("--duration", o->duration, "Simulated time (default: until every grain responded)");
  wave->add_option("--far-fraction", o->far_fraction, "Far end: this last fraction of the extent")->capture_default_str();
  wave->add_option("--rolling-multiplier", o->rolling_multiplier, "Extra factor on the rolling stiffness (blocked rolling: e.g. 100)")
      ->capture_default_str();
  wave->add_option("--csv", o->csv, "Per-grain response times as CSV");
  wave->add_option("--trajectory", o->trajectory,
                   "Viewer frames, one per run (file x force): each grain's response_time [s] (-1: none) and "
                   "distance [m], with its coordination; .xyz/.extxyz (OVITO) or .pvd (ParaView)");
  wave->add_option("--plot", o->plot, "SVG plot of speed versus distance");
  wave->add_option("--plot-speeds", o->plot_speeds,
                   "SVG of the far-end speed versus filling factor with the analytic rolling and chain speeds");
  wave->add_flag("--control", o->control,
                 "Periodic snapshots: the pulse speed with a paired zero-push control (the arrival on the pushed signal, "
                 "time of flight over depth bins; embedded engine)");
  wave->add_flag("--json", o->json, "Print JSON (SI units)");
  o->model.bind(wave);
  o->engine.bind(wave);
  wave->callback([o, wave] {
    if (!wave->get_subcommands().empty()) return;  // `wave chain` ran
    if (o->files.empty()) throw InputError("wave", "(nothing)", "a subcommand (chain) or AGGREGATE file(s) with --force");
    run_wave_aggregate(*o);
  });
}

}  // namespace dustcake::cli
