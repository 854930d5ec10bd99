#include "dustcake/tables/plot.hpp"

#include "dustcake/tables/fits.hpp"

namespace dustcake::tables {

/// Plot of one quantity: table curve (dense PCHIP evaluation), sigma band, raw samples, fit.
void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const std::vector<io::Series>& extra,
                   bool raw_samples) {
  io::PlotSpec spec;
  spec.title = t.material.name + ": " + q.name;
  spec.xlabel = "filling factor phi";
  spec.ylabel = q.name + " [" + q.unit + "]";
  spec.logy = q.interpolation == Interpolation::pchip_loglog || q.interpolation == Interpolation::linear_loglog;
  io::Series curve;
  curve.label = "table (" + to_string(q.interpolation) + ")";
  const double a = t.phi.front(), b = t.phi.back();
  for (int i = 0; i <= 400; ++i) {
    const double phi = a + (b - a) * i / 400.0;
    const auto e = evaluate(t, q, phi);
    curve.x.push_back(phi);
    curve.y.push_back(e.value);
    if (e.has_sigma) {
      curve.y_lo.push_back(e.value - e.sigma);
      curve.y_hi.push_back(e.value + e.sigma);
    }
  }
  spec.series.push_back(curve);
  for (const auto& s : t.provenance.samples)
    if (raw_samples && s.quantity == q.name) {
      io::Series pts;
      pts.label = "raw samples";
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
  for (const auto& e : extra) spec.series.push_back(e);
  io::write_svg(spec, out);
}

}  // namespace dustcake::tables
