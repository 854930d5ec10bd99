#pragma once
// Minimal dependency-free SVG plots for validation figures and `table show`, drawn as a reader of papers
// expects them: linear or log axes labelled by the caller in words and symbols ("filling factor φ",
// "compressive strength Σ [Pa]"), the legend outside the data (right of the frame), shaded x ranges behind
// the data (e.g. the simulated range), y bands (a band whose lower edge reaches zero or below on a log axis
// is drawn down to the bottom of the frame instead of being dropped), error bars, and reference curves
// (laboratory points, published laws) styled apart from the simulation. Files are written atomically.
#include <limits>
#include <string>
#include <vector>

namespace dustcake::io {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> y_lo, y_hi;  ///< optional band/error bars (same length as y)
  bool line = true;                ///< connect points
  bool markers = false;            ///< draw a marker at each point
  std::string color;               ///< CSS colour; empty = automatic palette
  bool dashed = false;
  bool error_bars = false;         ///< draw y_lo..y_hi as vertical bars at the points instead of a band
  bool open_markers = false;       ///< hollow markers (squares): laboratory data in the tables' plots
};

/// A shaded x range behind the data, with its legend entry (e.g. "simulated range").
struct Span {
  double lo = 0, hi = 0;
  std::string label;
  std::string color = "#808080";
  double opacity = 0.12;
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::vector<Series> series;
  std::vector<Span> x_spans;
  int width = 720, height = 480;  ///< of the frame and its axes; a legend widens the figure
  /// Optional fixed axis limits (NaN = automatic).
  double xmin = std::numeric_limits<double>::quiet_NaN(), xmax = std::numeric_limits<double>::quiet_NaN();
  double ymin = std::numeric_limits<double>::quiet_NaN(), ymax = std::numeric_limits<double>::quiet_NaN();
};

/// Renders the plot as an SVG document. Non-finite points (and non-positive ones on log axes) are skipped;
/// band edges at or below zero on a log y axis are drawn at the bottom of the frame. Elements carry classes
/// (frame, legend, span, band, errorbar, series) for tests and styling.
std::string render_svg(const PlotSpec& spec);
/// render_svg + write_file_atomic.
void write_svg(const PlotSpec& spec, const std::string& path);

}  // namespace dustcake::io
