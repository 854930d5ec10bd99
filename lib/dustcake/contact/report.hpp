#pragma once
// The closed-form report behind `dustcake analytic`: every closed-form quantity of one pair, as JSON (SI,
// unit in the key) and as a readable table. The CLI only parses options and prints.
#include <string>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/core/json.hpp"
#include "dustcake/core/material.hpp"

namespace dustcake::contact {

struct AnalyticRequest {
  Material material;
  double radius = 0;                    ///< monomer radius r0 [m]
  Geometry geometry = Geometry::sphere_sphere;
  int chain_length = 50;                ///< grains in the chain of eq. 4.29 (>= 2)
  PairOptions options;
  RollingSpring rolling_spring = RollingSpring::pd08;
  ChainSprings chain_springs = ChainSprings::pd08;
  double damping_decay = 0.95;          ///< eq. 4.11: fraction of vibration energy gone ...
  double damping_periods = 100.0;       ///< ... after this many periods
  /// Optional asperity calibration (Poppe et al. 2000 style): sphere-on-flat speed and radius. 0 = use
  /// the material's asperity_epsilon.
  double calibrate_velocity = 0;        ///< [m/s]
  double calibrate_radius = 0;          ///< [m]
  /// Optional impact check of PD08 section 4.2.3: F = mu v / dt, loaded radius, central pressure.
  double impact_velocity = 0;           ///< [m/s]; 0 = skip
  double impact_time = 1e-9;            ///< dt [s]
  double yield_pressure = 104e6;        ///< [Pa]
};

struct ReportRow {
  std::string label, symbol, unit, source;
  double value;
};

struct AnalyticReport {
  Json json;
  std::vector<ReportRow> rows;
  std::string text() const;  ///< aligned table with a header
};

AnalyticReport analytic_report(const AnalyticRequest& req);

/// The JKR force-overlap curve of a pair with its hysteresis path (approach at F = 0 to delta = 0, snap onto
/// the stable branch, rupture at -delta_c), in units of Fc and delta_c, as an SVG plot at `path`.
void write_jkr_curve_svg(const PairProperties& p, const std::string& title, const std::string& path);

/// Radius r/a inside a contact of radius a where the eq. 4.4 pressure equals p_target (outermost crossing) [1].
double pressure_crossing_fraction(const Jkr& jkr, double a, double p_target);

}  // namespace dustcake::contact
