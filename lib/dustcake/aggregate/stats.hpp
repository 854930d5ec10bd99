#pragma once
// Aggregate statistics (definitions in docs/aggregates.md, "Statistics"). SI units.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"

namespace dustcake::aggregate {

/// A straight-line fit log y = slope log x + intercept over points (x_k, y_k).
struct PowerFit {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double prefactor = std::numeric_limits<double>::quiet_NaN();  ///< exp(intercept)
  double slope_stderr = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x, y;                                     ///< the points fitted
};
PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

struct InnerCylinder {
  double radius = 0;        ///< [m]
  double z_lo = 0, z_hi = 0;  ///< [m]
  Eigen::Vector3d axis_point{0.0, 0.0, 0.0};  ///< a point on the (z-parallel) axis [m]
  double filling_factor = 0;         ///< grain volume inside / cylinder volume (exact partial volumes) [1]
  double filling_factor_narrow = 0;  ///< same with radius - r0 (PD08's error estimate) [1]
  double error = 0;                  ///< |filling_factor - filling_factor_narrow| [1]
};

struct ProfileBin {
  double z_lo = 0, z_hi = 0;     ///< [m]
  double filling_factor = 0;     ///< [1]
};

struct StatsOptions {
  std::optional<double> inner_radius;  ///< inner cylinder radius [m] (PD08: 6 um); unset = no inner cylinder
  /// Inner cylinder height range; NaN = the cut's z range, or the grains' extent (centres +- r).
  double inner_z_lo = std::numeric_limits<double>::quiet_NaN(), inner_z_hi = std::numeric_limits<double>::quiet_NaN();
  double profile_dz = 0;  ///< slab thickness of the filling-factor profile along z [m]; 0 = no profile
  std::size_t fit_n_min = 16;  ///< smallest cluster size in the R_g(N) fits [1]
  double radial_dr = 0;   ///< shell thickness of the radial profile about the centre of mass [m]; 0 = none
};

struct Stats {
  std::size_t grains = 0, contacts = 0, substrate_contacts = 0;
  double mean_radius = 0;                 ///< [m]
  double grain_volume = 0;                ///< sum of (4/3) pi r^3 [m^3]
  double filling_factor = std::numeric_limits<double>::quiet_NaN();
  std::string filling_factor_method;      ///< "periodic-box" | "cut-shape" | "rbd-bulk-slab" | "characteristic-radius"
  double reference_volume = 0;            ///< the volume behind filling_factor [m^3]
  double coordination_mean = 0;           ///< 2 M / N (grain-grain contacts) [1]
  std::vector<std::size_t> coordination_histogram;  ///< [k] = number of grains with k contacts
  double radius_of_gyration = 0;          ///< sqrt(<|x - x_cm|^2>) of the centres [m]
  double characteristic_radius = 0;       ///< sqrt(5/3) R_g [m]
  Eigen::Vector3d centre_of_mass{0.0, 0.0, 0.0};
  double fractal_dimension = std::numeric_limits<double>::quiet_NaN();
  std::string fractal_dimension_method;   ///< "rg-hierarchical" | "rg-prefix" | "mass-radius" | "" (none)
  PowerFit fractal_fit;                   ///< the fit behind fractal_dimension
  PowerFit mass_radius_fit;               ///< mass-radius fit (always attempted)
  std::optional<InnerCylinder> inner;
  std::vector<ProfileBin> profile;
  /// Radial profile about the centre of mass: z_lo/z_hi hold the shell radii; filling factor by centre
  /// counting, N_shell (4/3 pi r0^3) / V_shell.
  std::vector<ProfileBin> radial_profile;
};

Stats compute_stats(const Aggregate& a, const StatsOptions& opt = {});

/// Filling factor of an inner cylinder (axis parallel to z through axis_point) with exact partial volumes.
double cylinder_filling_factor(const Aggregate& a, const Eigen::Vector3d& axis_point, double radius, double z_lo,
                               double z_hi);
/// Filling factor of a slab z_lo < z < z_hi of lateral area `area` [m^2] with exact partial volumes.
double slab_filling_factor(const Aggregate& a, double z_lo, double z_hi, double area);

/// Rg of the first n grains for n = 16, 32, 64, ... (and N): the R_g(N) growth curve of an aggregate stored
/// in growth order (PCA, BPCA, BCCA, chains). Returns (n, R_g) pairs.
std::vector<std::pair<double, double>> prefix_gyration(const Aggregate& a, std::size_t n_min = 16);

/// BCCA (hierarchical growth order, N = 2^K): for each level size m = n_min, 2 n_min, ..., N the geometric
/// mean R_g over the N/m consecutive blocks of m grains, each of which is one level-m cluster. (m, R_g) pairs.
std::vector<std::pair<double, double>> block_gyration(const Aggregate& a, std::size_t n_min = 16);

}  // namespace dustcake::aggregate
