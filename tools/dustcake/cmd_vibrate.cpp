// `dustcake vibrate`: two grains in contact displaced from equilibrium; the vibration energy over time with
// and without damping (PD08 Fig. 4.2), as CSV and an SVG plot.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/plot.hpp"
#include "dustcake/nbody/experiments.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct VibrateOptions {
  std::string material = "silica-pd08";
  std::string radius;
  double amplitude = 0.5;
  double periods = 200;
  int samples = 4;
  std::string csv, svg;
  bool json = false;
  ModelOptions model;
};

void run_vibrate(const VibrateOptions& o) {
  nbody::VibrateSetup s;
  s.material = find_material(o.material);
  s.radius = o.radius.empty() ? s.material.default_radius : quantity(o.radius, units::dim::length, "--radius");
  require_in_range("--radius", s.radius, 0.0, 1e-2, "m");
  s.amplitude = o.amplitude;
  s.periods = o.periods;
  s.samples_per_period = o.samples;
  s.model = o.model.config();
  s.dt_fraction = o.model.dt_fraction;
  if (s.model.damping == "none") s.model.damping = "pd08";  // the damped run; the undamped one is always made
  nbody::VibrateSetup u = s;
  u.model.damping = "none";
  const auto ru = nbody::simulate_vibration(u);
  const auto rd = nbody::simulate_vibration(s);
  if (!o.csv.empty()) {
    std::ostringstream os;
    os.precision(10);
    os << "# dustcake vibrate: " << s.material.name << ", r0 = " << s.radius << " m, amplitude " << s.amplitude
       << " delta0, T = " << ru.period << " s; energies in J relative to U(delta0); damped run: " << s.model.damping
       << "\n";
    os << "t_s,t_over_T,E_kin_undamped_J,E_pot_undamped_J,E_total_undamped_J,E_kin_damped_J,E_pot_damped_J,"
          "E_total_damped_J,E_dissipated_damped_J\n";
    const std::size_t n = std::min(ru.t.size(), rd.t.size());
    for (std::size_t k = 0; k < n; ++k)
      os << ru.t[k] << "," << ru.t[k] / ru.period << "," << ru.kinetic[k] << "," << ru.potential[k] << ","
         << ru.total[k] << "," << rd.kinetic[k] << "," << rd.potential[k] << "," << rd.total[k] << ","
         << rd.dissipated[k] << "\n";
    io::write_file_atomic(o.csv, os.str());
  }
  std::string svg = o.svg;
  if (svg.empty() && !o.csv.empty()) {
    const auto dot = o.csv.rfind('.');
    svg = (dot == std::string::npos ? o.csv : o.csv.substr(0, dot)) + ".svg";
  }
  if (!svg.empty()) {
    io::PlotSpec p;
    p.title = "Vibrating pair (PD08 Fig. 4.2): " + s.material.name;
    p.xlabel = "t / T";
    p.ylabel = "energy / E0";
    io::Series a, b, c;
    a.label = "total, undamped";
    b.label = "total, damping " + s.model.damping;
    // The kinetic energy oscillates at 2/T and would alias at a few samples per period; the plot shows the
    // totals and the 5 % level that PD08's damping reaches after 100 periods instead.
    c.label = "5 % of E0 (PD08: reached after 100 T)";
    c.dashed = true;
    c.color = "#555555";
    for (std::size_t k = 0; k < ru.t.size(); ++k) {
      a.x.push_back(ru.t[k] / ru.period);
      a.y.push_back(ru.total[k] / ru.E0);
    }
    if (!ru.t.empty()) {
      c.x = {0.0, ru.t.back() / ru.period};
      c.y = {0.05, 0.05};
    }
    for (std::size_t k = 0; k < rd.t.size(); ++k) {
      b.x.push_back(rd.t[k] / rd.period);
      b.y.push_back(rd.total[k] / rd.E0);
    }
    p.series = {a, b, c};
    io::write_svg(p, svg);
  }
  const double left = rd.energy_left(std::min(100.0, s.periods));
  if (o.json) {
    Json out = Json::object();
    out["command"] = "vibrate";
    out["material"] = s.material.name;
    out["radius_m"] = s.radius;
    out["amplitude_delta0"] = s.amplitude;
    out["period_s"] = ru.period;
    out["periods"] = s.periods;
    out["model"] = ModelOptions::to_json(s.model, s.dt_fraction);
    out["initial_vibration_energy_J"] = ru.E0;
    out["undamped_max_relative_energy_deviation"] = ru.max_rel_drift;
    out["damped_energy_left_after_100_periods"] = left;
    out["damped_balance_max_relative_deviation"] = rd.max_rel_drift;
    if (!o.csv.empty()) out["csv"] = o.csv;
    if (!svg.empty()) out["svg"] = svg;
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("vibrate: %s, r0 = %s m, amplitude %g delta0, T = %s s, %g periods\n", s.material.name.c_str(),
              format_number(s.radius).c_str(), s.amplitude, format_number(ru.period).c_str(), s.periods);
  std::printf("  undamped: max |E - E0|/E0 = %.3e\n", ru.max_rel_drift);
  std::printf("  damping %s: vibration energy left after %g periods = %.4f (PD08: 0.05 after 100)\n",
              s.model.damping.c_str(), std::min(100.0, s.periods), left);
  if (!o.csv.empty()) std::printf("  wrote %s\n", o.csv.c_str());
  if (!svg.empty()) std::printf("  wrote %s\n", svg.c_str());
}
}  // namespace

void setup_vibrate(CLI::App& app) {
  auto o = std::make_shared<VibrateOptions>();
  auto* cmd = app.add_subcommand("vibrate", "Vibrating pair: energy over time with and without damping (PD08 Fig. 4.2)");
  cmd->add_option("--material,-m", o->material, "Built-in material name or .toml file")->capture_default_str();
  cmd->add_option("--radius,-r", o->radius, "Monomer radius with unit (default: the material's)");
  cmd->add_option("--amplitude", o->amplitude, "Initial compression beyond delta0, in units of delta0")
      ->capture_default_str();
  cmd->add_option("--periods", o->periods, "Duration in vibration periods")->capture_default_str();
  cmd->add_option("--samples-per-period", o->samples, "Samples written per period")->capture_default_str();
  cmd->add_option("-o,--output", o->csv, "CSV file (written atomically); the SVG goes beside it unless --svg");
  cmd->add_option("--svg", o->svg, "SVG plot file");
  cmd->add_flag("--json", o->json, "Print one JSON object in SI units");
  nbody::ModelConfig d = nbody::ModelConfig::normal_only();
  d.damping = "pd08";
  o->model.bind(cmd, d);
  cmd->callback([o] { run_vibrate(*o); });
}

}  // namespace dustcake::cli
