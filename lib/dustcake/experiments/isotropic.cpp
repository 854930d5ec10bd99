#include "dustcake/experiments/isotropic.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/experiments/checkpoint.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

IsotropicSetup::IsotropicSetup() : model(pd08_model()) {}

nbody::PeriodicBox isotropic_initial_box(const aggregate::Aggregate& agg, double margin) {
  if (agg.size() < 1) throw InputError("aggregate", "0 grains", ">= 1 grain");
  double r0 = 0;
  for (double r : agg.radius) r0 += r;
  r0 /= static_cast<double>(agg.size());
  nbody::PeriodicBox box;
  // Open directions: bounding box (centres +- r) + margin; periodic directions: the aggregate's own box.
  const double m = margin > 0 ? margin : 2.0 * r0;
  box.lo = agg.position[0];
  box.hi = agg.position[0];
  for (std::size_t i = 0; i < agg.size(); ++i) {
    box.lo = box.lo.cwiseMin(agg.position[i] - Eigen::Vector3d::Constant(agg.radius[i] + m));
    box.hi = box.hi.cwiseMax(agg.position[i] + Eigen::Vector3d::Constant(agg.radius[i] + m));
  }
  for (int d = 0; d < 3; ++d)
    if (agg.periodic[static_cast<std::size_t>(d)]) {
      box.lo[d] = agg.box_lo[d];
      box.hi[d] = agg.box_hi[d];
    }
  box.periodic = {true, true, true};
  return box;
}

IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const IsotropicSetup& s, bool progress,
                              const IsotropicObserver& observer) {
  require_in_range("--speed", s.edge_speed, 0.0, 100.0, "m/s");
  require_in_range("--margin", s.margin, 0.0, 1e-3, "m", true);
  require_in_range("--max-filling-factor", s.max_filling_factor, 0.0, 0.74);
  require_in_range("--max-pressure", s.max_pressure, 0.0, 1e12, "Pa");
  if (s.sample_steps < 1) throw InputError("sample steps", std::to_string(s.sample_steps), ">= 1");
  if (agg.size() < 2) throw InputError("aggregate", std::to_string(agg.size()) + " grains", ">= 2 grains");
  double r0 = 0, vol = 0;
  for (double r : agg.radius) {
    r0 += r;
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  r0 /= static_cast<double>(agg.size());
  const nbody::PeriodicBox box = isotropic_initial_box(agg, s.margin);
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  // Built with the aggregate's own periodic directions, so that listed contacts across its boundary are formed
  // with the minimum image; the full periodic box replaces that box at once.
  nbody::System sys(agg, opt);
  sys.set_periodic_box(box);
  sys.refresh_forces();
  IsotropicResult res;
  res.grains = agg.size();
  res.dt = sys.dt();
  Progress bar("compress --periodic", progress);
  double sumP = 0;
  long nP = 0;
  while (true) {
    const nbody::PeriodicBox& b = sys.periodic_box();
    const double L = b.length().mean();
    sys.step();
    sys.scale_periodic_box((L - s.edge_speed * sys.dt()) / L);
    ++res.steps;
    sumP += sys.virial_pressure();
    ++nP;
    if (res.steps % s.sample_steps != 0) continue;
    IsotropicSample x;
    x.time = sys.time();
    x.edge = sys.periodic_box().length().mean();
    x.volume = sys.periodic_box().volume();
    x.filling_factor = vol / x.volume;
    x.pressure = sumP / static_cast<double>(nP);
    sumP = 0;
    nP = 0;
    long cc = 0;
    for (const auto& c : sys.contacts())
      if (!c.wall()) ++cc;
    x.coordination = 2.0 * static_cast<double>(cc) / static_cast<double>(agg.size());
    res.samples.push_back(x);
    if (observer) observer(x);
    std::ostringstream os;
    os.precision(3);
    os << "P = " << x.pressure << " Pa  phi = " << x.filling_factor;
    bar.update(x.filling_factor / s.max_filling_factor, os.str());
    if (x.filling_factor >= s.max_filling_factor) {
      res.stop_reason = "filling factor reached --max-filling-factor";
      break;
    }
    if (x.pressure >= s.max_pressure) {
      res.stop_reason = "pressure reached --max-pressure";
      break;
    }
    if (s.max_time > 0 && sys.time() >= s.max_time) {
      res.stop_reason = "simulated time reached --max-time";
      break;
    }
    if (x.edge < 8.0 * r0) {
      res.stop_reason = "box edge below 8 monomer radii";
      break;
    }
  }
  bar.finish();
  return res;
}

}  // namespace dustcake::experiments
