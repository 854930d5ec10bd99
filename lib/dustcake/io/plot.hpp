#pragma once
// Minimal dependency-free SVG plots for validation figures and `table show`. Linear or log axes,
// lines and markers, optional y error bands, legend. Files are written atomically.
#include <limits>
#include <string>
#include <vector>

namespace dustcake::io {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> y_lo, y_hi;  ///< optional band/error bars (same length as y), drawn as a shaded band
  bool line = true;                ///< connect points
  bool markers = false;            ///< draw circles at points
  std::string color;               ///< CSS colour; empty = automatic palette
  bool dashed = false;
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::vector<Series> series;
  int width = 720, height = 480;
  /// Optional fixed axis limits (NaN = automatic).
  double xmin = std::numeric_limits<double>::quiet_NaN(), xmax = std::numeric_limits<double>::quiet_NaN();
  double ymin = std::numeric_limits<double>::quiet_NaN(), ymax = std::numeric_limits<double>::quiet_NaN();
};

/// Renders the plot as an SVG document. Non-finite points (and non-positive ones on log axes) are skipped.
std::string render_svg(const PlotSpec& spec);
/// render_svg + write_file_atomic.
void write_svg(const PlotSpec& spec, const std::string& path);

}  // namespace dustcake::io
