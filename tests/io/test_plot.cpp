// SVG plots as a reader of papers expects them: legend outside the frame, shaded ranges, bands reaching zero
// on a log axis drawn to the bottom, error bars, labels in words and symbols, reference curves.
#include <doctest/doctest.h>

#include <cmath>
#include <regex>
#include <string>

#include "dustcake/io/plot.hpp"
#include "dustcake/tables/demo.hpp"
#include "dustcake/tables/plot.hpp"
#include "support/approx.hpp"

using namespace dustcake;

namespace {

/// The numbers of attribute `attr` of the first element of class `cls`.
double attr_of(const std::string& svg, const std::string& cls, const std::string& attr) {
  const std::regex re("class=\"" + cls + "\"[^>]*?" + attr + "=\"([-0-9.e]+)\"");
  std::smatch m;
  REQUIRE_MESSAGE(std::regex_search(svg, m, re), "no " << cls << " with " << attr);
  return std::stod(m[1]);
}

/// Translation x of the legend group.
double legend_x(const std::string& svg) {
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, std::regex("class=\"legend\" transform=\"translate\\(([-0-9.e]+),")));
  return std::stod(m[1]);
}

int count(const std::string& s, const std::string& part) {
  int n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

io::Series line(const std::string& label, double scale) {
  io::Series s;
  s.label = label;
  for (int i = 1; i <= 50; ++i) {
    s.x.push_back(0.01 * i);
    s.y.push_back(scale * i * i);
  }
  return s;
}

}  // namespace

TEST_CASE("plot: the legend stands right of the frame, never over the data, no legend, no extra width") {
  io::PlotSpec spec;
  spec.series = {line("a long label of the first series", 1), line("b", 2)};
  const std::string svg = io::render_svg(spec);
  const double frame_right = attr_of(svg, "frame", "x") + attr_of(svg, "frame", "width");
  CHECK(legend_x(svg) >= frame_right);
  // The figure grows by the legend; the frame keeps its size.
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, std::regex("<svg [^>]*width=\"([0-9.]+)\"")));
  CHECK(std::stod(m[1]) > spec.width);
  CHECK(count(svg, "a long label of the first series") == 1);
  io::PlotSpec bare;
  bare.series = {line("", 1)};
  const std::string b = io::render_svg(bare);
  CHECK(b.find("class=\"legend\"") == std::string::npos);
  REQUIRE(std::regex_search(b, m, std::regex("<svg [^>]*width=\"([0-9.]+)\"")));
  CHECK(std::stod(m[1]) == bare.width);
}

TEST_CASE("plot: a shaded x range lies inside the frame at its data coordinates and has a legend entry") {
  io::PlotSpec spec;
  spec.series = {line("curve", 1)};
  spec.x_spans.push_back({0.1, 0.3, "simulated range"});
  const std::string svg = io::render_svg(spec);
  const double fx = attr_of(svg, "frame", "x"), fw = attr_of(svg, "frame", "width");
  const double sx = attr_of(svg, "span", "x"), sw = attr_of(svg, "span", "width");
  CHECK(sx > fx);
  CHECK(sx + sw < fx + fw);
  // x axis from 0.01 to 0.5 (+2 % padding): the span covers (0.3 - 0.1) / (span of the axis) of the frame.
  const double axis = (0.5 - 0.01) * 1.04;
  CHECK_REL(sw, fw * 0.2 / axis, 1e-4);  // the SVG prints 6 digits
  CHECK(svg.find("simulated range") != std::string::npos);
}

TEST_CASE("plot: on a log axis a band whose lower edge reaches zero is drawn to the bottom of the frame") {
  io::PlotSpec spec;
  spec.logy = true;
  io::Series s = line("with band", 1);
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    s.y_hi.push_back(2 * s.y[i]);
    s.y_lo.push_back(i < 10 ? -s.y[i] : 0.5 * s.y[i]);  // the first ten lower edges below zero
  }
  spec.series = {s};
  const std::string svg = io::render_svg(spec);
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, std::regex("class=\"band\" d=\"([^\"]+)\"")));
  const std::string d = m[1];
  // 50 upper points + 50 lower points: none dropped.
  CHECK(count(d, ",") == 100);
  const double bottom = attr_of(svg, "frame", "y") + attr_of(svg, "frame", "height");
  char buf[64];
  std::snprintf(buf, sizeof buf, ",%g", bottom);
  CHECK(count(d, buf) == 10);  // exactly the ten points whose lower edge is <= 0
  // The same with error bars instead of a band.
  spec.series[0].error_bars = true;
  const std::string e = io::render_svg(spec);
  CHECK(count(e, "class=\"errorbar\"") == 50);
  CHECK(e.find("class=\"band\"") == std::string::npos);
}

TEST_CASE("plot: table plots label the axes in words and symbols, shade the simulated range, overlay references") {
  const tables::Table t = tables::synthetic_demo_table(3, "plot test");
  const tables::Quantity& q = *t.find("compressive_strength");
  CHECK(tables::symbol_text("Sigma") == "Σ");
  CHECK(tables::symbol_text("c_s") == "c_s");
  tables::PlotOptions opt;
  tables::ReferenceCurve lab;
  lab.kind = tables::ReferenceCurve::Kind::laboratory;
  lab.label = "laboratory points";
  lab.phi = {0.15, 0.2, 0.3};
  lab.value = {50, 150, 600};
  lab.value_lo = {40, 120, 500};
  lab.value_hi = {60, 180, 700};
  tables::ReferenceCurve law;
  law.label = "published law";
  law.phi = {0.1, 0.5};
  law.value = {20, 2e4};
  opt.references = {lab, law};
  const io::PlotSpec spec = tables::quantity_plot(t, q, opt);
  CHECK(spec.xlabel == "filling factor φ");
  CHECK(spec.ylabel == tables::axis_label(q));
  CHECK(spec.ylabel.find("compressive strength") == 0);
  CHECK(spec.ylabel.find("[Pa]") != std::string::npos);
  REQUIRE(spec.x_spans.size() == 1);
  CHECK(spec.x_spans[0].lo == q.valid_phi_min);
  CHECK(spec.x_spans[0].hi == q.valid_phi_max);
  const std::string svg = io::render_svg(spec);
  CHECK(svg.find("laboratory points") != std::string::npos);
  CHECK(svg.find("published law") != std::string::npos);
  CHECK(count(svg, "class=\"errorbar\"") == 3);
  CHECK(svg.find("stroke-dasharray") != std::string::npos);
  CHECK(svg.find("filling factor φ") != std::string::npos);
  // Without references or shading, the old call still works.
  tables::PlotOptions plain;
  plain.shade_valid_range = false;
  CHECK(tables::quantity_plot(t, q, plain).x_spans.empty());
}
