#include "dustcake/contact/report.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/version.hpp"
#include "dustcake/io/plot.hpp"

namespace dustcake::contact {

using std::numbers::pi;

double pressure_crossing_fraction(const Jkr& jkr, double a, double p_target) {
  // p = A s - B / s with s = sqrt(1 - r^2/a^2) (eq. 4.4), monotone in r; solve A s^2 - p s - B = 0.
  const double x = a / jkr.a0;
  const double A = 6.0 * jkr.Fc / (pi * jkr.a0 * jkr.a0) * x;
  const double B = 2.0 * jkr.Fc / (pi * jkr.a0 * jkr.a0) / std::sqrt(x);
  const double s = (p_target + std::sqrt(p_target * p_target + 4.0 * A * B)) / (2.0 * A);
  if (s >= 1.0) return 0.0;  // pressure below target everywhere
  return std::sqrt(1.0 - s * s);
}

void write_jkr_curve_svg(const PairProperties& p, const std::string& title, const std::string& path) {
  const Jkr& j = p.jkr;
  io::Series branch{"stable JKR branch F(delta)", {}, {}, {}, {}, true, false, "", false};
  for (double x = x_rupture(); x <= 1.3; x += 0.002) {
    const double a = x * j.a0;
    branch.x.push_back(overlap_of_radius(a, j.a0, j.R) / j.delta_c);
    branch.y.push_back(force_of_radius(a, j.a0, j.Fc) / j.Fc);
  }
  const double d_rupt = -1.0, d_max = branch.x.back();
  io::Series approach{"approach: no force until touch, snap to -8/9 Fc", {d_rupt - 0.5, 0.0, 0.0}, {0.0, 0.0, -8.0 / 9.0},
                      {}, {}, true, false, "#2ca02c", true};
  io::Series rupture{"rupture at -delta_c (F = -5/9 Fc)", {d_rupt, d_rupt, d_rupt - 0.5}, {-5.0 / 9.0, 0.0, 0.0},
                     {}, {}, true, false, "#d62728", true};
  io::Series eq{"equilibrium delta0 (F = 0)", {j.delta0 / j.delta_c}, {0.0}, {}, {}, false, true, "black", false};
  io::PlotSpec spec;
  spec.title = title;
  spec.xlabel = "overlap delta / delta_c";
  spec.ylabel = "normal force F / Fc (repulsive > 0)";
  spec.series = {branch, approach, rupture, eq};
  spec.xmax = d_max;
  io::write_svg(spec, path);
}

namespace {
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5g", v);
  return buf;
}
}  // namespace

std::string AnalyticReport::text() const {
  std::ostringstream os;
  std::size_t w = 0;
  for (const auto& r : rows) w = std::max(w, r.label.size() + r.symbol.size() + 3);
  for (const auto& r : rows) {
    if (r.unit == "#") {  // section heading
      os << "\n" << r.label << "\n";
      continue;
    }
    std::string head = "  " + r.label + (r.symbol.empty() ? "" : " (" + r.symbol + ")");
    head.resize(std::max(head.size(), w + 4), ' ');
    std::string val = fmt(r.value) + " " + r.unit;
    val.resize(std::max<std::size_t>(val.size(), 20), ' ');
    os << head << val << "  " << r.source << "\n";
  }
  return os.str();
}

AnalyticReport analytic_report(const AnalyticRequest& req) {
  req.material.validate();
  require_in_range("radius", req.radius, 0.0, 1e-2, "m");
  if (req.chain_length < 2) {
    throw InputError("chain-length", std::to_string(req.chain_length), "an integer >= 2 (grains in the chain)");
  }
  const Material& mat = req.material;
  const PairProperties p = pair_properties(mat, req.radius, req.geometry, req.options);
  const Jkr& j = p.jkr;
  // The chain of eq. 4.29 is always one of equal spheres: k_n at R = r0/2, m the monomer mass.
  const PairProperties chain = pair_properties(mat, req.radius, Geometry::sphere_sphere, req.options);
  const double m = sphere_mass(req.radius, mat.density);
  const int n = req.chain_length;
  const double c_chain = chain_sound_speed(n, req.radius, chain.jkr.delta0, chain.jkr.k_n, m, req.chain_springs);
  const double c_chain_inf = chain_sound_speed(0, req.radius, chain.jkr.delta0, chain.jkr.k_n, m);
  const double k_roll = rolling_spring_constant(req.rolling_spring, mat.surface_energy);
  const double c_roll = chain_sound_speed(n, req.radius, chain.jkr.delta0, k_roll, m, req.chain_springs);
  const double c_roll_inf = chain_sound_speed(0, req.radius, chain.jkr.delta0, k_roll, m);

  // Asperity parameter: the material's, or calibrated here on a sphere-on-flat impact.
  double eps = p.asperity_epsilon;
  std::string eps_source = "material '" + mat.name + "'";
  Json calib = nullptr;
  if (req.calibrate_velocity > 0.0) {
    const double rc = req.calibrate_radius > 0.0 ? req.calibrate_radius : req.radius;
    const PairProperties pc = pair_properties(mat, rc, Geometry::sphere_flat, req.options);
    eps = calibrate_asperity_epsilon(req.calibrate_velocity, pc.mu, pc.jkr, req.options.sticking_energy,
                                     req.options.hertz_prefactor);
    eps_source = "calibrated: " + format_number(req.calibrate_velocity) + " m/s at r0 = " + format_number(rc) +
                 " m onto a flat";
    calib = Json::object();
    calib["velocity_m_per_s"] = req.calibrate_velocity;
    calib["radius_m"] = rc;
    calib["geometry"] = "sphere-flat";
    calib["kinetic_energy_J"] = 0.5 * pc.mu * req.calibrate_velocity * req.calibrate_velocity;
    calib["max_contact_radius_m"] = impact_max_contact_radius(
        0.5 * pc.mu * req.calibrate_velocity * req.calibrate_velocity, pc.jkr, req.options.hertz_prefactor);
  }

  const double v_dt = v_crit_dominik_tielens(j.gamma, j.E_star, j.R, mat.density);
  const double v_ch = v_crit_chokshi(j.gamma, j.E_star, j.R, mat.density);
  const double v_br = v_crit_energy(p.E_break, p.mu);
  const double v_cy = v_crit_energy(p.E_cycle, p.mu);
  const double v_asp = v_crit_asperity(eps, p.mu, j, req.options.sticking_energy, req.options.hertz_prefactor);
  const double c_damp = weak_damping_constant(p.mu, j.k_n, req.damping_decay, req.damping_periods);

  AnalyticReport rep;
  Json& o = rep.json;
  o["material"] = mat.name;
  o["monomer_radius_m"] = req.radius;
  o["geometry"] = std::string(to_string(req.geometry));
  o["reduced_radius_m"] = j.R;
  o["reduced_mass_kg"] = p.mu;
  o["monomer_mass_kg"] = m;
  o["effective_modulus_Pa"] = j.E_star;
  o["surface_energy_J_per_m2"] = j.gamma;
  o["pull_off_force_N"] = j.Fc;
  o["contact_radius_m"] = j.a0;
  o["overlap_equilibrium_m"] = j.delta0;
  o["overlap_critical_m"] = j.delta_c;
  o["normal_stiffness_N_per_m"] = j.k_n;
  o["breaking_energy_J"] = p.E_break;
  o["hysteresis_cycle_energy_J"] = p.E_cycle;
  o["rolling_energy_J"] = p.E_roll;
  o["rolling_stiffness_N_per_m"] = p.k_r;
  o["sliding_stiffness_N_per_m"] = p.k_s;
  o["twisting_stiffness_N_m"] = p.k_t;
  o["rolling_critical_displacement_m"] = p.xi_roll;
  o["sliding_critical_displacement_m"] = p.xi_slide;
  o["twisting_critical_angle_rad"] = p.phi_twist;
  o["rolling_critical_torque_N_m"] = p.k_r * j.R * p.xi_roll;
  o["sliding_critical_force_N"] = p.k_s * p.xi_slide;
  o["twisting_critical_torque_N_m"] = p.k_t * p.phi_twist;
  {
    Json tw = Json::object();
    const double Gh = twisting_modulus(TwistingModulus::half_shear, mat.youngs_modulus, mat.poisson_ratio,
                                       mat.youngs_modulus, mat.poisson_ratio);
    const double Ge = twisting_modulus(TwistingModulus::effective, mat.youngs_modulus, mat.poisson_ratio,
                                       mat.youngs_modulus, mat.poisson_ratio);
    const double mult = mat.twisting_multiplier;
    tw["half_shear"] = mult * twisting_stiffness(Gh, j.a0);
    tw["effective"] = mult * twisting_stiffness(Ge, j.a0);
    o["twisting_stiffness_by_convention_N_m"] = tw;
  }
  o["rolling_spring_energy_at_threshold_J"] = rolling_spring_energy_at_threshold(p.k_r, p.xi_roll);
  o["vibration_period_s"] = p.period;
  o["characteristic_time_s"] = p.t_c;
  o["damping_constant_kg_per_s"] = c_damp;
  o["chain_length"] = n;
  o["sound_speed_chain_m_per_s"] = c_chain;
  o["sound_speed_chain_infinite_m_per_s"] = c_chain_inf;
  o["sound_speed_rolling_m_per_s"] = c_roll;
  o["sound_speed_rolling_infinite_m_per_s"] = c_roll_inf;
  {
    Json rs = Json::object();
    for (auto conv : {RollingSpring::no_slip, RollingSpring::pd08, RollingSpring::wada}) {
      rs[std::string(to_string(conv))] = chain_sound_speed(
          n, req.radius, chain.jkr.delta0, rolling_spring_constant(conv, mat.surface_energy), m, req.chain_springs);
    }
    o["sound_speed_rolling_by_convention_m_per_s"] = rs;
  }
  Json v = Json::object();
  v["dominik_tielens_1997"] = v_dt;
  v["chokshi_1993"] = v_ch;
  v["breaking_energy"] = v_br;
  v["hysteresis_cycle"] = v_cy;
  v["asperity_calibrated"] = v_asp;
  o["v_crit_m_per_s"] = v;
  o["asperity_epsilon_J_per_m2"] = eps;
  o["asperity_epsilon_source"] = eps_source;
  if (req.calibrate_velocity > 0.0) o["asperity_calibration"] = calib;
  Json conv = Json::object();
  conv["twisting_modulus"] = std::string(to_string(req.options.twisting_modulus));
  conv["rolling_critical"] = std::string(to_string(req.options.rolling_critical));
  conv["hertz_prefactor"] = std::string(to_string(req.options.hertz_prefactor));
  conv["sticking_energy"] = std::string(to_string(req.options.sticking_energy));
  conv["rolling_spring"] = std::string(to_string(req.rolling_spring));
  conv["chain_springs"] = std::string(to_string(req.chain_springs));
  o["conventions"] = conv;

  if (req.impact_velocity > 0.0) {
    require_positive("impact-time", req.impact_time, "s");
    const double F = p.mu * req.impact_velocity / req.impact_time;
    const double a = j.loaded_contact_radius(F);
    Json im = Json::object();
    im["velocity_m_per_s"] = req.impact_velocity;
    im["time_s"] = req.impact_time;
    im["force_N"] = F;
    im["contact_radius_m"] = a;
    im["central_pressure_Pa"] = j.pressure(0.0, a);
    im["yield_pressure_Pa"] = req.yield_pressure;
    const double f = pressure_crossing_fraction(j, a, req.yield_pressure);
    im["yield_radius_fraction"] = f;
    im["yield_area_fraction"] = f * f;
    o["impact"] = im;
  }
  o["dustcake_version"] = std::string(version_string);

  auto& R = rep.rows;
  auto head = [&](const std::string& s) { R.push_back({s, "", "#", "", 0.0}); };
  auto row = [&](std::string l, std::string s, double val, std::string u, std::string src) {
    R.push_back({std::move(l), std::move(s), std::move(u), std::move(src), val});
  };
  head("dustcake analytic: " + mat.name + ", r0 = " + fmt(req.radius * 1e6) + " um, " +
       std::string(to_string(req.geometry)));
  row("reduced radius", "R", j.R, "m", "");
  row("reduced mass", "mu", p.mu, "kg", "");
  row("effective modulus", "E*", j.E_star, "Pa", "");
  row("surface energy", "gamma", j.gamma, "J/m^2", "per surface");
  head("JKR normal contact");
  row("pull-off force", "Fc", j.Fc, "N", "PD08 eq. 4.1");
  row("equilibrium contact radius", "a0", j.a0, "m", "PD08 eq. 4.5");
  row("equilibrium overlap", "delta0", j.delta0, "m", "a0^2/(3R)");
  row("critical overlap", "delta_c", j.delta_c, "m", "breaks at -delta_c");
  row("normal stiffness", "k_n", j.k_n, "N/m", "PD08 eq. 4.25");
  row("breaking energy", "E_break", p.E_break, "J", "1.54259 Fc delta_c");
  row("hysteresis-cycle energy", "dE_cycle", p.E_cycle, "J", "0.93550 Fc delta_c");
  row("vibration period", "T", p.period, "s", "2 pi sqrt(mu/k_n)");
  row("damping constant", "c", c_damp, "kg/s", "PD08 eq. 4.11");
  head("Tangential (Wada et al. 2007)");
  row("rolling stiffness", "k_r", p.k_r, "N/m", "4 Fc/R");
  row("critical rolling displacement", "xi_crit", p.xi_roll, "m", std::string(to_string(req.options.rolling_critical)));
  row("rolling energy", "E_roll", p.E_roll, "J", "6 pi^2 gamma R xi_crit");
  row("sliding stiffness", "k_s", p.k_s, "N/m", "8 G* a0");
  row("critical sliding displacement", "xi_s", p.xi_slide, "m", "(2-nu) a0/(16 pi)");
  row("twisting stiffness", "k_t", p.k_t, "N m", "(16/3) G_t a0^3, " + std::string(to_string(req.options.twisting_modulus)));
  row("critical twisting angle", "phi_c", p.phi_twist, "rad", "1/(16 pi)");
  head("Sound speeds (chain of " + std::to_string(n) + " equal spheres)");
  row("chain", "c_chain", c_chain, "m/s", "PD08 eq. 4.29");
  row("chain, infinite", "", c_chain_inf, "m/s", "");
  row("rolling", "c_roll", c_roll, "m/s", "PD08 eq. 4.33, " + std::string(to_string(req.rolling_spring)));
  row("rolling, infinite", "", c_roll_inf, "m/s", "");
  head("Critical sticking velocity");
  row("Dominik & Tielens 1997", "1.07", v_dt, "m/s", "PD08 eq. 4.3");
  row("Chokshi et al. 1993", "3.86", v_ch, "m/s", "");
  row("1/2 mu v^2 = E_break", "", v_br, "m/s", "");
  row("1/2 mu v^2 = dE_cycle", "", v_cy, "m/s", "");
  row("with plastic asperities", "", v_asp, "m/s", "eps = " + fmt(eps) + " J/m^2 (" + eps_source + ")");
  if (req.impact_velocity > 0.0) {
    const Json& im = *o.find("impact");
    head("Impact at " + fmt(req.impact_velocity) + " m/s (F = mu v/dt, dt = " + fmt(req.impact_time) + " s)");
    row("force", "F", im.find("force_N")->as_number(), "N", "");
    row("loaded contact radius", "a", im.find("contact_radius_m")->as_number(), "m", "PD08 eq. 4.6");
    row("central pressure", "p(0)", im.find("central_pressure_Pa")->as_number(), "Pa", "PD08 eq. 4.4");
    row("r/a where p = yield", "", im.find("yield_radius_fraction")->as_number(), "", "Y = " + fmt(req.yield_pressure) + " Pa");
  }
  return rep;
}

}  // namespace dustcake::contact
