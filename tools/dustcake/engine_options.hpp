#pragma once
// `--engine embedded|lammps`, `--ranks N`, `--lammps-dir DIR`, `--lmp PATH`, `--parse-only DIR` of the
// experiment commands (collide, wave chain, vibrate, wave AGGREGATE, compress, tensile, table build). This is
// the one place of the CLI that names an engine: make() turns the options into an experiments::Engine once, and
// the commands run the same code path on whichever it is (docs/lammps.md, docs/ARCHITECTURE.md "Engines").
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <system_error>
#include <string>
#include <vector>

#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/lammps/engine.hpp"
#include "dustcake/lammps/experiments.hpp"

namespace dustcake::cli {

struct EngineOptions {
  std::string engine = "embedded";
  int ranks = 1;
  std::string lammps_dir, lmp, parse_only;
  CLI::Option* engine_opt = nullptr;
  CLI::Option* ranks_opt = nullptr;
  CLI::Option* dir_opt = nullptr;
  std::string dir;  ///< the LAMMPS run root actually used (set by make)
  /// Removes a temporary run root when the last copy of the options goes (the end of the command).
  struct TempDir {
    std::string path;
    explicit TempDir(std::string p) : path(std::move(p)) {}
    ~TempDir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  std::shared_ptr<TempDir> temporary;  ///< set when `dir` is temporary

  void bind(CLI::App* cmd) {
    engine_opt = cmd->add_option("--engine", engine,
                                 "embedded (dustcake's N-body engine) or lammps (the same protocol on LAMMPS: the model "
                                 "through pair_style dustcake, the DUSTCAKE package of scripts/build-lammps.sh; "
                                 "--model lammps-2021 on stock pair_style granular; docs/lammps.md)")
                     ->capture_default_str();
    ranks_opt = cmd->add_option("--ranks", ranks, "--engine lammps: MPI ranks (1: lmp; N > 1: mpirun -np N lmp)")
                    ->capture_default_str();
    dir_opt = cmd->add_option("--lammps-dir", lammps_dir,
                              "--engine lammps: directory for the decks and LAMMPS's output, kept (default: a fresh "
                              "<output>-lammps-XXXXXX beside the output, kept; commands without an output file: a "
                              "temporary directory, removed at the end)");
    cmd->add_option("--lmp", lmp, "--engine lammps: LAMMPS binary (default: pair_style dustcake runs on "
                                   "build/lammps/lmp or $DUSTCAKE_PKG_LMP, pair_style granular on $DUSTCAKE_LMP or lmp "
                                   "on the PATH)");
    cmd->add_option("--parse-only", parse_only,
                    "Parse the LAMMPS runs in DIR (the --lammps-dir of a run made elsewhere, e.g. on a cluster) "
                    "through the same analysis, writing and running nothing; implies --engine lammps");
  }

  /// The selected engine's name ("embedded", "lammps"; --parse-only selects lammps).
  std::string selected() const { return parse_only.empty() ? engine : std::string("lammps"); }

  /// The options that select a non-default engine, for a command line that reproduces a run ("" or
  /// " --engine lammps").
  std::string command_args() const { return selected() == "embedded" ? std::string() : " --engine " + selected(); }

  /// "" when the selected engine can run here; otherwise why not (no LAMMPS binary). --parse-only runs nothing.
  std::string unavailable() const {
    if (selected() != "lammps" || !parse_only.empty()) return {};
    const bool have = lmp.empty() ? lammps::find_lmp().has_value() : std::filesystem::exists(lmp);
    if (have) return {};
    return "no LAMMPS binary (" +
           (lmp.empty() ? std::string("lmp not on the PATH, $DUSTCAKE_LMP unset") : "--lmp " + lmp + " missing") + ")";
  }

  /// The engine of the command. `beside` is an output path next to which a fresh LAMMPS directory `stem`-lammps-
  /// XXXXXX is made when --lammps-dir is not given ("" = the working directory). `stem` empty: LAMMPS runs get a
  /// fresh temporary directory each (the table build).
  std::unique_ptr<experiments::Engine> make(const std::string& beside, const std::string& stem) {
    if (!parse_only.empty()) {
      if (engine_opt && engine_opt->count() > 0 && engine != "lammps")
        throw InputError("--engine", engine, "lammps with --parse-only (it reads LAMMPS runs)");
      if (dir_opt && dir_opt->count() > 0) throw InputError("--lammps-dir", lammps_dir, "not with --parse-only DIR");
      engine = "lammps";
    }
    if (engine == "embedded") {
      if (ranks_opt && ranks_opt->count() > 0) throw InputError("--ranks", std::to_string(ranks), "only with --engine lammps");
      if (dir_opt && dir_opt->count() > 0) throw InputError("--lammps-dir", lammps_dir, "only with --engine lammps");
      return std::make_unique<experiments::EmbeddedEngine>();
    }
    if (engine != "lammps") throw InputError("--engine", engine, "embedded or lammps");
    if (ranks < 1 || ranks > 4096) throw InputError("--ranks", std::to_string(ranks), "1 .. 4096");
    lammps::EngineOptions o;
    o.run.ranks = ranks;
    o.run.lmp = lmp;
    o.run.parse_only = !parse_only.empty();
    if (!parse_only.empty()) dir = parse_only;
    else if (!lammps_dir.empty()) dir = lammps_dir;
    else if (!stem.empty() && beside.empty()) {
      // No output file to put the runs beside: a temporary directory, removed when the command ends.
      dir = lammps::fresh_deck_dir((std::filesystem::temp_directory_path() / "x").string(), "dustcake-" + stem);
      temporary = std::make_shared<TempDir>(dir);
    } else if (!stem.empty())
      dir = lammps::fresh_deck_dir(beside, stem);
    o.root = dir;
    return std::make_unique<lammps::LammpsEngine>(o);
  }

  /// JSON keys common to every run: engine, and for LAMMPS lammps_dir, ranks, parse_only, not_mapped (the
  /// sub-models dropped or replaced) and unavailable (keys without a value on this engine).
  Json json(const experiments::Engine& e, const std::vector<std::string>& not_mapped,
            const std::vector<std::string>& unavailable) const {
    Json out = Json::object();
    out["engine"] = e.name();
    if (e.name() == "embedded") return out;
    out["lammps_dir"] = dir;
    out["lammps_dir_kept"] = !temporary;  // false: a temporary directory, removed at the end (--lammps-dir keeps it)
    out["ranks"] = ranks;
    out["parse_only"] = !parse_only.empty();
    Json nm = Json::array(), u = Json::array();
    for (const auto& s : not_mapped) nm.push_back(s);
    for (const auto& s : unavailable) u.push_back(s);
    out["not_mapped"] = nm;
    out["unavailable"] = u;
    return out;
  }
  /// JSON keys of one run of a command with several (LAMMPS: its lammps_dir).
  Json run_json(const experiments::Engine& e, const std::string& run) const {
    Json out = Json::object();
    if (e.name() != "embedded") out["lammps_dir"] = dir + "/" + run;
    return out;
  }
  /// A line for the text output ("" for the embedded engine).
  std::string describe(const experiments::Engine& e) const {
    if (e.name() == "embedded") return "";
    return "engine: LAMMPS (" + std::to_string(ranks) + " rank" + (ranks > 1 ? "s" : "") + "), runs in " + dir +
           (parse_only.empty() ? "" : " (parsed only)") +
           (temporary ? " (temporary, removed at the end; keep them with --lammps-dir DIR)" : "");
  }
};

/// Appends the keys of `b` to object `a`.
inline void merge_json(Json& a, const Json& b) {
  for (const auto& [k, v] : b.as_object()) a[k] = v;
}

}  // namespace dustcake::cli
