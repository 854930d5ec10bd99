// `dustcake wave ...`: sound-speed experiments (library: experiments/chain.hpp, experiments/wave.hpp). `wave` is a subcommand group; `chain` is
// PD08's linear-chain experiment (displace the first grain of an equilibrium chain, time the arrival at the
// last). Further experiments (e.g. `wave AGGREGATE` for a stored aggregate) attach to the group returned by
// setup_wave().
#include <cstdio>
#include <iostream>
#include <memory>
#include <tuple>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/chain.hpp"
#include "dustcake/experiments/report.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct ChainOptions {
  GrainOptions grain;
  int grains = 50;
  std::vector<double> amplitudes{0.1};
  std::string arrival = "velocity-peak";
  double threshold = 0.01;
  bool json = false;
  ModelOptions model;
  EngineOptions engine;
};

void run_chain(ChainOptions& o) {
  experiments::ChainSetup s;
  std::tie(s.material, s.radius) = o.grain.resolve();
  s.grains = o.grains;
  s.threshold = o.threshold;
  s.model = o.model.config(s.material);
  s.dt_fraction = o.model.dt_fraction;
  const auto arrival = experiments::parse_arrival(o.arrival);
  if (o.amplitudes.empty()) throw InputError("--amplitude", "(none)", "one or more values in units of delta0");
  for (double A : o.amplitudes) {
    s.amplitude = A;
    experiments::plan_chain(s);  // the set-up checks, before any run
  }
  const auto engine = o.engine.make("", "chain");
  const auto choice = experiments::choose_model(*engine, s.model, o.model.explicit_kinds());
  s.model = choice.config;
  std::vector<experiments::ChainResult> res;
  for (std::size_t k = 0; k < o.amplitudes.size(); ++k) {
    s.amplitude = o.amplitudes[k];
    res.push_back(experiments::chain(*engine, s, o.amplitudes.size() > 1 ? "A" + std::to_string(k) : ""));
  }
  const auto& r0 = res.front();
  if (o.json) {
    Json out = Json::object();
    out["command"] = "wave chain";
    out["material"] = s.material.name;
    out["radius_m"] = s.radius;
    out["grains"] = s.grains;
    out["model"] = experiments::model_json(s.model, s.dt_fraction, o.model.preset);
    merge_json(out, o.engine.json(*engine, choice.not_mapped(), {}));
    out["amplitude_delta0"] = o.amplitudes.front();
    out["arrival"] = experiments::to_string(arrival);
    out["threshold_fraction"] = o.threshold;
    out["distance_m"] = r0.distance;
    out["arrival_time_s"] = r0.time(arrival);
    out["sound_speed_measured_m_per_s"] = r0.speed(arrival);
    out["sound_speed_analytic_m_per_s"] = r0.analytic;
    out["sound_speed_analytic_infinite_m_per_s"] = r0.analytic_infinite;
    out["criteria"] = experiments::chain_criteria_json(r0);
    Json scan = Json::array();
    for (std::size_t k = 0; k < res.size(); ++k) {
      Json e = Json::object();
      e["amplitude_delta0"] = o.amplitudes[k];
      e["sound_speed_measured_m_per_s"] = res[k].speed(arrival);
      e["criteria"] = experiments::chain_criteria_json(res[k]);
      scan.push_back(e);
    }
    out["amplitude_scan"] = scan;
    out["pd08_reference"] = Json(Json::Object{{"arrival_time_s", Json(1.16e-7)}, {"sound_speed_m_per_s", Json(512.0)},
                                              {"note", Json("PD08 divide 1.16e-7 s into 99 (r0 - delta0); the time "
                                                            "matches the velocity-peak criterion")}});
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("wave chain: %d x %s, r0 = %s m; distance (n-1)(2 r0 - delta0) = %s m\n", s.grains,
              s.material.name.c_str(), format_number(s.radius).c_str(), format_number(r0.distance).c_str());
  if (const auto line = o.engine.describe(*engine); !line.empty()) std::printf("  %s\n", line.c_str());
  std::printf("  analytic (PD08 eq. 4.29): %.2f m/s for n = %d, %.2f m/s for n -> inf\n", r0.analytic, s.grains,
              r0.analytic_infinite);
  std::printf("  %-10s %-26s %-26s %-26s\n", "A/delta0", "velocity-peak [s, m/s]", "half-max [s, m/s]",
              "threshold [s, m/s]");
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto& r = res[k];
    std::printf("  %-10g %-11.4e %-14.2f %-11.4e %-14.2f %-11.4e %-14.2f\n", o.amplitudes[k], r.t_velocity_peak,
                r.speed_velocity_peak, r.t_half_max, r.speed_half_max, r.t_threshold, r.speed_threshold);
  }
  std::printf("  sound_speed_measured (%s, A = %g delta0): %.2f m/s (%.2f %% from analytic)\n",
              experiments::to_string(arrival).c_str(), o.amplitudes.front(), r0.speed(arrival),
              100.0 * (r0.speed(arrival) / r0.analytic - 1.0));
}
}  // namespace

CLI::App* setup_wave(CLI::App& app) {
  auto* wave = app.add_subcommand("wave", "Sound-speed experiments (chain, aggregates)");
  wave->require_subcommand(1);
  auto o = std::make_shared<ChainOptions>();
  auto* cmd = wave->add_subcommand("chain", "PD08 chain experiment: displace the first grain, time the last");
  o->grain.bind(cmd);
  cmd->add_option("--grains,-n", o->grains, "Grains in the chain")->capture_default_str();
  cmd->add_option("--amplitude", o->amplitudes,
                  "Displacement(s) of the first grain towards the chain, in units of delta0 (several: a scan)")
      ->capture_default_str();
  cmd->add_option("--arrival", o->arrival,
                  "Arrival criterion at the last grain: velocity-peak (first velocity maximum; PD08's 1.16e-7 s), "
                  "half-max (velocity reaches half its first peak), threshold (displacement > threshold x A delta0)")
      ->capture_default_str();
  cmd->add_option("--threshold", o->threshold, "Fraction of the initial displacement for --arrival threshold")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object in SI units");
  o->model.bind(cmd);
  o->engine.bind(cmd);
  cmd->callback([o] { run_chain(*o); });
  return wave;
}

}  // namespace dustcake::cli
