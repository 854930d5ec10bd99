#include "dustcake/io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dustcake/core/format.hpp"
#include "dustcake/io/atomic_file.hpp"

namespace dustcake::io {

namespace {

const char* palette(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return c[i % 8];
}


std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// Display width of a label in characters (UTF-8 continuation bytes do not count).
std::size_t chars(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xc0) != 0x80;
  return n;
}

struct Axis {
  bool log = false;
  double lo = 0, hi = 1;  // in transformed space
  double t(double v) const { return log ? std::log10(v) : v; }
  std::vector<double> ticks() const {  // returned in data space
    std::vector<double> out;
    if (log) {
      const int a = static_cast<int>(std::floor(lo)), b = static_cast<int>(std::ceil(hi));
      const int step = std::max(1, (b - a) / 8);
      for (int e = a; e <= b; e += step) {
        if (e >= lo - 1e-9 && e <= hi + 1e-9) out.push_back(std::pow(10.0, e));
      }
      return out;
    }
    const double span = hi - lo;
    const double raw = span / 6.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      if (m * mag >= raw) {
        step = m * mag;
        break;
      }
    }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
    return out;
  }
};

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); }

}  // namespace

std::string render_svg(const PlotSpec& spec) {
  Axis ax, ay;
  ax.log = spec.logx;
  ay.log = spec.logy;
  double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
  for (const auto& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable(s.x[i], ax.log) || !usable(s.y[i], ay.log)) continue;
      xl = std::min(xl, ax.t(s.x[i]));
      xh = std::max(xh, ax.t(s.x[i]));
      yl = std::min(yl, ay.t(s.y[i]));
      yh = std::max(yh, ay.t(s.y[i]));
      if (i < s.y_lo.size() && usable(s.y_lo[i], ay.log)) yl = std::min(yl, ay.t(s.y_lo[i]));
      if (i < s.y_hi.size() && usable(s.y_hi[i], ay.log)) yh = std::max(yh, ay.t(s.y_hi[i]));
    }
  }
  if (!std::isfinite(xl)) { xl = 0; xh = 1; }
  if (!std::isfinite(yl)) { yl = 0; yh = 1; }
  if (std::isfinite(spec.xmin) && usable(spec.xmin, ax.log)) xl = ax.t(spec.xmin);
  if (std::isfinite(spec.xmax) && usable(spec.xmax, ax.log)) xh = ax.t(spec.xmax);
  if (std::isfinite(spec.ymin) && usable(spec.ymin, ay.log)) yl = ay.t(spec.ymin);
  if (std::isfinite(spec.ymax) && usable(spec.ymax, ay.log)) yh = ay.t(spec.ymax);
  if (xh - xl <= 0) { xl -= 0.5; xh += 0.5; }
  if (yh - yl <= 0) { yl -= 0.5; yh += 0.5; }
  const double padx = ax.log ? 0.0 : 0.02 * (xh - xl), pady = 0.05 * (yh - yl);
  ax.lo = xl - padx; ax.hi = xh + padx; ay.lo = yl - pady; ay.hi = yh + pady;

  // Legend entries: series with a label, then spans with a label. The legend stands right of the frame.
  std::size_t widest = 0, entries = 0;
  auto count = [&](const std::string& label) {
    if (label.empty()) return;
    widest = std::max(widest, chars(label));
    ++entries;
  };
  for (const auto& s : spec.series) count(s.label);
  for (const auto& sp : spec.x_spans) count(sp.label);
  const double legend_w = entries ? 56.0 + 6.8 * static_cast<double>(widest) : 0.0;

  const double FW = spec.width, H = spec.height, L = 80, R = 20, T = 40, B = 60;
  const double W = FW + legend_w;           // the figure
  const double right = FW - R;               // right edge of the frame
  const double bottom = H - B;
  auto px = [&](double v) { return L + (ax.t(v) - ax.lo) / (ax.hi - ax.lo) * (right - L); };
  auto py = [&](double v) { return bottom - (ay.t(v) - ay.lo) / (ay.hi - ay.lo) * (bottom - T); };
  // A band edge on a log axis at or below zero: the bottom of the frame (the band reaches down to zero).
  auto py_edge = [&](double v) { return ay.log && std::isfinite(v) && v <= 0.0 ? bottom : py(v); };
  auto edge_ok = [](double v) { return std::isfinite(v); };  // any finite lower edge is drawn (clipped above)

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << (L + right) / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(spec.title) << "</text>\n";
  o << "<clipPath id=\"plotarea\"><rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << right - L << "\" height=\""
    << bottom - T << "\"/></clipPath>\n";
  // shaded x ranges, behind everything
  for (const auto& sp : spec.x_spans) {
    if (!usable(sp.lo, ax.log) || !usable(sp.hi, ax.log) || !(sp.hi > sp.lo)) continue;
    const double a = std::clamp(px(sp.lo), L, right), b = std::clamp(px(sp.hi), L, right);
    o << "<rect class=\"span\" x=\"" << a << "\" y=\"" << T << "\" width=\"" << b - a << "\" height=\"" << bottom - T
      << "\" fill=\"" << sp.color << "\" fill-opacity=\"" << sp.opacity << "\"/>\n";
  }
  // grid and ticks
  for (double tv : ax.ticks()) {
    const double x = px(tv);
    o << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << bottom << "\" stroke=\"#e0e0e0\"/>\n";
    o << "<text x=\"" << x << "\" y=\"" << bottom + 16 << "\" text-anchor=\"middle\">" << num(tv) << "</text>\n";
  }
  for (double tv : ay.ticks()) {
    const double y = py(tv);
    o << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << right << "\" y2=\"" << y << "\" stroke=\"#e0e0e0\"/>\n";
    o << "<text x=\"" << L - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << num(tv) << "</text>\n";
  }
  o << "<rect class=\"frame\" x=\"" << L << "\" y=\"" << T << "\" width=\"" << right - L << "\" height=\"" << bottom - T
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << (L + right) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">" << xml_escape(spec.xlabel)
    << "</text>\n";
  o << "<text transform=\"translate(18," << (T + bottom) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(spec.ylabel) << "</text>\n";
  o << "<g clip-path=\"url(#plotarea)\">\n";
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const auto& s = spec.series[k];
    const std::string col = s.color.empty() ? palette(k) : s.color;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const bool has_band = s.y_lo.size() == n && s.y_hi.size() == n && n > 0;
    if (has_band && !s.error_bars) {
      std::ostringstream up, down;
      bool any = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!usable(s.x[i], ax.log) || !usable(s.y_hi[i], ay.log) || !edge_ok(s.y_lo[i])) continue;
        up << (any ? " L" : "M") << px(s.x[i]) << "," << py(s.y_hi[i]);
        any = true;
      }
      for (std::size_t i = n; i-- > 0;) {
        if (!usable(s.x[i], ax.log) || !usable(s.y_hi[i], ay.log) || !edge_ok(s.y_lo[i])) continue;
        down << " L" << px(s.x[i]) << "," << py_edge(s.y_lo[i]);
      }
      if (any)
        o << "<path class=\"band\" d=\"" << up.str() << down.str() << " Z\" fill=\"" << col
          << "\" fill-opacity=\"0.2\" stroke=\"none\"/>\n";
    }
    if (has_band && s.error_bars) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!usable(s.x[i], ax.log) || !usable(s.y_hi[i], ay.log) || !edge_ok(s.y_lo[i])) continue;
        const double x = px(s.x[i]);
        o << "<path class=\"errorbar\" d=\"M" << x << "," << py(s.y_hi[i]) << " L" << x << "," << py_edge(s.y_lo[i])
          << " M" << x - 3 << "," << py(s.y_hi[i]) << " L" << x + 3 << "," << py(s.y_hi[i]) << "\" stroke=\"" << col
          << "\" stroke-width=\"1\"/>\n";
      }
    }
    if (s.line) {
      std::ostringstream d;
      bool pen = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!usable(s.x[i], ax.log) || !usable(s.y[i], ay.log)) { pen = false; continue; }
        d << (pen ? " L" : " M") << px(s.x[i]) << "," << py(s.y[i]);
        pen = true;
      }
      o << "<path class=\"series\" d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.6\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    }
    if (s.markers) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!usable(s.x[i], ax.log) || !usable(s.y[i], ay.log)) continue;
        if (s.open_markers)
          o << "<rect x=\"" << px(s.x[i]) - 3.5 << "\" y=\"" << py(s.y[i]) - 3.5 << "\" width=\"7\" height=\"7\" fill=\"white\" stroke=\""
            << col << "\" stroke-width=\"1.4\"/>\n";
        else
          o << "<circle cx=\"" << px(s.x[i]) << "\" cy=\"" << py(s.y[i]) << "\" r=\"3\" fill=\"" << col << "\"/>\n";
      }
    }
  }
  o << "</g>\n";
  // legend, right of the frame (never over the data)
  if (entries) {
    const double lx = FW - 4;
    o << "<g class=\"legend\" transform=\"translate(" << lx << "," << T << ")\">\n";
    double ly = 12;
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const auto& s = spec.series[k];
      if (s.label.empty()) continue;
      const std::string col = s.color.empty() ? palette(k) : s.color;
      const bool band = s.y_lo.size() == s.y.size() && !s.y.empty() && !s.error_bars;
      if (band) o << "<rect x=\"4\" y=\"" << ly - 9 << "\" width=\"28\" height=\"10\" fill=\"" << col << "\" fill-opacity=\"0.2\"/>\n";
      if (s.line)
        o << "<line x1=\"4\" y1=\"" << ly - 4 << "\" x2=\"32\" y2=\"" << ly - 4 << "\" stroke=\"" << col
          << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
      if (s.markers) {
        if (s.open_markers)
          o << "<rect x=\"14.5\" y=\"" << ly - 7.5 << "\" width=\"7\" height=\"7\" fill=\"white\" stroke=\"" << col << "\"/>\n";
        else
          o << "<circle cx=\"18\" cy=\"" << ly - 4 << "\" r=\"3\" fill=\"" << col << "\"/>\n";
      }
      o << "<text x=\"38\" y=\"" << ly << "\">" << xml_escape(s.label) << "</text>\n";
      ly += 16;
    }
    for (const auto& sp : spec.x_spans) {
      if (sp.label.empty()) continue;
      o << "<rect x=\"4\" y=\"" << ly - 10 << "\" width=\"28\" height=\"12\" fill=\"" << sp.color << "\" fill-opacity=\""
        << sp.opacity * 2 << "\"/>\n";
      o << "<text x=\"38\" y=\"" << ly << "\">" << xml_escape(sp.label) << "</text>\n";
      ly += 16;
    }
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

void write_svg(const PlotSpec& spec, const std::string& path) { write_file_atomic(path, render_svg(spec)); }

}  // namespace dustcake::io
