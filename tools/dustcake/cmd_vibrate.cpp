// `dustcake vibrate`: two grains in contact displaced from equilibrium; the vibration energy over time with
// and without damping (PD08 Fig. 4.2), as CSV and an SVG plot. Library: experiments/vibrate.hpp.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <tuple>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/report.hpp"
#include "dustcake/experiments/vibrate.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct VibrateOptions {
  GrainOptions grain;
  double amplitude = 0.5;
  double periods = 200;
  int samples = 4;
  std::string csv, svg;
  bool json = false;
  ModelOptions model;
  EngineOptions engine;
};

void run_vibrate(VibrateOptions& o) {
  Files().out("--output", o.csv).out("--svg", o.svg).out_dir("--lammps-dir", o.engine.lammps_dir).check();
  experiments::VibrateSetup s;
  std::tie(s.material, s.radius) = o.grain.resolve();
  s.amplitude = o.amplitude;
  s.periods = o.periods;
  s.samples_per_period = o.samples;
  s.model = o.model.config(s.material);
  s.dt_fraction = o.model.dt_fraction;
  experiments::plan_vibration(s);  // the set-up checks, before any run
  const auto engine = o.engine.make(o.csv, "vibrate");
  const auto choice = experiments::choose_model(*engine, s.model, o.model.explicit_kinds());
  s.model = choice.config;
  // The damped run has the configured damping (the paper's weak damping by default); the undamped comparison
  // switches the damping off.
  experiments::VibrateSetup u = s;
  u.model[nbody::Kind::damping] = "none";
  const auto ru = experiments::vibration(*engine, u, "undamped");
  const auto rd = experiments::vibration(*engine, s, "damped");
  if (!o.csv.empty()) io::write_file_atomic(o.csv, experiments::vibrate_csv(s, ru, rd));
  std::string svg = o.svg;
  if (svg.empty() && !o.csv.empty()) {
    const auto dot = o.csv.rfind('.');
    svg = (dot == std::string::npos ? o.csv : o.csv.substr(0, dot)) + ".svg";
  }
  if (!svg.empty()) experiments::plot_vibration(s, ru, rd, svg);
  const double left = rd.energy_left(std::min(100.0, s.periods));
  const auto& damping = s.model[nbody::Kind::damping];
  if (o.json) {
    Json out = Json::object();
    out["command"] = "vibrate";
    out["material"] = s.material.name;
    out["radius_m"] = s.radius;
    out["amplitude_delta0"] = s.amplitude;
    out["period_s"] = ru.period;
    out["periods"] = s.periods;
    out["model"] = experiments::model_json(s.model, s.dt_fraction, o.model.preset);
    merge_json(out, o.engine.json(*engine, choice.not_mapped(), engine->features().energy_balance
                                                                     ? std::vector<std::string>{}
                                                                     : std::vector<std::string>{
                                                                           "undamped_max_relative_energy_deviation",
                                                                           "damped_balance_max_relative_deviation"}));
    out["initial_vibration_energy_J"] = ru.E0;
    auto finite = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
    out["undamped_max_relative_energy_deviation"] = finite(ru.max_rel_drift);
    out["damped_energy_left_after_100_periods"] = left;
    out["damped_balance_max_relative_deviation"] = finite(rd.max_rel_drift);
    if (!o.csv.empty()) out["csv"] = o.csv;
    if (!svg.empty()) out["svg"] = svg;
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("vibrate: %s, r0 = %s m, amplitude %g delta0, T = %s s, %g periods\n", s.material.name.c_str(),
              format_number(s.radius).c_str(), s.amplitude, format_number(ru.period).c_str(), s.periods);
  if (const auto line = o.engine.describe(*engine); !line.empty()) std::printf("  %s\n", line.c_str());
  std::printf("  undamped: max |E - E0|/E0 = %.3e\n", ru.max_rel_drift);
  std::printf("  damping %s: vibration energy left after %g periods = %.4f (PD08: 0.05 after 100)\n", damping.c_str(),
              std::min(100.0, s.periods), left);
  if (!o.csv.empty()) std::printf("  wrote %s\n", o.csv.c_str());
  if (!svg.empty()) std::printf("  wrote %s\n", svg.c_str());
}
}  // namespace

void setup_vibrate(CLI::App& app) {
  auto o = std::make_shared<VibrateOptions>();
  auto* cmd = app.add_subcommand("vibrate", "Vibrating pair: energy over time with and without damping (PD08 Fig. 4.2)");
  o->grain.bind(cmd);
  cmd->add_option("--amplitude", o->amplitude, "Initial compression beyond delta0, in units of delta0")
      ->capture_default_str();
  cmd->add_option("--periods", o->periods, "Duration in vibration periods")->capture_default_str();
  cmd->add_option("--samples-per-period", o->samples, "Samples written per period")->capture_default_str();
  cmd->add_option("-o,--output", o->csv, "CSV file (written atomically); the SVG goes beside it unless --svg");
  cmd->add_option("--svg", o->svg, "SVG plot file");
  cmd->add_flag("--json", o->json, "Print one JSON object in SI units");
  o->model.bind(cmd);
  o->engine.bind(cmd);
  cmd->callback([o] { run_vibrate(*o); });
}

}  // namespace dustcake::cli
