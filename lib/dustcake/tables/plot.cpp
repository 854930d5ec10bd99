#include "dustcake/tables/plot.hpp"

#include <utility>

#include "dustcake/tables/fits.hpp"

namespace dustcake::tables {

std::string symbol_text(const std::string& symbol) {
  static const std::pair<const char*, const char*> greek[] = {
      {"Sigma", "Σ"}, {"sigma", "σ"}, {"phi", "φ"},   {"Phi", "Φ"},   {"rho", "ρ"},   {"alpha", "α"},
      {"gamma", "γ"}, {"delta", "δ"}, {"Delta", "Δ"}, {"theta", "θ"}, {"nu", "ν"},    {"mu", "μ"},
      {"tau", "τ"},   {"xi", "ξ"},    {"eta", "η"},   {"kappa", "κ"}, {"lambda", "λ"}, {"epsilon", "ε"}};
  for (const auto& [name, letter] : greek)
    if (symbol == name) return letter;
  return symbol;
}

namespace {
std::string in_words(const std::string& name) {
  std::string words = name;
  for (char& c : words)
    if (c == '_') c = ' ';
  return words;
}
}  // namespace

std::string axis_label(const Quantity& q) {
  std::string s = in_words(q.name);
  if (!q.symbol.empty()) {
    s += ' ';
    s += symbol_text(q.symbol);
  }
  if (!q.unit.empty()) {
    s += " [";
    s += q.unit;
    s += ']';
  }
  return s;
}

io::PlotSpec quantity_plot(const Table& t, const Quantity& q, const PlotOptions& options) {
  io::PlotSpec spec;
  spec.title = t.material.name + ": " + in_words(q.name);
  spec.xlabel = "filling factor φ";
  spec.ylabel = axis_label(q);
  spec.logy = q.interpolation == Interpolation::pchip_loglog || q.interpolation == Interpolation::linear_loglog;
  if (options.shade_valid_range && q.valid_phi_max > q.valid_phi_min)
    spec.x_spans.push_back({q.valid_phi_min, q.valid_phi_max, "simulated range", "#808080", 0.12});
  io::Series curve;
  curve.label = "table (" + to_string(q.interpolation) + ")";
  if (!q.sigma.empty()) curve.label += " ± 1σ";
  const double a = t.phi.front(), b = t.phi.back();
  for (int i = 0; i <= 400; ++i) {
    const double phi = a + (b - a) * i / 400.0;
    const auto e = evaluate(t, q, phi);
    curve.x.push_back(phi);
    curve.y.push_back(e.value);
    if (e.has_sigma) {
      curve.y_lo.push_back(e.value - e.sigma);  // may reach zero: drawn to the bottom on a log axis
      curve.y_hi.push_back(e.value + e.sigma);
    }
  }
  spec.series.push_back(curve);
  for (const auto& s : t.provenance.samples)
    if (options.raw_samples && s.quantity == q.name) {
      io::Series pts;
      pts.label = "simulated samples";
      pts.line = false;
      pts.markers = true;
      pts.x = s.phi;
      pts.y = s.value;
      spec.series.push_back(pts);
    }
  for (const auto& f : t.fits) {
    if (f.quantity != q.name) continue;
    io::Series fc;
    fc.label = "fit " + f.name;
    fc.dashed = true;
    for (int i = 0; i <= 200; ++i) {
      const double phi = f.phi_min + (f.phi_max - f.phi_min) * i / 200.0;
      fc.x.push_back(phi);
      fc.y.push_back(fit_value(f, phi));
    }
    spec.series.push_back(fc);
  }
  for (const auto& r : options.references) {
    io::Series s;
    s.label = r.label;
    s.x = r.phi;
    s.y = r.value;
    if (r.value_lo.size() == r.value.size() && r.value_hi.size() == r.value.size()) {
      s.y_lo = r.value_lo;
      s.y_hi = r.value_hi;
    }
    if (r.kind == ReferenceCurve::Kind::laboratory) {
      s.line = false;
      s.markers = true;
      s.open_markers = true;
      s.error_bars = true;
      s.color = r.color.empty() ? "#404040" : r.color;
    } else {
      s.dashed = true;
      s.color = r.color.empty() ? "#000000" : r.color;
    }
    spec.series.push_back(std::move(s));
  }
  for (const auto& e : options.extra) spec.series.push_back(e);
  return spec;
}

void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const PlotOptions& options) {
  io::write_svg(quantity_plot(t, q, options), out);
}

void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const std::vector<io::Series>& extra,
                   bool raw_samples) {
  PlotOptions o;
  o.raw_samples = raw_samples;
  o.extra = extra;
  plot_quantity(t, q, out, o);
}

}  // namespace dustcake::tables
