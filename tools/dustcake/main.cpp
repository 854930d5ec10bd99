// dustcake command-line tool: thin subcommands over the library.
//
// Exit codes (docs/cli.md "Exit codes"): 0 success (also --help, --version); 2 usage error (a bad option, value,
// unknown command, an output that is one of the inputs: CLI11's parse errors and dustcake::InputError); 1 runtime
// failure (a file that cannot be read or written, a simulation or fit that fails: every other dustcake::Error and
// the system's errors); 3 internal error (a bug: please report it). With --json anywhere on the command line an
// error is also printed as one JSON object on stdout (the human line still goes to stderr).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/version.hpp"

namespace {

constexpr int kExitRuntime = 1, kExitUsage = 2, kExitInternal = 3;

/// Levenshtein distance (for "did you mean").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// Follows the subcommand words of argv down the tree; at the first word that names no subcommand of a group,
/// returns "unknown command `WORD`" with " (did you mean `NAME`?)" for the closest subcommand name within edit
/// distance 2 (or a third of its length); "" when every word names a subcommand.
std::string suggestion(CLI::App& app, int argc, char** argv) {
  CLI::App* cur = &app;
  for (int k = 1; k < argc; ++k) {
    const std::string w = argv[k];
    if (w.empty() || w[0] == '-') continue;
    const auto subs = cur->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return "";
    CLI::App* next = nullptr;
    for (auto* s : subs)
      if (s->get_name() == w) next = s;
    if (next) {
      cur = next;
      continue;
    }
    std::string best;
    std::size_t best_d = 1000;
    for (auto* s : subs) {
      if (s->get_name().empty()) continue;
      const std::size_t d = edit_distance(w, s->get_name());
      if (d < best_d) best_d = d, best = s->get_name();
    }
    const std::size_t limit = std::max<std::size_t>(2, best.size() / 3);
    const std::string group = cur == &app ? "command" : "`" + cur->get_name() + "` subcommand";
    if (!best.empty() && best_d <= limit) return "unknown " + group + " `" + w + "` (did you mean `" + best + "`?)";
    return "unknown " + group + " `" + w + "`";
  }
  return "";
}

/// An option given with an empty value (`--radius ""`) is an error, never the default. Installed on every option
/// that takes a value, in every subcommand.
void refuse_empty_values(CLI::App& app) {
  for (auto* opt : app.get_options()) {
    if (opt->get_type_size_max() <= 0 || opt->get_items_expected_max() <= 0) continue;  // flags
    const std::string name = opt->get_name();
    opt->check(CLI::Validator(
        [name](std::string& v) -> std::string {
          if (v.empty()) return "an empty value is not allowed (omit the option to get its default)";
          return "";
        },
        "", "non-empty"));
  }
  for (auto* sub : app.get_subcommands([](CLI::App*) { return true; })) refuse_empty_values(*sub);
}

bool wants_json(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::string(argv[k]) == "--json") return true;
  return false;
}

int report(int argc, char** argv, int code, const std::string& kind, const std::string& message,
           const dustcake::Json* details = nullptr) {
  std::cerr << "dustcake: " << (code == kExitInternal ? "internal error" : "error") << ": " << message << "\n";
  if (wants_json(argc, argv)) {
    dustcake::Json j = dustcake::Json::object();
    j["error"] = message;
    j["kind"] = kind;
    j["exit_code"] = code;
    if (details && details->is_object())
      for (const auto& [k, v] : details->as_object())
        if (!j.find(k)) j[k] = v;
    std::cout << j.dump() << "\n";
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dustcake: contact physics of micron-sized dust grains -> material tables for porous-dust SPH"};
  app.set_version_flag("--version", std::string("dustcake ") + dustcake::version_string + " (" + dustcake::git_sha + ")");
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 2 usage error, 1 runtime failure, 3 internal error (docs/cli.md).");
  dustcake::cli::setup_analytic(app);
  dustcake::cli::setup_materials(app);
  dustcake::cli::setup_aggregate(app);
  dustcake::cli::setup_compress(app);
  dustcake::cli::set_command_line(argc, argv);
  dustcake::cli::setup_table(app);
  dustcake::cli::setup_collide(app);
  dustcake::cli::setup_wave_aggregate(dustcake::cli::setup_wave(app));
  dustcake::cli::setup_vibrate(app);
  dustcake::cli::setup_lammps(app);
  dustcake::cli::setup_plot(app);
  dustcake::cli::setup_tensile(app);
  dustcake::cli::setup_validate(app);
  dustcake::cli::setup_calibrate(app);
  refuse_empty_values(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::string msg = e.what();
    // CLI11 checks required options before it reports unknown ones: an unknown option is named first.
    const auto extras = app.remaining(true);
    std::string unknown;
    for (const auto& x : extras)
      if (!x.empty() && x[0] == '-') unknown += (unknown.empty() ? "" : ", ") + x;
    if (dynamic_cast<const CLI::RequiredError*>(&e) && !unknown.empty()) msg = "unknown option(s): " + unknown;
    if (dynamic_cast<const CLI::ExtrasError*>(&e) || dynamic_cast<const CLI::RequiredError*>(&e))
      if (const auto s = suggestion(app, argc, argv); !s.empty() && unknown.empty()) msg = s;
    report(argc, argv, kExitUsage, "usage", msg);
    std::cerr << "Run with --help for the options.\n";
    return kExitUsage;
  } catch (const dustcake::InputError& e) {
    return report(argc, argv, kExitUsage, "usage", e.what());
  } catch (const dustcake::cli::DetailedError& e) {
    return report(argc, argv, kExitRuntime, "runtime", e.what(), &e.details());
  } catch (const dustcake::Error& e) {
    return report(argc, argv, kExitRuntime, "runtime", e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return report(argc, argv, kExitRuntime, "runtime", e.what());
  } catch (const std::bad_alloc&) {
    return report(argc, argv, kExitRuntime, "runtime", "out of memory");
  } catch (const std::exception& e) {
    return report(argc, argv, kExitInternal, "internal", e.what());
  }
  return 0;
}
