#include "dustcake/lammps/mapping.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/lammps/format.hpp"

namespace dustcake::lammps {

namespace {
constexpr std::array<Keyword<MapStatus>, 3> kStatuses{{{MapStatus::exact, "exact"},
                                                       {MapStatus::approximate, "approximate"},
                                                       {MapStatus::not_mappable, "not mappable"}}};
constexpr std::array<Keyword<Damping>, 3> kDampings{
    {{Damping::pd08, "pd08"}, {Damping::none, "none"}, {Damping::viscoelastic, "viscoelastic"}}};
constexpr std::array<Keyword<Twisting>, 3> kTwistings{
    {{Twisting::sds, "sds"}, {Twisting::marshall, "marshall"}, {Twisting::none, "none"}}};
}  // namespace

std::string_view to_string(MapStatus s) { return keyword_of(kStatuses, s); }
std::string_view to_string(Damping d) { return keyword_of(kDampings, d); }
Damping parse_damping(std::string_view s) { return parse_keyword(kDampings, s, "--damping"); }
std::string_view to_string(Twisting t) { return keyword_of(kTwistings, t); }
Twisting parse_twisting(std::string_view s) { return parse_keyword(kTwistings, s, "--twisting"); }

GranularCoefficients map_pair(const Material& m1, double r1, const Material& m2, double r2, const MappingOptions& opt) {
  GranularCoefficients c;
  c.pair = contact::pair_properties(m1, r1, m2, r2, opt.pair);
  const auto& p = c.pair;
  const auto& j = p.jkr;
  const bool wall = std::isinf(r2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto row = [&](std::string q, std::string l, double v, std::string u, MapStatus s, std::string note) {
    c.table.push_back({std::move(q), std::move(l), v, std::move(u), s, std::move(note)});
  };

  // Normal: LAMMPS forms E* = E/(2(1-nu^2)) from one (E, nu) per explicit pair_coeff (mix_stiffnessE(E,E,nu,nu)),
  // so we pass the E that reproduces dustcake's E* exactly (the material may quote E* directly, PD08 Table 4.1).
  // Walls (fix wall/gran, fix wall/gran/region) of this version form E* = E/(2(1-nu)) instead, measured with
  // lmp in tests/lammps/test_probes.cpp ("a grain on a flat wall"); we pass the E that gives our E* there too.
  c.nu = p.nu;
  c.E = wall ? 2.0 * (1.0 - c.nu) * j.E_star : 2.0 * (1.0 - c.nu * c.nu) * j.E_star;
  c.gamma = j.gamma;
  row("gamma (per surface)", "jkr gamma", c.gamma, "J m^-2", MapStatus::exact, "Fc = 3 pi gamma R in both");
  row("E* = " + fmt_short(j.E_star) + " Pa", "jkr E, nu", c.E, "Pa", MapStatus::exact,
      wall ? "wall: E passed as 2(1-nu) E*, since fix wall/gran forms E* = E/(2(1-nu)) (trap 10)"
           : "E passed as 2(1-nu^2) E* so LAMMPS's E* is dustcake's; explicit pair_coeff for every type pair (trap 1)");
  row("JKR F(delta) for delta > -delta_p", "built in", nan, "", MapStatus::exact,
      "same curve with w = 2 gamma; a(delta) closed form");
  c.delta_pulloff = contact::pulloff_overlap_load_controlled(j);
  c.E_break_lammps = contact::breaking_energy_load_controlled(j);
  row("rupture at -delta_c = " + fmt_short(-j.delta_c) + " m", "-", nan, "m", MapStatus::not_mappable,
      "LAMMPS breaks at r = R_i + R_j + delta_p, delta_p = " + fmt_short(c.delta_pulloff) + " m; E_break " +
          fmt_short(p.E_break) + " J (dustcake) vs " + fmt_short(c.E_break_lammps) + " J (LAMMPS)");
  row("contact forms at delta = 0", "r < R_i + R_j (strict)", nan, "", MapStatus::exact,
      "touching pairs are written at R_i + R_j - delta0 (trap 2)");

  // Damping.
  c.damping = opt.damping;
  switch (opt.damping) {
    case Damping::pd08:
      c.eta_n0 = contact::weak_damping_constant(p.mu, j.k_n, opt.damping_decay, opt.damping_periods);
      row("PD08 damping c = mu ln20/(100 T)", "damping velocity eta_n0", c.eta_n0, "kg/s", MapStatus::exact,
          "F = -c v_n; x_gamma_t = 0 so sliding is not damped (trap 7)");
      break;
    case Damping::none:
      c.eta_n0 = 0.0;
      row("no damping", "damping velocity eta_n0 = 0", 0.0, "kg/s", MapStatus::exact, "");
      break;
    case Damping::viscoelastic: {
      // Krijt et al. 2013: F = (2 T_vis E*/nu^2) a v_n; LAMMPS viscoelastic: F = eta_n0 a m_eff v_n
      // (docs/lammps.md). m_eff = mu of the pair (m on a wall).
      c.eta_n0 = contact::viscoelastic_damping_constant(p.viscoelastic_time, j.E_star, p.nu) / p.mu;
      row("viscoelastic (2 T_vis E*/nu^2) a v", "damping viscoelastic eta_n0", c.eta_n0, "m^-1 s^-1",
          MapStatus::exact, "exact for this pair's m_eff only (monodisperse)");
      break;
    }
  }

  // Sliding: constant k_s = 8 G* a0 as linear_history; cap mu_s |F_ne + 2Fc| = k_s xi_s,crit at F_ne = 0.
  c.k_t = p.k_s;
  c.x_gamma_t = 0.0;
  c.mu_s = contact::coulomb_coefficients(p).mu_s;
  row("k_s = 8 G* a0", "tangential linear_history k_t", c.k_t, "N/m", MapStatus::exact,
      "constant; mindlin NULL would give 8 G* a(t)");
  row("xi_s,crit = (2-nu) a0/(16 pi) = " + fmt_short(p.xi_slide) + " m", "tangential mu_s", c.mu_s, "1",
      MapStatus::approximate, "mu_s = k_s xi_s,crit/(2 Fc): cap mu_s |F_ne + 2 Fc| equals k_s xi_s,crit at F_ne = 0 only");

  // Rolling.
  c.k_roll = p.k_r;
  c.gamma_roll = 0.0;
  c.mu_roll = contact::coulomb_coefficients(p).mu_roll;
  row("k_r = 4 Fc/R", "rolling sds k_roll", c.k_roll, "N/m", MapStatus::exact,
      "small xi; LAMMPS xi_roll = R_eff x relative rotation, Wada's R(n1 + n2)");
  row("xi_crit (rolling) = " + fmt_short(p.xi_roll) + " m", "rolling mu_roll", c.mu_roll, "1", MapStatus::approximate,
      "mu_roll = k_r xi_crit/(2 Fc): load-dependent cap, equal at F_ne = 0 only");

  // Twisting.
  c.twisting = opt.twisting;
  c.gamma_twist = 0.0;
  if (opt.twisting == Twisting::sds) {
    c.k_twist = p.k_t;
    c.mu_twist = contact::coulomb_coefficients(p).mu_twist;
    row("k_t = (16/3) G_t a0^3", "twisting sds k_twist", c.k_twist, "N m/rad", MapStatus::exact,
        std::string("G_t convention: ") + std::string(contact::to_string(p.options.twisting_modulus)));
    row("phi_crit = 1/(16 pi)", "twisting mu_twist", c.mu_twist, "m", MapStatus::approximate,
        "mu_twist = k_t phi_crit/(2 Fc): cap equal at F_ne = 0 only");
  } else if (opt.twisting == Twisting::marshall) {
    row("k_t = (16/3) G_t a0^3", "twisting marshall", nan, "", MapStatus::approximate,
        "LAMMPS uses 0.5 k_t a^2 = 4 G* a0^3 at zero load, eta = 0.5 eta_t a^2, mu = (2/3) a mu_s");
  } else {
    row("k_t = (16/3) G_t a0^3", "twisting none", nan, "", MapStatus::not_mappable, "twisting switched off");
  }

  row("plastic asperities (eps = " + fmt_short(p.asperity_epsilon) + " J m^-2)", "-", nan, "", MapStatus::not_mappable,
      "no asperity dissipation in LAMMPS");
  if (p.asperity_epsilon > 0)
    c.warnings.push_back("the material's plastic-asperity dissipation (eps = " + fmt_short(p.asperity_epsilon) +
                         " J m^-2) cannot be carried over: LAMMPS collisions lose only the JKR hysteresis and the "
                         "damping, so sticking velocities are lower");
  c.warnings.push_back("rupture at -delta_c cannot be carried over: LAMMPS breaks contacts at +delta_p = " +
                       fmt_short(c.delta_pulloff) + " m beyond touching (dustcake: " + fmt_short(j.delta_c) +
                       " m); breaking energy " + fmt_short(c.E_break_lammps) + " J instead of " + fmt_short(p.E_break) + " J");
  c.warnings.push_back("load-independent caps cannot be carried over: LAMMPS caps sliding, rolling and twisting at "
                       "mu |F_ne + 2 Fc|; the mu are chosen to match Wada's k xi_crit at zero load (F_ne = 0)");
  c.warnings.push_back("contact history (tangential, rolling, twisting springs) is not stored in data files: every "
                       "contact starts unstretched (trap 6)");
  if (wall) c.warnings.push_back("walls are flat: R_eff = r of the grain, coefficients evaluated for this radius");
  return c;
}

std::string GranularCoefficients::coefficient_args() const {
  std::ostringstream os;
  os << "jkr " << fmt(E) << ' ' << fmt(eta_n0) << ' ' << fmt(nu) << ' ' << fmt(gamma);
  os << " damping " << (damping == Damping::viscoelastic ? "viscoelastic" : "velocity");
  os << " tangential linear_history " << fmt(k_t) << ' ' << fmt(x_gamma_t) << ' ' << fmt(mu_s);
  os << " rolling sds " << fmt(k_roll) << ' ' << fmt(gamma_roll) << ' ' << fmt(mu_roll);
  if (twisting == Twisting::sds)
    os << " twisting sds " << fmt(k_twist) << ' ' << fmt(gamma_twist) << ' ' << fmt(mu_twist);
  else if (twisting == Twisting::marshall)
    os << " twisting marshall";
  return os.str();
}

std::string mapping_comment(const GranularCoefficients& c, const std::string& title) {
  std::ostringstream os;
  os << "# Mapping " << title << " (R = " << fmt_short(c.pair.jkr.R) << " m, E* = " << fmt_short(c.pair.jkr.E_star)
     << " Pa, Fc = " << fmt_short(c.pair.jkr.Fc) << " N, a0 = " << fmt_short(c.pair.jkr.a0) << " m):\n";
  for (const auto& r : c.table) {
    os << "#   [" << to_string(r.status) << "] " << r.quantity << " -> " << r.lammps;
    if (std::isfinite(r.value)) os << " = " << fmt_short(r.value) << (r.unit.empty() ? "" : " " + r.unit);
    if (!r.note.empty()) os << "  (" << r.note << ")";
    os << "\n";
  }
  return os.str();
}

}  // namespace dustcake::lammps
