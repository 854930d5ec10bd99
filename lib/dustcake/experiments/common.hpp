#pragma once
// Helpers shared by the experiments: equal grains, model configuration <-> checkpoint, engine state -> aggregate snapshot, cross-section measures. SI units.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

/// Equal grains of radius r and one material at the positions x, no contacts listed.
aggregate::Aggregate equal_grains(const std::vector<Eigen::Vector3d>& x, double r, const std::string& material);

/// The embedded engine on `grains` (materials in aggregate order) with a model and time-step fraction, its
/// forces evaluated (the set-up done).
std::unique_ptr<nbody::System> make_system(const aggregate::Aggregate& grains, const std::vector<Material>& materials,
                                           const nbody::ModelConfig& model, double dt_fraction);

/// Grain-grain contacts of a system (flat-wall contacts left out).
long grain_contacts(const nbody::System& sys);
/// Total volume of spheres of these radii [m^3].
double grain_volume(const std::vector<double>& radius);

void store_model(Checkpoint& c, const nbody::ModelConfig& m);
nbody::ModelConfig load_model(const Checkpoint& c);

/// The grains `keep` of the system as an aggregate (positions now, radii, materials of `base`), with the
/// grain-grain contacts among them and their contact pointers (lab frame = body frame of the snapshot) and
/// twisting angles. Flat-wall contacts are dropped.
aggregate::Aggregate snapshot(const nbody::System& sys, const aggregate::Aggregate& base, const std::vector<int>& keep);

/// Cross-section measures of grains projected on the xy plane (docs/experiments.md "Cross-section"):
///  * hull: area of the convex hull of the projected centres, Minkowski-expanded by the mean radius r:
///    A = A_hull + P_hull r + pi r^2 (exact for a convex polygon grown by a disc) [m^2];
///  * gyration: the uniform disc with the same lateral second moment, A = 2 pi <rho^2> + growth by r,
///    i.e. pi (sqrt(2 <rho^2>) + r)^2 about the centroid [m^2].
struct CrossSection {
  double hull = 0, gyration = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};
CrossSection cross_section(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                           const std::vector<int>& which);

/// Convex hull (counter-clockwise, Andrew's monotone chain) of 2D points; area and perimeter.
struct Hull2 {
  std::vector<Eigen::Vector2d> vertices;
  double area = 0, perimeter = 0;
};
Hull2 convex_hull(std::vector<Eigen::Vector2d> pts);

}  // namespace dustcake::experiments
