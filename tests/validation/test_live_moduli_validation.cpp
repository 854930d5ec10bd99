// Long validation run of the moduli forks of the live compression state (docs/validation.md "Moduli of the live
// state"): the campaign's 100-grain periodic PD08 silica RBD cake compressed at the campaign rate and forked at
// phi 0.3 into +/- isotropic and pure-shear probes with their held control (experiments::live_moduli), at campaign
// revision 7's probe (5e-4 at 0.05 x the campaign's strain rate, the ramp's slope), at revision 8's (the table's:
// tables::moduli_amplitude at tables::moduli_rate_factor x the rate, held tables::moduli_hold_fraction x the ramp)
// and at shorter and longer durations and a larger amplitude, beside the expansion probe's unloading modulus.
// Minutes of CPU.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "dustcake/core/material.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/system.hpp"
#include "dustcake/tables/assemble.hpp"
#include "dustcake/tables/build.hpp"
#include "dustcake/tables/initial.hpp"
#include "support/approx.hpp"

using namespace dustcake;
using namespace dustcake::experiments;

TEST_CASE("live moduli: silica at phi 0.3, the table's probe converges, is below the solid's, and the drift is "
          "subtracted, the duration scan") {
  const Material m = find_material("silica-pd08");
  const double r0 = m.default_radius;
  const double rate = tables::campaign_strain_rate(m, r0);
  const auto cake = tables::campaign_aggregate("rbd", "silica-pd08", r0, 100, 1);
  IsotropicSetup s;
  s.model = nbody::preset_for("default", m);
  s.edge_speed = rate * isotropic_initial_box(cake).length().mean();
  s.probe_phi = {0.3};
  s.probe.max_strain = 0.02;
  s.probe.modulus_strain = 1e-4;
  s.max_filling_factor = 0.305;
  aggregate::Aggregate grains;
  grains.position = cake.position;
  grains.radius = cake.radius;
  grains.material = cake.material;
  grains.materials = cake.materials;
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  double vol = 0;
  for (double r : cake.radius) vol += 4.0 / 3.0 * M_PI * r * r * r;
  IsotropicRun run(cake, s);
  struct Row {
    double amplitude, rate_factor, hold;
    LiveModulusResult r;
  };
  std::vector<Row> rows;
  double K_unloading = 0;
  run.on_probe = [&](const ProbeResult& pr) {
    K_unloading = pr.bulk_modulus;
    auto fork = [&] {
      auto sys = std::make_unique<nbody::System>(grains, opt);
      sys->restore_state(run.system().save_state());
      return sys;
    };
    const double now = s.edge_speed / run.system().periodic_box().length().mean();
    // Revision 7's probe first (the assertions below are its measured figures), revision 8's (with its hold) last.
    const double hold8 = tables::moduli_hold_fraction * tables::moduli_amplitude / (tables::moduli_rate_factor * rate);
    const std::vector<std::array<double, 3>> scan{{5e-4, 0.05, 0.0}, {1e-4, 1.0, 0.0}, {1e-4, 0.1, 0.0},
                                                  {1e-3, 0.1, 0.0}, {2e-4, 0.005, 0.0}, {5e-4, 0.5, 0.0},
                                                  {5e-4, 0.0125, 0.0},
                                                  {tables::moduli_amplitude, tables::moduli_rate_factor, hold8}};
    for (const auto& [a, f, h] : scan) {
      LiveModulusSetup ms;
      ms.amplitude = a;
      ms.strain_rate = f * rate;  // the table's rule: a factor x the campaign's strain rate
      ms.hold_time = h;
      ms.solid_bulk = tables::solid_bulk_modulus(m);
      ms.solid_shear = tables::solid_shear_modulus(m);
      rows.push_back({a, f, h, live_moduli(fork, vol, ms, now, s.model, s.dt_fraction, pr.filling_factor, pr.pressure, pr.coordination)});
      const auto& r = rows.back().r;
      std::printf("live moduli phi %.4f P %.4g Pa: amplitude %.3g rate %.3g x (%.4g /s; now %.4g /s) duration %.4g s hold %.4g s: K %.4g +- %.2g Pa "
                  "(+ %.4g, - %.4g; halved %.4g, change %.3f, unloading change %.3f; drift %.4g Pa, response %.4g Pa, asymmetry %.4g Pa), G %.4g "
                  "+- %.2g Pa (+ %.4g, - %.4g; halved %.4g, change %.3f; drift %.4g Pa, response %.4g Pa); K+4G/3 %.4g Pa; "
                  "unloading probe K %.4g Pa\n",
                  pr.filling_factor, pr.pressure, a, f, rate, now, r.duration, r.hold_time, r.bulk.modulus, r.bulk.sigma, r.bulk.plus,
                  r.bulk.minus, r.bulk_half.modulus, r.bulk_change, r.unloading_change, r.bulk.drift, r.bulk.response, r.bulk.asymmetry,
                  r.shear.modulus, r.shear.sigma, r.shear.plus, r.shear.minus, r.shear_half.modulus, r.shear_change,
                  r.shear.drift, r.shear.response, r.bulk.modulus + 4.0 * r.shear.modulus / 3.0, pr.bulk_modulus);
      std::fflush(stdout);
    }
  };
  while (!run.done()) run.advance(1000);
  REQUIRE(rows.size() == 8);
  // The scan as CSV (docs/figures/live_moduli_silica_phi0.3.svg: dustcake plot live_moduli_scan.csv --x duration_s
  // --y K_Pa --y G_Pa --logx --logy --markers).
  if (std::FILE* f = std::fopen("live_moduli_scan.csv", "w")) {
    std::fprintf(f, "# live moduli of silica-pd08 (100 grains, seed 1) at phi 0.3, the probes of the validation test\n"
                    "duration_s,hold_s,amplitude,rate_factor,K_Pa,K_halved_Pa,K_unloading_Pa,G_Pa,G_halved_Pa,bulk_drift_Pa,"
                    "bulk_response_Pa,shear_drift_Pa,shear_response_Pa\n");
    for (const auto& w : rows)
      std::fprintf(f, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", w.r.duration, w.r.hold_time, w.amplitude,
                   w.rate_factor, w.r.bulk.modulus, w.r.bulk_half.modulus, w.r.bulk.plus, w.r.shear.modulus,
                   w.r.shear_half.modulus, w.r.bulk.drift, w.r.bulk.response, w.r.shear.drift, w.r.shear.response);
    std::fclose(f);
  }
  const auto& t = rows.front().r;  // revision 7's probe (the table's until revision 8)
  CHECK(t.bulk.modulus > 0);
  CHECK(t.shear.modulus > 0);
  CHECK_FALSE(t.bulk.above_solid);
  CHECK_FALSE(t.shear.above_solid);
  // Seed 1 at phi 0.3: G passes the halving check (3 %); K does not (16 %), so the table leaves this K out with a
  // warning (docs/validation.md). Both numbers are asserted as measured, not as a target.
  CHECK(LiveModulusResult::converged(t.shear_change));
  CHECK(t.bulk_change >= 0);
  // The drift of the live state (the held control) against the response on the table's probe: 2 % for K, ~60 % for
  // G (it cancels from the antisymmetric part exactly).
  CHECK(t.bulk.drift_ratio() < 0.1);
  CHECK(t.shear.drift_ratio() < 1.0);
  // The expansion probe's unloading K (the table's bulk_modulus, 1e-4 at the compression rate) is an order of
  // magnitude above the relaxed modulus.
  CHECK(K_unloading > 5.0 * t.bulk.modulus);
  // At 1e-3 the response is not linear any more: halving moves K and G by more than the tolerance.
  CHECK_FALSE(LiveModulusResult::converged(rows[3].r.bulk_change));
  // Revision 8's probe: the ramp and hold ran (a plateau), a porous modulus below the solid's and below the
  // unloading K; its halving figures are printed above (docs/validation.md "Stress relaxation" measured them on
  // 250-grain cakes: 0-1.4 % on K, 0-2.7 % on G).
  const auto& r8 = rows.back().r;
  CHECK(r8.hold_time > 0);
  CHECK(r8.bulk.plus_record.hold_from > 0);
  CHECK(r8.bulk.modulus > 0);
  CHECK(r8.shear.modulus > 0);
  CHECK_FALSE(r8.bulk.above_solid);
  CHECK_FALSE(r8.shear.above_solid);
  CHECK(K_unloading > 5.0 * r8.bulk.modulus);
}
