// `dustcake validate`: the closed forms against the engine's measurements for one material and radius, in one
// report (DIR/report.md, DIR/report.html with the plots inline, DIR/report.json, the SVG files). Exit 1 when a
// check fails. Library: lib/dustcake/validate/validate.hpp.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <tuple>
#include <unistd.h>

#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/validate/validate.hpp"
#include "engine_options.hpp"
#include "nbody_options.hpp"

namespace dustcake::cli {

namespace {
struct ValidateOptions {
  GrainOptions grain;
  bool quick = false, full = false, json = false, list = false;
  std::string out, only;
  double dt_fraction = 1.0 / 50.0;
  EngineOptions engine;
};

std::string shell_word(const std::string& s) {
  if (s.find_first_of(" \t'\"$\\") == std::string::npos && !s.empty()) return s;
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

void run_validate(ValidateOptions& o) {
  if (o.list) {
    for (const auto& n : validate::check_names(true)) std::printf("%s\n", n.c_str());
    return;
  }
  if (o.out.empty()) throw InputError("-o", "(none)", "a report directory (DIR/report.md, report.html, report.json)");
  validate::Setup s;
  std::tie(s.material, s.radius) = o.grain.resolve();
  s.full = o.full;
  s.only = o.only;
  s.dt_fraction = o.dt_fraction;
  s.command = "dustcake validate --material " + shell_word(o.grain.material) + " --radius " +
              format_number(s.radius) + "m" + (o.full ? " --full" : "");
  if (o.dt_fraction != 1.0 / 50.0) s.command += " --dt-fraction " + format_number(o.dt_fraction);
  s.validate();
  s.command += o.engine.command_args();
  if (const auto why = o.engine.unavailable(); !why.empty()) s.engine_unavailable = why + ": its checks are not run";
  {
    std::error_code ec;  // the report, and the engine's own runs when it makes files (DIR/<engine>-XXXXXX)
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw IoError("validate: cannot create the report directory " + o.out + ": " + ec.message());
  }
  std::unique_ptr<experiments::Engine> engine;
  if (s.engine_unavailable.empty()) engine = o.engine.make(o.out + "/x", o.engine.selected());
  else engine = std::make_unique<experiments::EmbeddedEngine>();  // not run: every check is skipped
  const bool tty = isatty(fileno(stderr)) != 0;
  auto progress = [&](const std::string& what) {
    if (tty) std::fprintf(stderr, "\rdustcake validate: %-40s", what.c_str());
  };
  validate::Report r;
  if (s.engine_unavailable.empty()) r = validate::run(*engine, s, progress);
  else {
    r = validate::run(*engine, s);
    r.engine = o.engine.selected();
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  validate::write_report(r, o.out);
  if (o.json) {
    std::cout << r.json().dump() << "\n";
  } else {
    std::printf("validate: %s, r0 = %s m, engine %s, %s suite (%.1f s)\n", r.material.c_str(),
                format_number(r.radius).c_str(), r.engine.c_str(), r.full ? "full" : "quick", r.elapsed_s);
    auto g = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", v);
      return std::isfinite(v) ? std::string(b) : std::string("-");
    };
    for (const auto& c : r.checks)
      std::printf("  %-10s %-40s analytic %-13s simulated %-13s %s%s\n", validate::to_string(c.status).c_str(),
                  c.name.c_str(), g(c.analytic).c_str(), g(c.simulated).c_str(), c.unit.c_str(),
                  c.status == validate::Status::skipped ? ("  (" + c.note.substr(0, 70) + ")").c_str() : "");
    std::printf("  %d passed, %d failed, %d skipped, %d comparisons; report: %s/report.html\n",
                r.count(validate::Status::pass), r.count(validate::Status::fail), r.count(validate::Status::skipped),
                r.count(validate::Status::comparison), o.out.c_str());
  }
  if (r.failed()) {
    std::string names;
    for (const auto& c : r.checks)
      if (c.status == validate::Status::fail) names += (names.empty() ? "" : ", ") + c.name;
    throw Error("validate: " + std::to_string(r.count(validate::Status::fail)) + " check(s) failed: " + names +
                " (details in " + o.out + "/report.md)");
  }
}
}  // namespace

void setup_validate(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  auto* cmd = app.add_subcommand("validate",
                                 "Closed forms against the engine for one material: JKR curve, sticking, vibration, "
                                 "tangential thresholds, chain waves, lattice moduli; report in DIR");
  o->grain.bind(cmd);
  auto* q = cmd->add_flag("--quick", o->quick, "The contact-level checks (default; ~1 min on 2 cores)");
  auto* f = cmd->add_flag("--full", o->full, "Adds finer bisections and the comparisons with published laws");
  q->excludes(f);
  cmd->add_option("-o,--output", o->out, "Report directory: report.md, report.html (plots inline), report.json, *.svg");
  cmd->add_option("--only", o->only, "Run one check or group (e.g. jkr, sticking.vcrit_flat_jkr; --list names them)");
  cmd->add_flag("--list", o->list, "List the check names and exit");
  cmd->add_flag("--json", o->json, "Print the report as one JSON object {material, radius_m, checks: [...]}");
  cmd->add_option("--dt-fraction", o->dt_fraction, "Time step as a fraction of the shortest contact period")
      ->capture_default_str();
  o->engine.bind(cmd);
  cmd->callback([o] { run_validate(*o); });
}

}  // namespace dustcake::cli
