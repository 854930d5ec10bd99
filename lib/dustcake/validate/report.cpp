// The report of `dustcake validate`: JSON, Markdown, self-contained HTML (plots inline), SVG files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/validate/validate.hpp"

namespace dustcake::validate {

std::string to_string(Status s) {
  switch (s) {
    case Status::pass: return "pass";
    case Status::fail: return "fail";
    case Status::skipped: return "skipped";
    case Status::comparison: return "comparison";
  }
  return "?";
}

void Check::decide(bool extra) {
  const bool ok = std::isfinite(analytic) && std::isfinite(simulated) && std::isfinite(tolerance) &&
                  std::abs(simulated - analytic) <= tolerance;
  status = ok && extra ? Status::pass : Status::fail;
}

namespace {
Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(); }

std::string g(double v, int digits = 6) {
  if (!std::isfinite(v)) return "-";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

double rel_error(const Check& c) {
  if (!std::isfinite(c.simulated) || !std::isfinite(c.analytic)) return NAN;
  return c.analytic != 0 ? (c.simulated - c.analytic) / std::abs(c.analytic) : c.simulated - c.analytic;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string md_cell(const std::string& s) {
  std::string o;
  for (char ch : s) o += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return o;
}

std::string verdict(const Check& c) {
  switch (c.status) {
    case Status::pass: return "pass";
    case Status::fail: return "**FAIL**";
    case Status::skipped: return "skipped";
    case Status::comparison: return "comparison";
  }
  return "?";
}
}  // namespace

Json Check::json() const {
  Json o = Json::object();
  o["name"] = name;
  o["title"] = title;
  o["analytic"] = number_or_null(analytic);
  o["simulated"] = number_or_null(simulated);
  o["unit"] = unit;
  o["tolerance"] = number_or_null(tolerance);
  o["tolerance_source"] = tolerance_source;
  o["relative_error"] = number_or_null(status == Status::skipped ? NAN : rel_error(*this));
  if (status == Status::pass || status == Status::fail) o["pass"] = pass();
  else o["pass"] = Json();
  o["status"] = to_string(status);
  o["command"] = command;
  if (!note.empty()) o["note"] = note;
  if (!plot.empty()) o["plot"] = plot;
  return o;
}

int Report::count(Status s) const {
  int n = 0;
  for (const auto& c : checks) n += c.status == s;
  return n;
}

Json Report::json() const {
  Json o = Json::object();
  o["material"] = material;
  o["radius_m"] = radius;
  o["engine"] = engine;
  o["suite"] = full ? "full" : "quick";
  Json a = Json::array();
  for (const auto& c : checks) a.push_back(c.json());
  o["checks"] = a;
  o["passed"] = count(Status::pass);
  o["failed"] = count(Status::fail);
  o["skipped"] = count(Status::skipped);
  o["comparisons"] = count(Status::comparison);
  o["elapsed_s"] = elapsed_s;
  o["dustcake_version"] = std::string(version_string) + " (" + git_sha + ")";
  return o;
}

std::string Report::markdown() const {
  std::ostringstream m;
  m << "# dustcake validate: " << material << ", r0 = " << g(radius) << " m\n\n"
    << "Engine `" << engine << "`, suite `" << (full ? "full" : "quick") << "`, dustcake " << version_string << " ("
    << git_sha << "); " << count(Status::pass) << " passed, " << count(Status::fail) << " failed, "
    << count(Status::skipped) << " skipped, " << count(Status::comparison) << " comparisons; " << g(elapsed_s, 3)
    << " s.\n\n"
    << "Each check: the closed form (`contact/`, the functions the engine also calls) beside the engine's "
       "measurement of the same thing; it passes when |simulated - analytic| <= tolerance, the tolerance derived "
       "from the run's numerics (below each check).\n\n"
    << "| check | analytic | simulated | unit | rel. error | tolerance (rel.) | result |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const auto& c : checks) {
    const double tr = std::isfinite(c.tolerance) && c.analytic != 0 ? c.tolerance / std::abs(c.analytic) : NAN;
    m << "| `" << c.name << "` | " << g(c.analytic) << " | " << g(c.simulated) << " | " << c.unit << " | "
      << g(rel_error(c), 3) << " | " << g(c.tolerance, 3) << (std::isfinite(tr) ? " (" + g(tr, 2) + ")" : "")
      << " | " << verdict(c) << " |\n";
  }
  m << "\n(rel. error: (simulated - analytic)/|analytic|, or the difference where the analytic value is 0.)\n\n";
  for (const auto& c : checks) {
    m << "## `" << c.name << "`\n\n" << md_cell(c.title) << ".\n\n";
    if (c.status == Status::skipped) {
      m << "Skipped: " << c.note << "\n\n";
      continue;
    }
    m << "- analytic " << g(c.analytic, 9) << " " << c.unit << ", simulated " << g(c.simulated, 9) << " " << c.unit
      << ": **" << to_string(c.status) << "**\n";
    if (c.status != Status::comparison) m << "- tolerance " << g(c.tolerance, 3) << " " << c.unit << ": " << c.tolerance_source << "\n";
    if (!c.note.empty()) m << "- " << c.note << "\n";
    m << "- reproduce: `" << c.command << "`\n";
    if (!c.plot.empty()) m << "\n![" << c.name << "](" << c.plot << ")\n";
    m << "\n";
  }
  return m.str();
}

std::string Report::html() const {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>dustcake validate: " << html_escape(material)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;}table{border-collapse:collapse;}"
       "td,th{border:1px solid #ccc;padding:3px 6px;font-size:90%;}td.num{text-align:right;font-family:monospace;}"
       ".pass{color:#070;}.fail{color:#b00;font-weight:bold;}.skipped{color:#777;}.comparison{color:#036;}"
       "code{font-size:90%;}</style></head><body>\n"
    << "<h1>dustcake validate: " << html_escape(material) << ", r0 = " << g(radius) << " m</h1>\n<p>Engine <code>"
    << html_escape(engine) << "</code>, suite <code>" << (full ? "full" : "quick") << "</code>, dustcake "
    << version_string << " (" << git_sha << "); " << count(Status::pass) << " passed, " << count(Status::fail)
    << " failed, " << count(Status::skipped) << " skipped, " << count(Status::comparison) << " comparisons; "
    << g(elapsed_s, 3) << " s.</p>\n"
    << "<table><tr><th>check</th><th>analytic</th><th>simulated</th><th>unit</th><th>rel. error</th><th>tolerance</th>"
       "<th>result</th></tr>\n";
  for (const auto& c : checks)
    h << "<tr><td><a href=\"#" << c.name << "\"><code>" << c.name << "</code></a></td><td class=\"num\">"
      << g(c.analytic) << "</td><td class=\"num\">" << g(c.simulated) << "</td><td>" << html_escape(c.unit)
      << "</td><td class=\"num\">" << g(rel_error(c), 3) << "</td><td class=\"num\">" << g(c.tolerance, 3)
      << "</td><td class=\"" << to_string(c.status) << "\">" << to_string(c.status) << "</td></tr>\n";
  h << "</table>\n";
  for (const auto& c : checks) {
    h << "<h2 id=\"" << c.name << "\"><code>" << c.name << "</code> <span class=\"" << to_string(c.status) << "\">"
      << to_string(c.status) << "</span></h2>\n<p>" << html_escape(c.title) << ".</p><ul>\n";
    if (c.status == Status::skipped) {
      h << "<li>Skipped: " << html_escape(c.note) << "</li></ul>\n";
      continue;
    }
    h << "<li>analytic " << g(c.analytic, 9) << " " << html_escape(c.unit) << ", simulated " << g(c.simulated, 9)
      << " " << html_escape(c.unit) << "</li>\n";
    if (c.status != Status::comparison)
      h << "<li>tolerance " << g(c.tolerance, 3) << " " << html_escape(c.unit) << ": "
        << html_escape(c.tolerance_source) << "</li>\n";
    if (!c.note.empty()) h << "<li>" << html_escape(c.note) << "</li>\n";
    h << "<li>reproduce: <code>" << html_escape(c.command) << "</code></li></ul>\n";
    if (c.figure) {
      // Inline SVGs share one id space: give each plot's clip path its own id.
      std::string svg = io::render_svg(*c.figure);
      const std::string id = "plotarea-" + c.name;
      for (const std::string from : {"id=\"plotarea\"", "url(#plotarea)"}) {
        const std::string to = from[0] == 'i' ? "id=\"" + id + "\"" : "url(#" + id + ")";
        for (auto at = svg.find(from); at != std::string::npos; at = svg.find(from, at + to.size()))
          svg.replace(at, from.size(), to);
      }
      h << svg << "\n";
    }
  }
  h << "</body></html>\n";
  return h.str();
}

void write_report(const Report& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("validate: cannot create the report directory " + dir + ": " + ec.message());
  for (const auto& c : r.checks)
    if (c.figure && !c.plot.empty()) io::write_svg(*c.figure, dir + "/" + c.plot);
  io::write_file_atomic(dir + "/report.json", r.json().dump() + "\n");
  io::write_file_atomic(dir + "/report.md", r.markdown());
  io::write_file_atomic(dir + "/report.html", r.html());
}

}  // namespace dustcake::validate
