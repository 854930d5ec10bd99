// The engine's force kernels (nbody/kernels.hpp): the specialised (devirtualised, and for one pair type
// vectorised) kernels compute bitwise the numbers of the generic path, on systems that exercise every branch the
// vector groups hand back to the scalar path (ruptures, formations, Wada slips, the closed-form a(delta)).
#include <doctest/doctest.h>

#include <random>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/kernels.hpp"
#include "dustcake/nbody/system.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;

struct Run {
  std::vector<Vector3d> x, v, w;
  Energies E;
  EventCounts ev;
  ForceKernel kernel;
  std::vector<double> P;  // the virial pressure after every step (with a box rescaling per step)
  long rebuilds = 0;
};

// How a run rescales its periodic box after every step (none; step() then scale_periodic_box(); step_scaled()).
enum class Scaling { none, separate, fused };

// A bonded simple-cubic block (optionally periodic, optionally with a second radius) with violent random
// velocities and spins, so that contacts slip, break and form within the run.
Run run(const std::string& preset, const std::string& damping, bool generic, bool periodic, bool two_radii, int steps,
        Scaling scaling = Scaling::none, const Vector3d& factors = Vector3d::Ones()) {
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  auto agg = aggregate::bonded_cubic_block(7, 7, 7, 2 * r0 - 1.3 * p.jkr.delta0, r0, "silica-pd08");
  if (periodic) {
    const double a = 2 * r0 - 1.3 * p.jkr.delta0;
    agg.box_lo = Vector3d::Constant(-0.5 * a);
    agg.box_hi = Vector3d::Constant(6.5 * a);
    for (auto& x : agg.position) x -= agg.position.front();
    agg.periodic = {true, true, true};
  }
  if (two_radii) agg.radius[7] *= 0.999;  // a second species: two more pair types, the scalar specialised path
  EngineOptions opt;
  apply_preset(preset, opt.model);
  if (!damping.empty()) opt.model[Kind::damping] = damping;
  opt.generic_kernel = generic;
  System sys(agg, opt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 0.6);
  for (int i = 0; i < static_cast<int>(sys.size()); ++i) {
    sys.set_velocity(i, Vector3d(N(rng), N(rng), N(rng)));
    sys.set_angular_velocity(i, Vector3d(N(rng), N(rng), N(rng)) / r0);
  }
  std::vector<double> P;
  for (int k = 0; k < steps; ++k) {
    if (scaling == Scaling::none) {
      sys.step();
      continue;
    }
    if (scaling == Scaling::fused) {
      sys.step_scaled(factors);
    } else {
      sys.step();
      sys.scale_periodic_box(factors);
    }
    P.push_back(sys.virial_pressure());
  }
  return Run{sys.positions(), sys.velocities(), sys.angular_velocities(), sys.energies(), sys.events(), sys.force_kernel(),
             P, sys.neighbor_rebuilds()};
}

void same(const Run& a, const Run& b) {
  CHECK(a.x == b.x);
  CHECK(a.v == b.v);
  CHECK(a.w == b.w);
  CHECK(a.E.balance() == b.E.balance());
  CHECK(a.E.dissipated.rolling == b.E.dissipated.rolling);
  CHECK(a.E.dissipated.sliding == b.E.dissipated.sliding);
  CHECK(a.E.dissipated.twisting == b.E.dissipated.twisting);
  CHECK(a.E.dissipated.damping == b.E.dissipated.damping);
  CHECK(a.ev.onsets == b.ev.onsets);
  CHECK(a.ev.ruptures == b.ev.ruptures);
}
}  // namespace

TEST_CASE("force kernels: the registry names the specialised combinations, anything else is generic") {
  ModelConfig c;  // the elastic preset
  CHECK(force_kernel(c) == ForceKernel::jkr_wada);
  c[Kind::damping] = "pd08";
  CHECK(force_kernel(c) == ForceKernel::jkr_pd08_wada);
  apply_preset("default", c);  // the paper's model: the asperities act at onsets only, no kernel of their own
  CHECK(force_kernel(c) == ForceKernel::jkr_pd08_wada);
  apply_preset("lammps-2021", c);
  CHECK(force_kernel(c) == ForceKernel::lammps_2021);
  c[Kind::damping] = "viscoelastic";
  CHECK(force_kernel(c) == ForceKernel::generic);
  CHECK(force_kernel(ModelConfig::normal_only()) == ForceKernel::generic);
}

TEST_CASE("force kernels: specialised and vectorised kernels give bitwise the generic path's trajectory") {
  struct Case {
    std::string preset, damping;
    ForceKernel kernel;
  };
  for (const Case& c : {Case{"elastic", "", ForceKernel::jkr_wada}, Case{"elastic", "pd08", ForceKernel::jkr_pd08_wada},
                        Case{"default", "", ForceKernel::jkr_pd08_wada},
                        Case{"lammps-2021", "", ForceKernel::lammps_2021}}) {
    for (bool periodic : {false, true})
      for (bool two : {false, true}) {
        CAPTURE(c.preset);
        CAPTURE(c.damping);
        CAPTURE(periodic);
        CAPTURE(two);
        const Run g = run(c.preset, c.damping, true, periodic, two, 60);
        const Run s = run(c.preset, c.damping, false, periodic, two, 60);
        CHECK(g.kernel == ForceKernel::generic);
        CHECK(s.kernel == c.kernel);
        // the run exercises the event and slip paths
        CHECK(s.ev.ruptures > 0);
        CHECK(s.ev.onsets > 0);
        if (c.preset != "lammps-2021") CHECK(s.E.dissipated.rolling + s.E.dissipated.sliding > 0);
        same(g, s);
      }
  }
}

TEST_CASE("periodic box: step_scaled is bitwise step() followed by scale_periodic_box()") {
  // Shrinks fast enough that the rescaling alone triggers neighbour rebuilds, an anisotropic one, and an
  // expansion; with the violent velocities of the block, contacts form and break in the same steps
  // as the box moves (in the anisotropic and expanding runs).
  long ruptures = 0, onsets = 0;
  for (const Vector3d& f : std::vector<Vector3d>{Vector3d::Constant(0.9995), Vector3d(0.9990, 1.0, 1.0004),
                                                 Vector3d::Constant(1.0005)})
    for (const std::string preset : {"default", "lammps-2021"}) {
      CAPTURE(preset);
      CAPTURE(f.transpose());
      const Run a = run(preset, "", false, true, false, 60, Scaling::separate, f);
      const Run b = run(preset, "", false, true, false, 60, Scaling::fused, f);
      ruptures += b.ev.ruptures;
      onsets += b.ev.onsets;
      same(a, b);
      CHECK(a.P == b.P);
      CHECK(a.rebuilds == b.rebuilds);
      if (f.minCoeff() < 1.0) CHECK(b.rebuilds > 1);
    }
  CHECK(ruptures > 0);
  CHECK(onsets > 0);
}
