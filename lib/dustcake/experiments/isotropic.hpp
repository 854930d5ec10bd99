#pragma once
// Isotropic compression in a periodic box whose edges shrink slowly (the method of the later literature for
// large aggregates, e.g. Seizinger et al. 2012 / Kataoka et al. 2013; docs/experiments.md "Isotropic
// compression"). The aggregate sits in a periodic box (its own box if periodic in x, y and z, otherwise its
// bounding box plus a margin; in the directions where it is periodic, e.g. x and y of a laterally periodic RBD
// cake, its own box edges are kept and only the open directions get bounding box + margin); every step the box shrinks affinely about its centre so that its mean edge
// decreases by edge_speed dt, with an affine remap of
// the positions (System::scale_periodic_box). Pressure from the virial (System::virial_pressure):
// P = (1/3V) [sum m v^2 + sum r_ij . F_ij]; filling factor phi = sum (4/3) pi r^3 / V (overlap lenses are
// counted twice, an error ~ 3 delta0/(2 r0) phi_coordination ~ 1e-3). SI units. No checkpoints yet.
#include <functional>
#include <string>
#include <vector>

#include "dustcake/aggregate/aggregate.hpp"
#include "dustcake/nbody/periodic.hpp"
#include "dustcake/nbody/registry.hpp"

namespace dustcake::experiments {

struct IsotropicSetup {
  double edge_speed = 0.05;        ///< the mean box edge shrinks at this rate [m/s]
  double margin = 0;               ///< open aggregates: box = bounding box (centres +- r) + margin; 0 = 2 r0 [m]
  double max_filling_factor = 0.5; ///< stop when phi reaches this [1]
  double max_pressure = 1e6;       ///< stop when the (sample-mean) virial pressure reaches this [Pa]
  double max_time = 0;             ///< stop after this simulated time; 0 = no limit [s]
  long sample_steps = 200;         ///< steps per sample (the pressure is averaged over them)
  nbody::ModelConfig model;        ///< default pd08_model()
  double dt_fraction = 1.0 / 50.0;
  IsotropicSetup();
};

struct IsotropicSample {
  double time = 0, edge = 0, volume = 0;  ///< [s], mean edge [m], [m^3]
  double filling_factor = 0;              ///< [1]
  double pressure = 0;                    ///< virial, mean over the sample's steps [Pa]
  double coordination = 0;                ///< 2 contacts / N
};

struct IsotropicResult {
  std::vector<IsotropicSample> samples;
  long steps = 0;
  double dt = 0;
  std::string stop_reason;
  std::size_t grains = 0;
};

/// Called after each sample is taken (e.g. to append it to a live log); may be empty.
using IsotropicObserver = std::function<void(const IsotropicSample&)>;

/// The periodic box run_isotropic starts from: in the aggregate's periodic directions its own box, in the open
/// ones its bounding box (centres +- r) plus `margin` (0 = 2 r0, r0 the mean radius) on each side.
nbody::PeriodicBox isotropic_initial_box(const aggregate::Aggregate& agg, double margin = 0);

IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const IsotropicSetup& s, bool progress = true,
                              const IsotropicObserver& observer = {});

}  // namespace dustcake::experiments
