// `dustcake plot FILE.csv --x COL --y COL [--y COL ...] -o OUT.svg`: an SVG plot of columns of a CSV file
// ('#' lines are comments, the first other line names the columns). Used to regenerate docs/figures from the
// CSV files other subcommands write.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_paths.hpp"
#include "commands.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/io/atomic_file.hpp"
#include "dustcake/io/plot.hpp"

namespace dustcake::cli {

namespace {
struct PlotOptions {
  std::string file, x, out, title, xlabel, ylabel;
  std::vector<std::string> y, labels;
  std::string group;  // optional: one series per distinct value of this column
  bool logx = false, logy = false, markers = false;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

void run_plot(const PlotOptions& o) {
  Files().in("FILE", o.file).out("--output", o.out).check();
  std::istringstream in(io::read_file(o.file));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = split(line);
      continue;
    }
    rows.push_back(split(line));
    // A ragged row (more or fewer cells than the header) is an error, never skipped or misread.
    if (rows.back().size() != header.size())
      throw IoError(o.file + ":" + std::to_string(line_no) + ": " + std::to_string(rows.back().size()) +
                    " cells where the header has " + std::to_string(header.size()));
  }
  if (header.empty()) throw IoError(o.file + ": no header line");
  if (rows.empty()) throw IoError(o.file + ": no data rows after the header");
  auto col = [&](const std::string& name) -> std::size_t {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    std::string names;
    for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
    throw InputError("column", "\"" + name + "\"", "one of " + names);
  };
  const std::size_t cx = col(o.x);
  io::PlotSpec spec;
  spec.title = o.title.empty() ? o.file : o.title;
  spec.xlabel = o.xlabel.empty() ? o.x : o.xlabel;
  spec.ylabel = o.ylabel;
  spec.logx = o.logx;
  spec.logy = o.logy;
  auto num = [&](const std::string& s, const std::string& what) {
    try {
      std::size_t pos = 0;
      const double v = std::stod(s, &pos);
      if (pos != s.size()) throw std::invalid_argument(s);
      if (!std::isfinite(v)) throw IoError(o.file + ": non-finite " + what + " \"" + s + "\"");
      return v;
    } catch (const IoError&) {
      throw;
    } catch (const std::exception&) {
      throw IoError(o.file + ": non-numeric " + what + " \"" + s + "\"");
    }
  };
  for (std::size_t k = 0; k < o.y.size(); ++k) {
    const std::size_t cy = col(o.y[k]);
    if (o.group.empty()) {
      io::Series s;
      s.label = k < o.labels.size() ? o.labels[k] : o.y[k];
      s.markers = o.markers;
      for (const auto& r : rows) {
        if (r.size() <= std::max(cx, cy)) continue;
        s.x.push_back(num(r[cx], o.x));
        s.y.push_back(num(r[cy], o.y[k]));
      }
      spec.series.push_back(s);
    } else {
      const std::size_t cg = col(o.group);
      std::vector<std::string> groups;
      for (const auto& r : rows)
        if (r.size() > cg && std::find(groups.begin(), groups.end(), r[cg]) == groups.end()) groups.push_back(r[cg]);
      for (const auto& g : groups) {
        io::Series s;
        s.label = (o.y.size() > 1 ? o.y[k] + ", " : std::string()) + g;
        s.markers = o.markers;
        for (const auto& r : rows) {
          if (r.size() <= std::max({cx, cy, cg}) || r[cg] != g) continue;
          s.x.push_back(num(r[cx], o.x));
          s.y.push_back(num(r[cy], o.y[k]));
        }
        spec.series.push_back(s);
      }
    }
  }
  if (spec.ylabel.empty() && o.y.size() == 1) spec.ylabel = o.y[0];
  // A logarithmic axis has no place for zero or negative values: refused, never dropped silently.
  for (const auto& ser : spec.series)
    for (std::size_t k = 0; k < ser.x.size(); ++k) {
      if (o.logx && !(ser.x[k] > 0))
        throw InputError("--logx", o.x + " = " + format_number(ser.x[k]), "x > 0 on a logarithmic axis (row " +
                                                                        std::to_string(k + 1) + " of " + ser.label + ")");
      if (o.logy && !(ser.y[k] > 0))
        throw InputError("--logy", ser.label + " = " + format_number(ser.y[k]), "y > 0 on a logarithmic axis (row " +
                                                                              std::to_string(k + 1) + ")");
    }
  io::write_svg(spec, o.out);
}
}  // namespace

void setup_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "SVG plot of columns of a CSV file (as the other subcommands write them)");
  cmd->add_option("FILE", o->file, "CSV file ('#' comment lines, then a header line)")->required();
  cmd->add_option("--x", o->x, "Column for the x axis")->required();
  cmd->add_option("--y", o->y, "Column(s) for the y axis (repeat for several series)")->required();
  cmd->add_option("--label", o->labels, "Legend label per --y (default: the column name)");
  cmd->add_option("--group", o->group, "One series per distinct value of this column");
  cmd->add_option("-o,--output", o->out, "SVG file to write (atomically)")->required();
  cmd->add_option("--title", o->title, "Plot title");
  cmd->add_option("--xlabel", o->xlabel, "x-axis label");
  cmd->add_option("--ylabel", o->ylabel, "y-axis label");
  cmd->add_flag("--logx", o->logx, "Logarithmic x axis");
  cmd->add_flag("--logy", o->logy, "Logarithmic y axis");
  cmd->add_flag("--markers", o->markers, "Draw markers at the points");
  cmd->callback([o] { run_plot(*o); });
}

}  // namespace dustcake::cli
