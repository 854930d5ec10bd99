// The engine on aggregates from the builders: a BPCA aggregate hit by a monomer. Many contacts
// roll, slide, form and break; the energy balance must close.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/nbody/system.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using Eigen::Vector3d;

TEST_CASE("BPCA aggregate hit by a monomer at 3 m/s: contacts form, roll and slide, the balance closes") {
  aggregate::BuildOptions b;
  b.kind = aggregate::Kind::bpca;
  b.grains = 60;
  b.seed = 5;
  auto agg = aggregate::build(b);
  const double r0 = b.radius;
  // Projectile: a monomer coming from +x, aimed 0.3 r0 off the centre of the outermost grain, 1 r0 of gap.
  std::size_t outer = 0;
  for (std::size_t k = 0; k < agg.size(); ++k)
    if (agg.position[k].x() > agg.position[outer].x()) outer = k;
  const Vector3d t = agg.position[outer];
  agg.position.emplace_back(t.x() + 3 * r0, t.y() + 0.3 * r0, t.z());
  agg.radius.push_back(r0);
  agg.material.push_back(0);
  EngineOptions o;
  o.model = ModelConfig{};  // jkr + wada springs, no damping, no asperities
  System sys(agg, o);
  const int p = static_cast<int>(sys.size()) - 1;
  sys.set_velocity(p, Vector3d(-3.0, 0, 0));
  sys.refresh_forces();
  const double B0 = sys.energies().balance(), K0 = sys.energies().kinetic();
  const long contacts0 = static_cast<long>(sys.contacts().size());
  sys.run(4000);  // ~ 80 normal periods
  const auto E = sys.energies();
  MESSAGE("onsets " << sys.events().onsets << ", ruptures " << sys.events().ruptures << ", rolling "
                    << E.dissipated.rolling / K0 << " K0, sliding " << E.dissipated.sliding / K0
                    << " K0, balance error " << std::abs(E.balance() - B0) / K0 << " K0; contacts " << contacts0
                    << " -> " << sys.contacts().size());
  CHECK(sys.events().onsets >= 1);
  CHECK(E.dissipated.rolling + E.dissipated.sliding + E.dissipated.twisting > 0);
  CHECK(E.dissipated.event == 0.0);
  CHECK(std::abs(E.balance() - B0) < 5e-3 * K0);
}
