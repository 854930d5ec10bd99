// `dustcake calibrate`: fit the rolling and sliding strength factors of a material so that its isotropic
// compression curve matches a target curve (library: tables/calibrate.hpp; docs/tables.md "Calibrating a
// material"). The CLI only checks the options, calls tables::calibrate and prints or writes the result.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_paths.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/tables/calibrate.hpp"
#include "dustcake/tables/initial.hpp"
#include "engine_options.hpp"
#include "experiment_cli.hpp"

namespace dustcake::cli {

namespace {

struct CalibrateCli {
  std::string material = "silica-pd08", radius, target, initial = "rbd", strain_rate, work_dir, write_material, name;
  std::vector<std::string> rolling_grid, sliding_grid;
  long grains = 64;
  int seeds = 2, refine = 2, threads = 2;
  std::uint64_t seed = 1;
  bool json = false, quiet = false;
  EngineOptions engine;
};

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::vector<double> factors(const std::vector<std::string>& text, const std::string& option) {
  std::vector<double> out;
  for (const auto& t : text) {
    const double v = quantity(t, units::dim::dimensionless, option);
    require_in_range(option, v, 0.01, 1e4, "", true, true);
    if (!out.empty() && !(v > out.back()))
      throw InputError(option, t, "> the previous value " + format_number(out.back()) + " (strictly increasing)");
    out.push_back(v);
  }
  return out;
}

/// A temporary directory removed when the command ends (the trial materials).
struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "dustcake-calibrate-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw IoError("calibrate: cannot create a temporary directory " + tmpl + ": " + std::strerror(errno));
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

void run_calibrate(CalibrateCli& o) {
  Files f;
  f.in("--target", o.target);
  if (o.material.find(".toml") != std::string::npos) f.in("--material", o.material);
  f.out("--write-material", o.write_material).out_dir("--work-dir", o.work_dir).out_dir("--lammps-dir", o.engine.lammps_dir);
  f.check();
  tables::CalibrationConfig c;
  c.material = o.material;
  const Material base = find_material(o.material);
  if (!o.radius.empty()) {
    c.radius = quantity(o.radius, units::dim::length, "--radius");
    require_in_range("--radius", c.radius, 1e-8, 1e-4, "m", true, true);
  }
  tables::check_initial_structure(o.initial);
  c.initial = o.initial;
  if (o.grains < 16 || o.grains > 100000) throw InputError("--grains", std::to_string(o.grains), "16 .. 1e5");
  c.grains = static_cast<std::size_t>(o.grains);
  if (o.seeds < 1 || o.seeds > 100) throw InputError("--seeds", std::to_string(o.seeds), "1 .. 100");
  c.seeds = o.seeds;
  c.seed = o.seed;
  if (o.refine < 0 || o.refine > 20) throw InputError("--refine", std::to_string(o.refine), "0 .. 20");
  c.refine = o.refine;
  if (o.threads < 1 || o.threads > 256) throw InputError("--threads", std::to_string(o.threads), "1 .. 256");
  c.threads = o.threads;
  if (!o.rolling_grid.empty()) c.rolling_grid = factors(o.rolling_grid, "--rolling-grid");
  if (!o.sliding_grid.empty()) c.sliding_grid = factors(o.sliding_grid, "--sliding-grid");
  if (!o.strain_rate.empty()) {
    c.strain_rate = quantity(o.strain_rate, units::Dimension{0, 0, -1}, "--strain-rate");
    require_in_range("--strain-rate", c.strain_rate, 0.0, 1e12, "/s");
  }
  if (!o.name.empty() && o.write_material.empty())
    throw InputError("--name", o.name, "only with --write-material (the name of the written material)");
  if (!o.target.empty() && !std::filesystem::is_regular_file(o.target))
    throw InputError("--target", o.target, "an existing CSV file with the columns phi and Sigma");
  const tables::CalibrationTarget target =
      o.target.empty() ? tables::default_calibration_target() : tables::calibration_target_from_csv(o.target);
  c.progress = !o.quiet;
  // One line per finished trial on stderr (a long run's log), besides the terminal's progress line.
  if (!o.quiet)
    c.on_trial = [](const tables::CalibrationTrial& t) {
      std::cerr << "calibrate: trial f_r " << format_number(t.rolling) << ", f_s " << format_number(t.sliding) << " ("
                << t.stage << "): sum ln^2 " << format_number(t.objective) << " over " << t.used << " target points\n";
    };
  c.command_line = process_command_line();
  std::unique_ptr<TempDir> tmp;
  if (o.work_dir.empty()) {
    tmp = std::make_unique<TempDir>();
    c.work_dir = tmp->path;
  } else {
    c.work_dir = o.work_dir;
  }
  const auto engine = o.engine.make("", "");
  const tables::CalibrationResult r = tables::calibrate(c, target, *engine);

  if (!o.write_material.empty()) {
    Material m = tables::calibrated_material(base, r.rolling, r.sliding, o.name.empty() ? base.name + "-calibrated" : o.name);
    std::ostringstream notes;
    notes << "Calibrated by `dustcake calibrate` (" << r.runs << " compressions of " << r.grains << " grains, " << r.seeds
          << " seeds from seed " << r.seed << ", initial " << r.initial << ", r0 = " << format_number(r.radius)
          << " m, strain rate " << format_number(r.strain_rate) << " /s) against " << r.target.name << ": f_r = "
          << format_number(r.rolling) << " +- " << format_number(r.rolling_sigma) << ", f_s = " << format_number(r.sliding)
          << " +- " << format_number(r.sliding_sigma) << ", rms ln residual " << format_number(r.rms_residual)
          << ". Command: " << r.command_line;
    m.notes = (base.notes.empty() ? "" : base.notes + " ") + notes.str();
    m.references.push_back("calibration target: " + r.target.description);
    m.default_radius = r.radius;
    io::write_file_atomic(o.write_material, "# Written by `dustcake calibrate`\n" + material_to_toml(m));
  }

  if (o.json) {
    Json j = Json::object();
    j["material"] = r.material;
    j["radius_m"] = r.radius;
    j["initial"] = r.initial;
    j["grains"] = static_cast<unsigned long>(r.grains);
    j["seeds"] = r.seeds;
    j["seed"] = static_cast<unsigned long long>(r.seed);
    j["strain_rate_per_s"] = r.strain_rate;
    j["engine"] = engine->name();
    Json t = Json::object();
    t["name"] = r.target.name;
    t["description"] = r.target.description;
    t["radius_m"] = r.target.radius > 0 ? Json(r.target.radius) : Json(nullptr);
    j["target"] = t;
    j["rolling_factor"] = r.rolling;
    j["rolling_factor_sigma"] = num(r.rolling_sigma);
    j["sliding_factor"] = r.sliding;
    j["sliding_factor_sigma"] = num(r.sliding_sigma);
    j["correlation"] = num(r.correlation);
    j["rolling_constrained"] = r.rolling_constrained;
    j["sliding_constrained"] = r.sliding_constrained;
    j["rolling_on_grid_edge"] = r.rolling_on_limit;
    j["sliding_on_grid_edge"] = r.sliding_on_limit;
    j["rms_ln_residual"] = r.rms_residual;
    j["simulated_phi_range"] = Json::array();
    j["simulated_phi_range"].push_back(r.simulated_lo);
    j["simulated_phi_range"].push_back(r.simulated_hi);
    Json bins = Json::array();
    for (std::size_t i = 0; i < r.target.phi.size(); ++i) {
      Json b = Json::object();
      b["phi"] = r.target.phi[i];
      b["target_Pa"] = r.target.sigma[i];
      b["model_Pa"] = num(r.model[i]);
      b["model_sigma_Pa"] = num(r.model_sigma[i]);
      b["ln_residual"] = num(r.residual[i]);
      b["ratio"] = num(std::exp(r.residual[i]));
      bins.push_back(b);
    }
    j["residuals"] = bins;
    Json tr = Json::array();
    for (const auto& x : r.trials) {
      Json e = Json::object();
      e["rolling_factor"] = x.rolling;
      e["sliding_factor"] = x.sliding;
      e["objective"] = x.objective;
      e["points"] = x.used;
      e["stage"] = x.stage;
      tr.push_back(e);
    }
    j["trials"] = tr;
    j["runs"] = r.runs;
    j["steps"] = r.steps;
    Json w = Json::array();
    for (const auto& s : r.warnings) w.push_back(s);
    j["warnings"] = w;
    j["wall_seconds"] = r.wall_seconds;
    if (!o.write_material.empty()) j["material_file"] = o.write_material;
    j["command_line"] = r.command_line;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "calibrate " << r.material << " (r0 " << format_number(r.radius) << " m, " << r.initial << ", "
              << r.seeds << " x " << r.grains << " grains, strain rate " << format_number(r.strain_rate) << " /s) against "
              << r.target.name << ":\n  rolling factor " << format_number(r.rolling) << " +- " << format_number(r.rolling_sigma)
              << ", sliding factor " << format_number(r.sliding) << " +- " << format_number(r.sliding_sigma)
              << " (correlation " << format_number(r.correlation) << "), rms ln residual " << format_number(r.rms_residual)
              << "\n";
    for (std::size_t i = 0; i < r.target.phi.size(); ++i)
      std::cout << "  phi " << format_number(r.target.phi[i]) << ": target " << format_number(r.target.sigma[i])
                << " Pa, model " << (std::isfinite(r.model[i]) ? format_number(r.model[i]) + " Pa, ratio " +
                                                                     format_number(std::exp(r.residual[i]))
                                                               : std::string("outside the simulated range"))
                << "\n";
    for (const auto& w : r.warnings) std::cout << "WARNING: " << w << "\n";
    std::cout << "  " << r.trials.size() << " trials, " << r.runs << " runs, " << r.steps << " steps, "
              << format_number(r.wall_seconds) << " s"
              << (o.write_material.empty() ? std::string() : "; wrote " + o.write_material) << "\n";
  }
}

}  // namespace

void setup_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateCli>();
  auto* c = app.add_subcommand("calibrate",
                               "Fit the rolling and sliding strength factors of a material to a target isotropic "
                               "compression curve Sigma(phi)");
  c->add_option("--material", o->material, "Base material: built-in name or .toml path (default silica-pd08)");
  c->add_option("--target", o->target,
                "CSV with columns phi and Sigma (values with units, or the unit in the header: Sigma [kPa]); default: "
                "the omnidirectional laboratory curve miluphcuda defaults to (r0 = 0.75 um)");
  c->add_option("--radius", o->radius, "Grain radius with unit (default: the default target's 0.75um, else the material's)");
  c->add_option("--initial", o->initial, "Initial structure: rbd (default), bpca or bcca");
  c->add_option("--grains", o->grains, "Grains per run (default 64)");
  c->add_option("--seeds", o->seeds, "Initial samples per trial, the same for every trial (default 2)");
  c->add_option("--seed", o->seed, "First seed (default 1)")->check(fits_uint64());
  c->add_option("--rolling-grid", o->rolling_grid, "Trial rolling factors, increasing (default 1,2.5,6.25,15.625)")->delimiter(',');
  c->add_option("--sliding-grid", o->sliding_grid, "Trial sliding factors, increasing (default 1,2.5,6.25)")->delimiter(',');
  c->add_option("--threads", o->threads, "Seeds simulated concurrently (default 2)");
  c->add_option("--refine", o->refine, "Quadratic-model refinement steps after the grid (default 2)");
  c->add_option("--strain-rate", o->strain_rate, "Compression strain rate (default: table build's, 3.5e3/s scaled with c_roll/r0)");
  c->add_option("--work-dir", o->work_dir, "Keep the trial materials here (default: a temporary directory)");
  c->add_option("--write-material", o->write_material, "Write the calibrated material (TOML, with its provenance) here");
  c->add_option("--name", o->name, "Name of the written material (default <material>-calibrated)");
  o->engine.bind(c);
  c->add_flag("--json", o->json, "Print JSON");
  c->add_flag("--quiet", o->quiet, "No progress line");
  c->callback([o] { run_calibrate(*o); });
}

}  // namespace dustcake::cli
