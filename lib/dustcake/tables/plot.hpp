#pragma once
// SVG plot of one table quantity (`table show`, `table build --plot-prefix`): the table curve (dense evaluation
// with the table's interpolation) with its sigma band, the simulated (validated) range shaded, the raw samples,
// the fits of that quantity, reference curves (laboratory data, published laws) and extra series. Axes are
// labelled in words and symbols ("filling factor φ", "compressive strength Σ [Pa]"); the legend is outside.
#include <string>
#include <vector>

#include "dustcake/io/plot.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

/// A curve from outside the simulation to compare the table with, in SI and the quantity's unit.
struct ReferenceCurve {
  enum class Kind {
    laboratory,  ///< measured points: open squares, with error bars when value_lo/value_hi are given
    published    ///< a law or fit from the literature: a dark dashed line
  };
  Kind kind = Kind::published;
  std::string label;                       ///< legend text, e.g. "Blum & Schräpler 2004 (laboratory)"
  std::vector<double> phi, value;          ///< filling factor [1], value [unit of the quantity]
  std::vector<double> value_lo, value_hi;  ///< optional 1-sigma range of each point (same length)
  std::string color;                       ///< empty: black (published) / dark grey (laboratory)
};

struct PlotOptions {
  bool raw_samples = true;                   ///< the simulated points behind the quantity
  bool shade_valid_range = true;             ///< shade [valid_phi_min, valid_phi_max] ("simulated range")
  std::vector<ReferenceCurve> references;    ///< drawn over the table
  std::vector<io::Series> extra;             ///< anything else, drawn last
};

/// Axis label of a quantity in words and symbol: "compressive strength Σ [Pa]" (name with spaces, the
/// quantity's symbol with Greek names as letters, its unit).
std::string axis_label(const Quantity& q);
/// A symbol with Greek names as letters: "Sigma" -> "Σ", "phi" -> "φ", "c_s" stays.
std::string symbol_text(const std::string& symbol);

io::PlotSpec quantity_plot(const Table& t, const Quantity& q, const PlotOptions& options);
void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const PlotOptions& options);
/// The older form: extra series and the raw-samples switch.
void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const std::vector<io::Series>& extra = {},
                   bool raw_samples = true);

}  // namespace dustcake::tables
