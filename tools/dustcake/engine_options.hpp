#pragma once
// `--engine embedded|lammps`, `--ranks N`, `--lammps-dir DIR`, `--lmp PATH` of the experiment commands
// (collide, compress, wave chain, wave AGGREGATE). With lammps the command runs the same protocol on LAMMPS
// through lib/dustcake/lammps/experiments.hpp and writes the same outputs; see docs/lammps.md.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/lammps/experiments.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

struct EngineOptions {
  std::string engine = "embedded";
  int ranks = 1;
  std::string lammps_dir, lmp;
  CLI::Option* ranks_opt = nullptr;
  CLI::Option* dir_opt = nullptr;

  void bind(CLI::App* cmd) {
    cmd->add_option("--engine", engine,
                    "embedded (dustcake's N-body engine) or lammps (the same protocol on LAMMPS pair_style granular, "
                    "`lmp`; docs/lammps.md)")
        ->capture_default_str();
    ranks_opt = cmd->add_option("--ranks", ranks, "--engine lammps: MPI ranks (1: lmp; N > 1: mpirun -np N lmp)")
                    ->capture_default_str();
    dir_opt = cmd->add_option("--lammps-dir", lammps_dir,
                              "--engine lammps: directory for the deck and LAMMPS's output (default: a fresh "
                              "<output>-lammps-XXXXXX beside the output, kept)");
    cmd->add_option("--lmp", lmp, "--engine lammps: LAMMPS binary (default $DUSTCAKE_LMP or lmp on the PATH)");
  }
  /// Validates --engine and the LAMMPS-only options.
  bool lammps() const {
    if (engine != "embedded" && engine != "lammps") throw InputError("--engine", engine, "embedded or lammps");
    if (engine == "embedded") {
      if (ranks_opt && ranks_opt->count() > 0) throw InputError("--ranks", std::to_string(ranks), "only with --engine lammps");
      if (dir_opt && dir_opt->count() > 0) throw InputError("--lammps-dir", lammps_dir, "only with --engine lammps");
      return false;
    }
    if (ranks < 1 || ranks > 4096) throw InputError("--ranks", std::to_string(ranks), "1 .. 4096");
    return true;
  }
  lammps::RunOptions run_options() const {
    lammps::RunOptions r;
    r.ranks = ranks;
    r.lmp = lmp;
    return r;
  }
  /// --lammps-dir, or a fresh directory beside `beside` (an output path; "" = the working directory).
  std::string dir(const std::string& beside, const std::string& stem) const {
    if (!lammps_dir.empty()) return lammps_dir;
    return lammps::fresh_deck_dir(beside.empty() ? "./x" : beside, stem);
  }
  /// Refuses sub-models LAMMPS cannot do when they were asked for (explicitly or by --model); the defaults
  /// of the command that LAMMPS cannot do are dropped and reported. Returns the JSON list "not_mapped".
  static Json check_model(const ModelOptions& mo, const nbody::ModelConfig& cfg, nbody::ModelConfig& used) {
    const auto mm = lammps::map_model(cfg);
    used = cfg;
    Json list = Json::array();
    for (const auto& r : mm.refused) {
      const std::string opt = r.substr(0, r.find(' '));
      bool asked = !mo.preset.empty();
      for (const auto& [o, member] : mo.explicit_opts)
        if (o->count() > 0 && o->get_name() == opt) asked = true;
      if (asked || opt != "--asperity")
        throw InputError(opt, r.substr(r.find(' ') + 1),
                         "a sub-model LAMMPS pair_style granular (29 Sep 2021) has, with --engine lammps");
      list.push_back(r + " (the command's default): not in LAMMPS, dropped");
      if (opt == "--asperity") used.asperity = "none";
    }
    for (const auto& s : mm.substituted) list.push_back(s);
    return list;
  }
  /// JSON keys common to every --engine lammps run.
  void add_json(Json& out, const std::string& dir, const Json& not_mapped, const std::vector<std::string>& unavailable) const {
    out["engine"] = engine;
    if (engine != "lammps") return;
    out["lammps_dir"] = dir;
    out["ranks"] = ranks;
    out["not_mapped"] = not_mapped;
    Json u = Json::array();
    for (const auto& s : unavailable) u.push_back(s);
    out["unavailable"] = u;
  }
};

}  // namespace dustcake::cli
