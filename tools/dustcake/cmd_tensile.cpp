// `dustcake tensile`: one isotropic expansion probe (pull-apart) on a periodic snapshot: unloading bulk modulus
// and tensile strength (docs/experiments.md "Expansion probes"; experiments::run_probe).
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "experiment_cli.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {

struct TensileCli {
  std::string file, output, speed = "0.05m/s", max_strain = "0.08", modulus_strain = "2e-3";
  long sample_steps = 0;
  bool json = false;
  ModelOptions model;
};

void run_tensile(const TensileCli& o) {
  experiments::IsotropicSetup s;
  s.edge_speed = quantity(o.speed, units::dim::velocity, "--speed");
  s.model = o.model.config();
  s.dt_fraction = o.model.dt_fraction;
  experiments::ProbeSetup p;
  p.max_strain = quantity(o.max_strain, units::dim::dimensionless, "--max-strain");
  p.modulus_strain = quantity(o.modulus_strain, units::dim::dimensionless, "--modulus-strain");
  require_in_range("--max-strain", p.max_strain, 0.0, 1.0, "", false, true);
  require_in_range("--modulus-strain", p.modulus_strain, 0.0, p.max_strain, "", false, true);
  if (o.sample_steps < 0) throw InputError("--sample-steps", std::to_string(o.sample_steps), ">= 0 (0 = automatic)");
  p.sample_steps = o.sample_steps;
  s.sample_steps = 200;
  const auto snap = aggregate::read_aggregate(o.file);
  const auto r = experiments::run_probe(snap, p, s);
  if (!o.output.empty()) {
    std::ostringstream csv;
    csv.precision(10);
    csv << "# dustcake tensile " << o.file << ": expansion from phi " << r.filling_factor << " at edge speed "
        << r.edge_speed << " m/s, " << r.sample_steps << " steps per sample\n";
    csv << "time_s,edge_m,strain,volume_m3,pressure_Pa,filling_factor,coordination\n";
    for (const auto& x : r.curve)
      csv << x.time << "," << x.edge << "," << x.strain << "," << x.volume << "," << x.pressure << ","
          << x.filling_factor << "," << x.coordination << "\n";
    io::write_file_atomic(o.output, csv.str());
  }
  if (o.json) {
    Json j = probe_json(r);
    j["grains"] = static_cast<unsigned long>(snap.size());
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "tensile: " << snap.size() << " grains, phi " << format_number(r.filling_factor) << ", P0 "
              << format_number(r.pressure) << " Pa: K " << format_number(r.bulk_modulus) << " +- "
              << format_number(r.bulk_modulus_sigma) << " Pa, T " << format_number(r.tensile_strength)
              << " Pa at strain " << format_number(r.tensile_strain) << " (" << r.steps << " steps, "
              << r.stop_reason << ")\n";
  }
}

}  // namespace

void setup_tensile(CLI::App& app) {
  auto o = std::make_shared<TensileCli>();
  auto* cmd = app.add_subcommand(
      "tensile", "Isotropic expansion of a periodic snapshot: unloading bulk modulus and tensile strength");
  cmd->add_option("SNAPSHOT", o->file, "Periodic aggregate (x, y, z periodic: compress --periodic --snapshot or "
                                       "--probe-phi files, periodic lattices)")
      ->required();
  cmd->add_option("--output,-o", o->output, "Write the expansion curve P(strain) as CSV");
  cmd->add_option("--speed", o->speed, "Growth speed of the mean box edge")->capture_default_str();
  cmd->add_option("--max-strain", o->max_strain, "Stop at this linear strain (edge growth / edge)")->capture_default_str();
  cmd->add_option("--modulus-strain", o->modulus_strain, "Fit the bulk modulus over the first this much strain")
      ->capture_default_str();
  cmd->add_option("--sample-steps", o->sample_steps,
                  "Steps per sample (pressure averaged over them); 0 = automatic (20 samples over --modulus-strain, "
                  "at most 200)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  o->model.bind(cmd, experiments::pd08_model());
  cmd->callback([o] { run_tensile(*o); });
}

}  // namespace dustcake::cli
