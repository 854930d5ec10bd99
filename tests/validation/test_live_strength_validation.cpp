// Long validation run of the strength forks of the live compression state (docs/validation.md "Tensile and shear
// strength of the live state"): the campaign's 100-grain periodic PD08 silica RBD cake (seed 1) compressed at the
// campaign rate, forked at phi 0.3 into uniaxial tension, pure shear, a half-rate tension and the zero-strain control,
// as `table build` did at campaign revision 7 (the forks at 10 x the compression's rate). Minutes of CPU.
#include <doctest/doctest.h>

#include <cmath>

#include "dustcake/core/material.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"
#include "dustcake/tables/laws.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

TEST_CASE("live strength: silica at phi 0.3 passes its peak, the points that pass the control and the rate check "
          "are of the order of Tatsuuma et al. 2019") {
  const Material m = find_material("silica-pd08");
  const double r0 = m.default_radius;
  const double rate = tables::campaign_strain_rate(m, r0);
  int shipped = 0;
  for (std::uint64_t seed : {1, 2}) {
    const auto cake = tables::campaign_aggregate("rbd", "silica-pd08", r0, 100, seed);
    IsotropicSetup s;
    s.model = nbody::preset_for("default", m);
    s.edge_speed = rate * isotropic_initial_box(cake).length().mean();
    s.probe_phi = {0.3};
    s.probe.max_strain = 0.02;
    s.probe.modulus_strain = 1e-4;
    s.strength.phi = {0.3};
    // Campaign revision 7's fork rate, 10 x the compression's, and its strain limit 0.3 for tension and shear
    // (revision 9 forks at tables::strength_rate_factor = 1.25 x, the tension to 0.45, the shear to 0.15): the
    // assertions below are the figures measured so on these 100-grain cakes; at slower forks the shear's peak lies
    // beyond the strain limit (docs/validation.md "The strength forks' strain rate").
    constexpr double revision7_factor = 10.0, revision7_max_strain = 0.3;
    s.strength.strain_rate = revision7_factor * rate;
    s.strength.max_strain = revision7_max_strain;
    s.strength.flow_hi = 0;  // no flow stress (revision 9's)
    s.strength.stress_fraction = tables::strength_stress_fraction;
    s.strength.smoothing_strain = tables::strength_smoothing_strain;
    s.strength.min_strain = tables::strength_min_strain;
    s.max_filling_factor = 0.305;
    const auto r = run_isotropic(cake, s, false);
    REQUIRE(r.probes.size() == 1);
    const auto& st = r.probes.front().strength;
    REQUIRE(st.run);
    const double T = st.tension.peak_stress;
    const double lit = tables::laws::tatsuuma2019_tensile(m, r0).value(r.probes.front().filling_factor);
    MESSAGE("silica seed ", seed, " phi ", r.probes.front().filling_factor, ": P ", r.probes.front().pressure,
            " Pa; tension peak ", T, " Pa at ", st.tension.peak_strain, " (passed ", st.tension.peak_passed,
            "); half rate ", st.tension_half.peak_stress, " Pa (change ", st.rate_change, "); shear peak ",
            st.shear.peak_stress, " Pa at ", st.shear.peak_strain, "; control change ", st.control.change,
            " Pa of a rise ", st.control.signal, " Pa; T / Tatsuuma 2019 = ", T / lit);
    // Past the peak inside the run: a later sample fell below half of it.
    CHECK(LiveStrengthResult::passed(st.tension));
    CHECK(st.tension.peak_strain < 0.95 * revision7_max_strain);
    CHECK(LiveStrengthResult::passed(st.shear));
    // The table ships a point only when halving the rate moves it < 10 % and the held control changes < 10 % of the
    // rise (tables::strength_checks); those are of the order of the published law (not a fit: ice BCCA there).
    if (st.rate_change < tables::strength_rate_tolerance && st.control.ratio() < tables::strength_control_tolerance) {
      ++shipped;
      CHECK(T / lit > 0.1);
      CHECK(T / lit < 10.0);
    }
  }
  CHECK(shipped >= 1);
}
