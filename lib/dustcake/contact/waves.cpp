#include "dustcake/contact/waves.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "dustcake/core/error.hpp"
#include "dustcake/core/keywords.hpp"

namespace dustcake::contact {

using std::numbers::pi;

namespace {
constexpr std::array<Keyword<ChainSprings>, 2> kChainSprings{{{ChainSprings::pd08, "pd08"},
                                                              {ChainSprings::n_minus_one, "n-minus-one"}}};
constexpr std::array<Keyword<RollingSpring>, 6> kRollingSprings{{{RollingSpring::pd08, "pd08"},
                                                                 {RollingSpring::no_slip, "no-slip"},
                                                                 {RollingSpring::wada, "wada"},
                                                                 {RollingSpring::pd08, "6pi"},
                                                                 {RollingSpring::no_slip, "3pi"},
                                                                 {RollingSpring::wada, "12pi"}}};
}  // namespace

std::string_view to_string(ChainSprings c) { return keyword_of(kChainSprings, c); }
std::string_view to_string(RollingSpring c) { return keyword_of(kRollingSprings, c); }
ChainSprings parse_chain_springs(std::string_view s) { return parse_keyword(kChainSprings, s, "chain spring convention"); }
RollingSpring parse_rolling_spring(std::string_view s) {
  return parse_keyword(kRollingSprings, s, "rolling spring convention",
                       "pd08 (6 pi gamma), no-slip (3 pi gamma) or wada (12 pi gamma)");
}
double rolling_spring_constant(RollingSpring conv, double gamma) {
  switch (conv) {
    case RollingSpring::pd08: return 6.0 * pi * gamma;
    case RollingSpring::no_slip: return 3.0 * pi * gamma;
    case RollingSpring::wada: return 12.0 * pi * gamma;
  }
  return 0.0;
}

double chain_sound_speed(int n, double r0, double delta0, double k, double m, ChainSprings conv) {
  if (n != 0 && n < 2) throw InputError("chain length", std::to_string(n), ">= 2 grains (0 for an infinite chain)");
  double f = 1.0;
  if (n != 0) f = conv == ChainSprings::pd08 ? 1.0 - 1.0 / n : std::sqrt((n - 1.0) / n);
  return f * (2.0 * r0 - delta0) * std::sqrt(k / m);
}

double vibration_period(double mu, double k) { return 2.0 * pi * std::sqrt(mu / k); }

double weak_damping_constant(double mu, double k, double decay, double periods) {
  require_in_range("damping decay fraction", decay, 0.0, 1.0);
  require_positive("damping periods", periods);
  return mu * std::log(1.0 / (1.0 - decay)) / (periods * vibration_period(mu, k));
}

double viscoelastic_damping_constant(double T_vis, double E_star, double nu) {
  if (!(T_vis > 0.0))
    throw InputError("viscoelastic damping: material viscoelastic_time", format_number(T_vis) + " s",
                     "> 0 s (set viscoelastic_time in the material, or use --damping none|pd08)");
  if (!(nu > 0.0)) throw InputError("viscoelastic damping: Poisson ratio", format_number(nu), "> 0");
  return 2.0 * T_vis * E_star / (nu * nu);
}

double sphere_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }
double sphere_mass(double r, double rho) { return sphere_volume(r) * rho; }

}  // namespace dustcake::contact
