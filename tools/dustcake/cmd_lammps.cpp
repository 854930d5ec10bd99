// `dustcake lammps export|run`: LAMMPS decks (pair_style granular, LAMMPS 29 Sep 2021 - Update 2) from an
// aggregate or a built-in shape, and running them with the real `lmp`. Library: dustcake/lammps/.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/aggregate/io.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/lammps/deck.hpp"
#include "dustcake/lammps/output.hpp"
#include "dustcake/lammps/runner.hpp"

namespace dustcake::cli {

namespace {

struct ExportCli {
  std::string aggregate;
  std::string experiment;
  std::string output;
  bool two_grains = false;
  int chain = 0;
  CLI::Option* chain_opt = nullptr;
  std::string block;  // "NXxNYxNZ"
  std::string material = "silica-pd08";
  std::string radius;
  std::string gap;
  std::string velocity = "0.1m/s";
  std::string target = "pair";
  std::string speed = "0.05m/s";
  double strain = 0.5;
  std::string push_force;
  double threshold = 0.1;
  std::string duration;
  std::string damping = "pd08";
  std::string twisting = "sds";
  std::string twisting_modulus = "half-shear";
  std::string rolling_critical = "material";
  double dt_fraction = 1.0 / 50.0;
  std::string touching = "fix";
  std::string wall_material;
  std::string wall_radius = "100um";
  bool json = false;
  std::string command_line;
};

struct RunCli {
  std::string dir;
  int ranks = 1;
  std::string lmp;
  bool json = false;
  bool parse_only = false;
};

aggregate::Aggregate load_aggregate(const ExportCli& o, const lammps::MappingOptions& mo) {
  if (o.chain_opt && o.chain_opt->count() > 0 && o.chain < 2)
    throw InputError("--chain", std::to_string(o.chain), ">= 2 grains");
  const int shapes = (o.aggregate.empty() ? 0 : 1) + (o.two_grains ? 1 : 0) + (o.chain > 0 ? 1 : 0) + (o.block.empty() ? 0 : 1);
  if (shapes != 1)
    throw InputError("AGGREGATE", shapes == 0 ? "none" : "several",
                     "exactly one of an aggregate file (.h5/.hdf5/.xyz), --two-grains, --chain N, --block NXxNYxNZ");
  const Material m = find_material(o.material);
  const double r = o.radius.empty() ? m.default_radius : quantity(o.radius, units::dim::length, "--radius");
  if (o.two_grains) {
    const double gap = o.gap.empty() ? 0.01 * r : quantity(o.gap, units::dim::length, "--gap");
    return lammps::two_grains(o.material, r, gap);
  }
  if (o.chain > 0) return lammps::chain(o.material, r, o.chain, mo);
  if (!o.block.empty()) {
    int nx = 0, ny = 0, nz = 0;
    char c1 = 0, c2 = 0;
    if (std::sscanf(o.block.c_str(), "%d%c%d%c%d", &nx, &c1, &ny, &c2, &nz) != 5 || c1 != 'x' || c2 != 'x')
      throw InputError("--block", o.block, "NXxNYxNZ, e.g. 10x10x10");
    return lammps::cubic_block(o.material, r, nx, ny, nz, mo);
  }
  return aggregate::read_aggregate(o.aggregate);
}

void run_export(const ExportCli& o) {
  if (o.output.empty()) throw InputError("-o", "(missing)", "an output directory");
  Files().in("AGGREGATE", o.aggregate).out_dir("--output", o.output).check();
  const auto exp = lammps::parse_experiment(o.experiment);
  if (exp != lammps::Experiment::collide && exp != lammps::Experiment::compress && exp != lammps::Experiment::wave)
    throw InputError("--experiment", o.experiment,
                     "compress, wave or collide (release, response and isotropic decks are written by the experiment "
                     "commands with --engine lammps --lammps-dir DIR)");
  lammps::DeckOptions d;
  d.mapping.damping = lammps::parse_damping(o.damping);
  d.mapping.twisting = lammps::parse_twisting(o.twisting);
  d.mapping.pair.twisting_modulus = contact::parse_twisting_modulus(o.twisting_modulus);
  d.mapping.pair.rolling_critical = contact::parse_rolling_critical(o.rolling_critical);
  d.dt_fraction = o.dt_fraction;
  d.touch = lammps::parse_touch_policy(o.touching);
  d.wall_material = o.wall_material;
  d.wall_radius = quantity(o.wall_radius, units::dim::length, "--wall-radius");
  d.command_line = o.command_line;
  const auto agg = load_aggregate(o, d.mapping);
  std::vector<Material> mats;
  if (agg.materials.empty()) {
    mats.push_back(find_material(o.material));
  } else {
    for (const auto& name : agg.materials) mats.push_back(find_material(name));
  }
  const double duration = o.duration.empty() ? 0.0 : quantity(o.duration, units::dim::time, "--duration");
  lammps::Deck deck;
  switch (exp) {
    case lammps::Experiment::collide: {
      lammps::CollideSpec c;
      c.velocity = quantity(o.velocity, units::dim::velocity, "--velocity");
      if (o.target == "pair") {
        c.target = lammps::CollideTarget::pair;
      } else if (o.target == "wall") {
        c.target = lammps::CollideTarget::wall;
      } else {
        throw InputError("--target", o.target, "pair or wall");
      }
      if (!o.gap.empty() && c.target == lammps::CollideTarget::wall) c.wall_gap = quantity(o.gap, units::dim::length, "--gap");
      c.duration = duration;
      deck = lammps::build_collide_deck(agg, mats, c, d);
      break;
    }
    case lammps::Experiment::compress: {
      lammps::CompressSpec c;
      c.speed = quantity(o.speed, units::dim::velocity, "--speed");
      c.strain = o.strain;
      deck = lammps::build_compress_deck(agg, mats, c, d);
      break;
    }
    case lammps::Experiment::wave: {
      lammps::WaveSpec w;
      if (!o.push_force.empty()) w.push_force = quantity(o.push_force, units::dim::force, "--push-force");
      w.threshold = o.threshold;
      w.duration = duration;
      deck = lammps::build_wave_deck(agg, mats, w, d);
      break;
    }
    default: break;
  }
  lammps::write_deck(deck, o.output);
  if (o.json) {
    Json j = Json::object();
    j["dir"] = o.output;
    j["experiment"] = std::string(lammps::to_string(exp));
    j["input"] = o.output + "/" + lammps::kInputFile;
    j["data"] = o.output + "/" + lammps::kDataFile;
    j["grains"] = static_cast<unsigned long>(deck.grains.position.size());
    j["types"] = static_cast<unsigned long>(deck.grains.types.size());
    j["timestep_s"] = deck.timestep;
    j["steps"] = deck.steps;
    Json map = Json::array();
    for (const auto& row : deck.coefficients.front().table) {
      Json r = Json::object();
      r["quantity"] = row.quantity;
      r["lammps"] = row.lammps;
      r["status"] = std::string(lammps::to_string(row.status));
      if (std::isfinite(row.value)) r["value"] = row.value;
      r["unit"] = row.unit;
      r["note"] = row.note;
      map.push_back(r);
    }
    j["mapping"] = map;
    // The physics that differs (type pair 1-1): rupture at delta_p instead of -delta_c, and what it does to
    // the breaking energy and the undamped head-on sticking threshold 1/2 mu v^2 = E_cycle.
    const auto& c0 = deck.coefficients.front();
    const auto& jk = c0.pair.jkr;
    Json phys = Json::object();
    phys["pulloff_distance_lammps_m"] = c0.delta_pulloff;
    phys["rupture_overlap_dustcake_m"] = jk.delta_c;
    phys["breaking_energy_lammps_J"] = c0.E_break_lammps;
    phys["breaking_energy_dustcake_J"] = jk.breaking_energy();
    phys["cycle_energy_lammps_J"] = contact::cycle_energy_load_controlled(jk);
    phys["cycle_energy_dustcake_J"] = jk.cycle_energy();
    phys["v_stick_undamped_lammps_m_per_s"] = contact::v_crit_energy(contact::cycle_energy_load_controlled(jk), c0.pair.mu);
    phys["v_stick_undamped_dustcake_m_per_s"] = contact::v_crit_energy(jk.cycle_energy(), c0.pair.mu);
    j["physics_type_1_1"] = phys;
    Json w = Json::array();
    for (const auto& s : deck.warnings) w.push_back(s);
    j["warnings"] = w;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "wrote " << o.output << "/" << lammps::kInputFile << ", " << lammps::kDataFile << ", "
              << lammps::kMetaFile << " (" << deck.grains.position.size() << " atoms, " << deck.steps
              << " steps of " << deck.timestep << " s)\n";
    for (const auto& s : deck.warnings) std::cerr << "dustcake: warning: " << s << "\n";
    std::cout << "run: dustcake lammps run " << o.output << " [--ranks N]   (or: cd " << o.output
              << " && mpirun -np N lmp -in " << lammps::kInputFile << ")\n";
  }
}

void run_run(const RunCli& o) {
  const auto meta = lammps::read_meta(o.dir);
  auto it = meta.find("experiment");
  if (it == meta.end()) throw IoError(o.dir + "/" + lammps::kMetaFile + ": no experiment");
  const auto exp = lammps::parse_experiment(it->second);
  lammps::RunOptions ro;
  ro.ranks = o.ranks;
  ro.lmp = o.lmp;
  Json j = Json::object();
  j["dir"] = o.dir;
  j["experiment"] = std::string(lammps::to_string(exp));
  if (!o.parse_only) {
    const auto res = lammps::run_lammps(o.dir, ro);
    j["ranks"] = o.ranks;
    j["wall_seconds"] = res.wall_seconds;
  }
  std::string csv;
  switch (exp) {
    case lammps::Experiment::collide: {
      const auto r = lammps::analyse_collide(o.dir);
      csv = o.dir + "/collide.csv";
      io::write_file_atomic(csv, lammps::read_print_file(o.dir + "/" + lammps::kCollideOut).to_csv());
      j["verdict"] = r.verdict;
      j["v_in_m_per_s"] = r.v_in;
      j["v_out_m_per_s"] = r.v_out;
      j["restitution"] = r.restitution;
      j["max_overlap_m"] = r.max_overlap;
      j["contact_time_s"] = r.contact_time;
      break;
    }
    case lammps::Experiment::compress: {
      const auto t = lammps::analyse_compress(o.dir);
      csv = o.dir + "/compress.csv";
      io::write_file_atomic(csv, t.to_csv());
      double pmax = 0;
      for (const auto& row : t.rows) pmax = std::max(pmax, row[t.column("P_top")]);
      j["rows"] = static_cast<unsigned long>(t.rows.size());
      j["final_strain"] = t.rows.back()[t.column("strain")];
      j["max_pressure_top_Pa"] = pmax;
      break;
    }
    case lammps::Experiment::wave: {
      const auto w = lammps::analyse_wave(o.dir);
      csv = o.dir + "/arrivals.csv";
      io::write_file_atomic(csv, w.arrivals.to_csv());
      j["arrived"] = w.n_arrived;
      j["grains"] = static_cast<unsigned long>(w.arrivals.rows.size());
      j["sound_speed_m_per_s"] = w.sound_speed;
      break;
    }
    case lammps::Experiment::release:
    case lammps::Experiment::response:
    case lammps::Experiment::isotropic:
    case lammps::Experiment::deform:
      // Matched-protocol decks: their analysis belongs to the experiment command that wrote them (rerun it with
      // --parse-only DIR to analyse a run made here).
      j["note"] = "deck of an experiment command with --engine lammps: ran it; that command analyses the output "
                  "(the same command with --parse-only DIR)";
      break;
  }
  if (!csv.empty()) j["csv"] = csv;
  if (o.json) {
    std::cout << j.dump() << "\n";
  } else {
    for (const auto& [k, v] : j.as_object()) std::cout << k << " = " << v.dump(-1) << "\n";
  }
}

}  // namespace

void setup_lammps(CLI::App& app) {
  auto* grp = app.add_subcommand("lammps", "Export decks for LAMMPS (pair_style granular, 29 Sep 2021) and run them");
  grp->require_subcommand(1);

  auto o = std::make_shared<ExportCli>();
  auto* ex = grp->add_subcommand("export", "Write a LAMMPS data file and input deck for an experiment");
  ex->add_option("AGGREGATE", o->aggregate, "Aggregate file (.h5/.hdf5 or .xyz); or use --two-grains/--chain/--block");
  ex->add_option("--experiment,-e", o->experiment, "compress, wave or collide")->required();
  ex->add_option("-o,--output", o->output, "Output directory")->required();
  ex->add_flag("--two-grains", o->two_grains, "Built-in: two equal grains along z (collide)");
  o->chain_opt = ex->add_option("--chain", o->chain, "Built-in: a straight chain of N grains along z at 2r - delta0 (wave)");
  ex->add_option("--block", o->block, "Built-in: a simple-cubic block NXxNYxNZ at 2r - delta0 (compress, scaling)");
  ex->add_option("--material,-m", o->material, "Material of built-in shapes / fallback")->capture_default_str();
  ex->add_option("--radius,-r", o->radius, "Grain radius of built-in shapes (default: the material's), e.g. 0.6um");
  ex->add_option("--gap", o->gap, "Initial surface gap (two grains / wall collide; default 1 % of r)");
  ex->add_option("--velocity", o->velocity, "collide: relative normal speed")->capture_default_str();
  ex->add_option("--target", o->target, "collide: pair (two grains) or wall (aggregate onto a wall grain)")->capture_default_str();
  ex->add_option("--speed", o->speed, "compress: piston speed")->capture_default_str();
  ex->add_option("--strain", o->strain, "compress: fraction of the gap the piston travels")->capture_default_str();
  ex->add_option("--push-force", o->push_force, "wave: force on each pushed grain (default Fc)");
  ex->add_option("--threshold", o->threshold, "wave: arrival at |displacement| > threshold x delta0")->capture_default_str();
  ex->add_option("--duration", o->duration, "collide/wave: simulated time (default automatic), e.g. 1e-7s");
  ex->add_option("--damping", o->damping, "pd08 (F = -c v_n), none, viscoelastic")->capture_default_str();
  ex->add_option("--twisting", o->twisting, "LAMMPS twisting model: sds, marshall, none")->capture_default_str();
  ex->add_option("--twisting-modulus", o->twisting_modulus, "half-shear (G/2) or effective (G*)")->capture_default_str();
  ex->add_option("--rolling-critical", o->rolling_critical, "material or krijt2014 (a0/12)")->capture_default_str();
  ex->add_option("--dt-fraction", o->dt_fraction, "timestep as a fraction of the shortest normal period")->capture_default_str();
  ex->add_option("--touching", o->touching, "touching pairs (trap 2): fix, warn or error")->capture_default_str();
  ex->add_option("--wall-material", o->wall_material, "material of the wall grains (default: the grains')");
  ex->add_option("--wall-radius", o->wall_radius, "radius of the wall grains")->capture_default_str();
  ex->add_flag("--json", o->json, "Print a JSON summary (files, mapping table with status, warnings)");
  ex->callback([o]() {
    o->command_line = "dustcake lammps export " +
                      (o->aggregate.empty() ? (o->two_grains ? std::string("--two-grains")
                                               : o->chain > 0 ? "--chain " + std::to_string(o->chain)
                                                              : "--block " + o->block)
                                            : o->aggregate) +
                      " --experiment " + o->experiment + " -o " + o->output;
    run_export(*o);
  });

  auto r = std::make_shared<RunCli>();
  auto* rn = grp->add_subcommand("run", "Run an exported deck with lmp and parse its output to CSV");
  rn->add_option("DIR", r->dir, "Deck directory written by `dustcake lammps export`")->required();
  rn->add_option("--ranks,-n", r->ranks, "MPI ranks (1: plain lmp; N > 1: mpirun -np N lmp)")->capture_default_str();
  rn->add_option("--lmp", r->lmp, "LAMMPS binary (default $DUSTCAKE_LMP or lmp on the PATH)");
  rn->add_flag("--json", r->json, "Print the summary as JSON");
  rn->add_flag("--parse-only", r->parse_only, "Do not run: parse the outputs of a deck run elsewhere (e.g. on a cluster)");
  rn->callback([r]() { run_run(*r); });
}

}  // namespace dustcake::cli
