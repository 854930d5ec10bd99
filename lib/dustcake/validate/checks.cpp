// The checks of `dustcake validate` (validate.hpp): each group plans an experiment of experiments/, runs it on the
// Engine, and compares what it measured with the contact/ closed form. Every tolerance is derived here, next to
// the run it belongs to, from that run's numerics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/jkr.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/tables/laws.hpp"
#include "dustcake/validate/validate.hpp"

namespace dustcake::validate {

namespace {

using experiments::Engine;
using Eigen::Vector3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

/// name, title, unit of every check, in report order.
struct Spec {
  const char* name;
  const char* title;
  const char* unit;
  bool full_only = false;
};
const std::vector<Spec>& specs() {
  static const std::vector<Spec> v = {
      {"jkr.force_curve", "quasi-static force-overlap curve, approach and pull-off, against F_JKR(delta) (PD08 eq. 4.13)", "N"},
      {"jkr.snap_in_overlap", "contact forms when the surfaces touch (delta = 0), not before", "m"},
      {"jkr.snap_in_force", "force at snap-in = F_JKR(0) = -(8/9) Fc", "N"},
      {"jkr.equilibrium_overlap", "F = 0 on the approach at delta0 = a0^2/(3R) (PD08 eq. 4.5)", "m"},
      {"jkr.pull_off_force", "largest tension on pull-off = Fc = 3 pi gamma R (PD08 eq. 4.1)", "N"},
      {"jkr.break_overlap", "contact breaks at delta = -delta_c (hysteresis: not at delta = 0)", "m"},
      {"sticking.vcrit_spheres_jkr", "v_crit of equal spheres, JKR alone, against 1/2 mu v^2 = E_cycle", "m/s"},
      {"sticking.vcrit_flat_jkr", "v_crit of a sphere on a flat, JKR alone, against 1/2 mu v^2 = E_cycle", "m/s"},
      {"sticking.vcrit_asperity", "v_crit onto a flat with the material's asperity eps, at its radius (PD08 eqs. 4.7-4.10)", "m/s"},
      {"sticking.vcrit_asperity_other_radius", "the same at radius / 2.4: the prediction at another radius", "m/s"},
      {"sticking.vcrit_asperity_damped", "damping (pd08) does not move v_crit with asperities", "m/s"},
      {"vibration.frequency", "normal vibration frequency against sqrt(k_n/mu)/(2 pi) (PD08 eq. 4.25)", "Hz"},
      {"vibration.energy_conservation", "undamped pair: max |E - E0|/E0 over 100 periods", "1"},
      {"vibration.damping_decay", "pd08 damping: vibration energy left after 100 periods = 1 - 0.95 (PD08 eq. 4.11)", "1"},
      {"tangential.rolling_energy", "rolling round a fixed neighbour: dissipation per quarter turn = E_roll = 6 pi^2 gamma R xi_crit", "J"},
      {"tangential.sliding_onset", "sliding dissipation starts at xi_s,crit = (2 - nu) a0 / (16 pi) (Wada07)", "m"},
      {"tangential.twisting_onset", "twisting dissipation starts at phi_crit = 1/(16 pi) (Wada07)", "rad"},
      {"tangential.collision_energy_balance", "collision that breaks, rolls and slides: |delta balance| / E_kin", "1"},
      {"waves.chain_speed_n", "50-grain chain, velocity-peak arrival, against PD08 eq. 4.29 with f = 1 - 1/n", "m/s"},
      {"waves.chain_speed_infinite", "speed from the arrival times of a 25- and a 100-grain chain against n -> inf", "m/s"},
      {"lattice.bulk_modulus", "bonded periodic sc lattice: unloading K against k_n / (3a)", "Pa"},
      {"lattice.tensile_strength", "bonded periodic sc lattice: tensile strength against Fc / a^2", "Pa"},
      {"full.vcrit_dominik_tielens", "comparison: measured JKR v_crit of equal spheres / the DT97 fit 1.07 gamma^5/6 ...", "m/s", true},
      {"full.chain_amplitude", "comparison: 50-grain chain speed at amplitude 2 delta0 (JKR stiffens) / eq. 4.29", "m/s", true},
      {"full.compression_kataoka2013", "comparison: isotropic compression of periodic RBD cakes, P at phi = 0.3, against Kataoka et al. 2013", "Pa", true},
      {"full.compression_tatsuuma2023", "comparison: the same against Tatsuuma et al. 2023", "Pa", true},
      {"full.compression_omnidirectional", "comparison: the same against the omnidirectional laboratory curve (Guettler et al. 2009 parameters)", "Pa", true},
      {"full.sound_speed_teiser2007", "comparison: sound speed of the RBD cake (far-end speed, 5e-8 N push) against Teiser 2007", "m/s", true},
  };
  return v;
}

const Spec& spec(const std::string& name) {
  for (const auto& s : specs())
    if (name == s.name) return s;
  throw Error("validate: no check named " + name);
}

bool matches(const std::string& only, const std::string& name) {
  return only.empty() || name == only || (name.size() > only.size() && name.compare(0, only.size(), only) == 0 &&
                                          name[only.size()] == '.');
}

struct Ctx {
  Engine& engine;
  const Setup& s;
  std::vector<Check>& out;
  const std::function<void(const std::string&)>& progress;

  bool wanted(const std::string& name) const {
    return matches(s.only, name) && (s.full || !spec(name).full_only);
  }
  bool any(const std::string& group) const {
    for (const auto& sp : specs())
      if (std::string(sp.name).rfind(group + ".", 0) == 0 && wanted(sp.name)) return true;
    return false;
  }
  Check make(const std::string& name) const {
    const Spec& sp = spec(name);
    Check c;
    c.name = name;
    c.title = sp.title;
    c.unit = sp.unit;
    c.analytic = c.simulated = c.tolerance = kNaN;
    const std::string base = s.command.empty() ? "dustcake validate --material " + s.material.name + " --radius " +
                                                     format_number(s.radius) + "m"
                                               : s.command;
    c.command = base + " --only " + name + " -o validate-" + name;
    return c;
  }
  void add(Check c) {
    if (wanted(c.name)) out.push_back(std::move(c));
  }
  void skip(const std::string& name, const std::string& why) {
    if (!wanted(name)) return;
    Check c = make(name);
    c.status = Status::skipped;
    c.note = why;
    out.push_back(std::move(c));
  }
  void skip_group(const std::string& group, const std::string& why) {
    for (const auto& sp : specs())
      if (std::string(sp.name).rfind(group + ".", 0) == 0) skip(sp.name, why);
  }
  void tell(const std::string& what) const {
    if (progress) progress(what);
  }
};

std::string num(double v) { return format_number(v); }

/// dF/ddelta of the JKR curve at delta [N/m] (contact::Jkr::stiffness, the closed form).
double stiffness(const contact::Jkr& j, double delta) { return j.stiffness(delta); }
/// d2F/ddelta2 [N/m^2].
double curvature(const contact::Jkr& j, double delta) {
  const double h = 1e-3 * j.delta_c;
  return (j.force(delta + h) - 2 * j.force(delta) + j.force(delta - h)) / (h * h);
}
/// Range of the stiffness over [lo, hi] (41 points).
std::pair<double, double> stiffness_range(const contact::Jkr& j, double lo, double hi) {
  double kmin = 1e300, kmax = -1e300;
  for (int k = 0; k <= 40; ++k) {
    const double kk = stiffness(j, lo + (hi - lo) * k / 40.0);
    kmin = std::min(kmin, kk);
    kmax = std::max(kmax, kk);
  }
  return {kmin, kmax};
}

/// The model on this engine: the normal, damping and asperity sub-models the closed forms rely on are asked for
/// explicitly (refused, not dropped, where the engine lacks them); the tangential springs, which a head-on run
/// does not load, run in the engine's own form (LAMMPS: lammps-2021).
nbody::ModelConfig on_engine(const Engine& e, const nbody::ModelConfig& m) {
  return experiments::choose_model(e, m, {nbody::Kind::normal, nbody::Kind::damping, nbody::Kind::asperity}).config;
}

/// The paper's model (the `default` preset) as the engine runs it: sub-models it lacks are dropped (listed in
/// `dropped`), as the experiment commands do for their defaults.
nbody::ModelConfig default_on_engine(const Engine& e, const Material& m, std::string& dropped) {
  const auto choice = experiments::choose_model(e, nbody::preset_for("default", m), {});
  for (const auto& d : choice.not_mapped()) dropped += (dropped.empty() ? "" : "; ") + d;
  return choice.config;
}

/// JKR with the Wada springs, no damping, no asperities: the head-on runs (the springs stay unloaded by symmetry)
/// and the tangential ones.
nbody::ModelConfig tangential_model() {
  nbody::ModelConfig m;  // jkr, damping none, rolling/sliding/twisting wada, asperity none
  m[nbody::Kind::damping] = "none";
  m[nbody::Kind::asperity] = "none";
  return m;
}

// ------------------------------------------------------------------------------------------------ JKR
void jkr_group(Ctx& c) {
  if (!c.any("jkr")) return;
  const auto pair = contact::pair_properties(c.s.material, c.s.radius, contact::Geometry::sphere_sphere);
  const auto& j = pair.jkr;
  const double r = c.s.radius;
  if (!c.engine.features().two_grain_drive) {
    c.skip_group("jkr", "the " + c.engine.name() + " engine has no two-grain drive protocol (prescribed paths); " +
                            "its JKR (lammps-2021) would break at -delta_p = -" +
                            num(contact::pulloff_overlap_load_controlled(j)) + " m instead of -delta_c = -" +
                            num(j.delta_c) + " m");
    return;
  }
  c.tell("jkr");
  // Both grains prescribed: no inertia, the force is the contact law at the recorded overlap. Grain 1 starts
  // 0.5 delta_c apart, approaches to 2 delta0 and withdraws to 1.5 delta_c beyond rupture, h = delta_c/2000 per step.
  experiments::DrivePlan p;
  p.grains = experiments::equal_grains({Vector3d::Zero(), Vector3d(2 * r + 0.5 * j.delta_c, 0, 0)}, r,
                                       c.s.material.name);
  p.materials = {c.s.material};
  p.model = nbody::ModelConfig::normal_only();
  p.dt_fraction = c.s.dt_fraction;
  const double dt = experiments::engine_timestep(p.grains, p.model, p.dt_fraction, p.materials);
  const double h = j.delta_c / 2000;  // travel per step
  const double v = h / dt, dmax = 2 * j.delta0;
  p.legs = {{(0.5 * j.delta_c + dmax) / v, Vector3d(-v, 0, 0)}, {(dmax + 2.0 * j.delta_c) / v, Vector3d(v, 0, 0)}};
  const auto rec = c.engine.drive(p, "jkr");
  const std::size_t n = rec.t.size();
  std::vector<double> delta(n), F(n);
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    delta[k] = 2 * r - rec.x[k].norm();
    F[k] = rec.force[k].dot(rec.x[k].normalized());  // > 0 repulsive
    if (delta[k] > delta[kmax]) kmax = k;
  }
  const std::string run_note = "both grains prescribed (no inertia), " + std::to_string(n - 1) +
                               " steps of " + num(h) + " m = delta_c/2000 (dt = " + num(dt) + " s)";
  // Snap-in.
  std::size_t kon = n;
  for (std::size_t k = 0; k <= kmax; ++k)
    if (rec.contacts[k] > 0) {
      kon = k;
      break;
    }
  {
    Check a = c.make("jkr.snap_in_overlap");
    Check b = c.make("jkr.snap_in_force");
    a.analytic = 0;
    b.analytic = j.force(0.0);
    if (kon == n || kon == 0) {
      a.status = b.status = Status::fail;
      a.note = b.note = "no contact formed on the approach";
    } else {
      a.simulated = delta[kon];
      a.tolerance = h;
      a.tolerance_source = "one step of the prescribed travel (formation is detected at the first step with delta >= 0)";
      a.decide(delta[kon] >= 0 && delta[kon - 1] < 0);
      a.note = "overlap before: " + num(delta[kon - 1]) + " m (no contact); " + run_note;
      b.simulated = F[kon];
      b.tolerance = std::max(std::abs(stiffness(j, 0.0)), std::abs(stiffness(j, h))) * h + 1e-9 * j.Fc;
      b.tolerance_source = "the largest |dF/ddelta| over [0, h] x one step of travel h (the overlap at the formation "
                           "step lies in [0, h)), + 1e-9 Fc round-off";
      b.decide();
      b.note = "-(8/9) Fc = " + num(-8.0 / 9.0 * j.Fc) + " N";
    }
    c.add(a);
    c.add(b);
  }
  // The curve.
  {
    Check cc = c.make("jkr.force_curve");
    double dev = 0;
    bool zero_apart = true;
    for (std::size_t k = 0; k < n; ++k) {
      if (rec.contacts[k] > 0) dev = std::max(dev, std::abs(F[k] - j.force(delta[k])));
      else if (F[k] != 0.0) zero_apart = false;
    }
    cc.analytic = 0;
    cc.simulated = dev;
    cc.tolerance = 1e-9 * j.Fc;
    cc.tolerance_source = "round-off: max |F - F_JKR(delta)| over every step in contact, where both are the contact/ "
                          "curve at the recorded overlap (1e-9 Fc)";
    cc.decide(zero_apart);
    cc.note = run_note + "; no force while apart: " + (zero_apart ? "yes" : "NO");
    io::PlotSpec ps;
    ps.title = "JKR force-overlap: engine (prescribed path) against the closed form";
    ps.xlabel = "overlap delta / delta_c";
    ps.ylabel = "F / Fc (repulsive > 0)";
    io::Series cf{"closed form F_JKR (stable branch)", {}, {}, {}, {}, true, false, "#444", false};
    for (int k = 0; k <= 400; ++k) {
      const double d = -j.delta_c + (dmax + j.delta_c) * k / 400.0;
      cf.x.push_back(d / j.delta_c);
      cf.y.push_back(j.force(d) / j.Fc);
    }
    io::Series ap{"engine, approach", {}, {}, {}, {}, false, true, "#1f77b4", false};
    io::Series wd{"engine, pull-off", {}, {}, {}, {}, false, true, "#d62728", false};
    const std::size_t stride = std::max<std::size_t>(1, n / 300);
    for (std::size_t k = 0; k < n; k += stride) {
      auto& s = k <= kmax ? ap : wd;
      s.x.push_back(delta[k] / j.delta_c);
      s.y.push_back(F[k] / j.Fc);
    }
    ps.series = {cf, wd, ap};  // the approach on top: both branches coincide for delta > 0
    cc.figure = ps;
    c.add(cc);
  }
  // Equilibrium overlap: F = 0 on the approach.
  {
    Check e = c.make("jkr.equilibrium_overlap");
    e.analytic = j.delta0;
    for (std::size_t k = kon + 1; k <= kmax && kon < n; ++k)
      if (F[k - 1] < 0 && F[k] >= 0) {
        e.simulated = delta[k - 1] - F[k - 1] * (delta[k] - delta[k - 1]) / (F[k] - F[k - 1]);
        break;
      }
    e.tolerance = std::abs(curvature(j, j.delta0)) * h * h / (8 * j.k_n) + 1e-9 * j.delta0;
    e.tolerance_source = "linear interpolation of F between two steps: |F''| h^2 / (8 k_n), h = one step of travel; "
                         "+ 1e-9 delta0 round-off";
    e.decide(std::isfinite(e.simulated));
    c.add(e);
  }
  // Pull-off force and rupture.
  {
    Check f = c.make("jkr.pull_off_force");
    Check b = c.make("jkr.break_overlap");
    double Fmax = 0;
    std::size_t klast = n;
    for (std::size_t k = kmax; k < n; ++k)
      if (rec.contacts[k] > 0) {
        Fmax = std::max(Fmax, -F[k]);
        klast = k;
      }
    f.analytic = j.Fc;
    f.simulated = Fmax;
    const double d_min = contact::overlap_of_radius(contact::x_max_tension() * j.a0, j.a0, j.R);
    f.tolerance = 0.5 * std::abs(curvature(j, d_min)) * (0.5 * h) * (0.5 * h) + 1e-9 * j.Fc;
    f.tolerance_source = "sampled maximum of a smooth curve: |F''| (h/2)^2 / 2 at the F = -Fc point, h = one step of "
                         "travel; + 1e-9 Fc round-off";
    f.decide();
    b.analytic = -j.delta_c;
    bool stays_broken = klast + 1 < n;
    for (std::size_t k = klast + 1; k < n; ++k)
      if (rec.contacts[k] > 0) stays_broken = false;
    if (klast < n) b.simulated = delta[klast];
    b.tolerance = h;
    b.tolerance_source = "one step of travel (the last step in contact has -delta_c <= delta < -delta_c + h)";
    b.decide(klast < n && stays_broken && delta[klast] >= -j.delta_c);
    b.note = std::string("apart after rupture: ") + (stays_broken ? "yes" : "NO") + "; LAMMPS (lammps-2021) breaks at -delta_p = " +
             num(-contact::pulloff_overlap_load_controlled(j)) + " m";
    c.add(f);
    c.add(b);
  }
}

// ------------------------------------------------------------------------------------------------ sticking
struct VcritRun {
  experiments::CriticalVelocity cv;
  double predicted = 0, tol_rel = 0;
  std::string tol_source;
};

/// Bisection on the engine to `prec`; tolerance: the bisection bracket + the Verlet energy error of the contact
/// ((omega dt)^2/4 of the pair energy, half of it in v) + on an engine sampling events at its steps the energy of
/// one step of force jump, 2 Fc v dt / (mu v^2).
VcritRun vcrit_run(Ctx& c, experiments::CollideSetup cs, double prec) {
  VcritRun out;
  cs.model = on_engine(c.engine, cs.model);
  c.engine.check(cs);
  out.predicted = experiments::predicted_critical_velocity(c.engine, cs);
  out.cv = experiments::critical_velocity(c.engine, cs, prec);
  const double w_dt = 2 * kPi * cs.dt_fraction;
  out.tol_rel = prec + w_dt * w_dt / 8;
  out.tol_source = "bisection bracket (" + num(prec) + " of v) + velocity-Verlet energy error (omega dt)^2/4 of the "
                   "contact, half of it in v: (2 pi dt/T)^2/8 = " + num(w_dt * w_dt / 8);
  if (!c.engine.features().resolved_events) {
    const auto pair = experiments::collision_pair(cs);
    const double dt = 2 * kPi * std::sqrt(pair.mu / pair.jkr.k_n) * cs.dt_fraction;
    const double ev = 2 * pair.jkr.Fc * dt / (pair.mu * out.predicted);
    out.tol_rel += ev;
    out.tol_source += " + events at the steps: 2 Fc dt/(mu v) = " + num(ev);
  }
  return out;
}

void sticking_group(Ctx& c) {
  if (!c.any("sticking")) return;
  const double prec = c.s.full ? 2e-4 : 1e-3;
  const bool resolved = c.engine.features().resolved_events;
  experiments::CollideSetup base;
  base.material = c.s.material;
  base.radius = c.s.radius;
  base.model = tangential_model();
  // An engine that samples formation and rupture at its steps needs a 10x finer step for a verdict (docs).
  base.dt_fraction = resolved ? c.s.dt_fraction : c.s.dt_fraction / 10;
  auto one = [&](const std::string& name, experiments::CollideSetup cs, const std::string& extra_note) {
    if (!c.wanted(name)) return VcritRun{};
    c.tell(name);
    Check k = c.make(name);
    try {
      const VcritRun v = vcrit_run(c, cs, prec);
      k.analytic = v.predicted;
      k.simulated = v.cv.v_crit;
      k.tolerance = v.tol_rel * v.predicted;
      k.tolerance_source = v.tol_source;
      k.note = "bracket [" + num(v.cv.v_stick) + ", " + num(v.cv.v_bounce) + "] m/s, " + std::to_string(v.cv.simulations) +
               " impacts; " + extra_note;
      k.decide();
      c.add(k);
      return v;
    } catch (const InputError& e) {
      c.skip(name, std::string("not on this engine: ") + e.what());
    }
    return VcritRun{};
  };
  {
    auto cs = base;
    cs.target = experiments::Target::sphere;
    const auto pair = experiments::collision_pair(cs);
    one("sticking.vcrit_spheres_jkr", cs,
        "dustcake's closed form sqrt(2 E_cycle/mu) = " + num(contact::v_crit_energy(pair.E_cycle, pair.mu)) +
            " m/s (E_cycle = 0.9355 Fc delta_c); LAMMPS's load-controlled rule: " +
            num(contact::v_crit_energy(contact::cycle_energy_load_controlled(pair.jkr), pair.mu)) + " m/s");
  }
  if (c.wanted("sticking.vcrit_flat_jkr")) {
    if (!c.engine.features().flat_walls)
      c.skip("sticking.vcrit_flat_jkr", "the " + c.engine.name() + " engine has no true flat walls");
    else {
      auto cs = base;
      cs.target = experiments::Target::flat;
      one("sticking.vcrit_flat_jkr", cs, "mu = m on an immovable flat");
    }
  }
  const std::vector<std::string> asp = {"sticking.vcrit_asperity", "sticking.vcrit_asperity_other_radius",
                                        "sticking.vcrit_asperity_damped"};
  if (!(c.s.material.asperity_epsilon > 0)) {
    for (const auto& n : asp)
      c.skip(n, "material " + c.s.material.name + " has no asperity calibration (asperity_epsilon = 0)");
    return;
  }
  if (!c.engine.features().flat_walls) {
    for (const auto& n : asp) c.skip(n, "the " + c.engine.name() + " engine has no true flat walls (the calibration is onto a flat)");
    return;
  }
  auto cs = base;
  cs.target = experiments::Target::flat;
  cs.model[nbody::Kind::asperity] = "pd08";
  const std::string eps_note = "eps = " + num(c.s.material.asperity_epsilon) + " J/m^2 (the material's)";
  const VcritRun undamped = one("sticking.vcrit_asperity", cs, eps_note);
  {
    auto o = cs;
    o.radius = c.s.radius / 2.4;
    one("sticking.vcrit_asperity_other_radius", o, eps_note + ", r0 = " + num(o.radius) + " m");
  }
  if (c.wanted("sticking.vcrit_asperity_damped")) {
    c.tell("sticking.vcrit_asperity_damped");
    auto d = cs;
    d.model[nbody::Kind::damping] = "pd08";
    Check k = c.make("sticking.vcrit_asperity_damped");
    try {
      const VcritRun v = vcrit_run(c, d, prec);
      d.model = on_engine(c.engine, d.model);
      // The energy the damping takes out of one impact at v_crit (booked by the engine) bounds how far it can
      // move the threshold: |dv/v| <= E_damp / (2 E_kin).
      const auto hit = experiments::collide(c.engine, d, v.cv.v_stick, "damping-energy");
      const double Ekin = 0.5 * experiments::collision_pair(d).mu * v.cv.v_stick * v.cv.v_stick;
      const double shift = hit.final_energies.dissipated.damping / (2 * Ekin);
      k.analytic = undamped.predicted > 0 ? undamped.predicted : v.predicted;
      k.simulated = v.cv.v_crit;
      k.tolerance = (v.tol_rel + shift) * k.analytic;
      k.tolerance_source = v.tol_source + " + the damping's share of the impact energy, E_damp/(2 E_kin) = " + num(shift) +
                           " (booked by the engine in one impact at v_crit)";
      k.note = "analytic: the undamped closed form; undamped engine v_crit " +
               (undamped.cv.v_crit > 0 ? num(undamped.cv.v_crit) + " m/s" : std::string("not run"));
      k.decide(c.engine.features().energy_balance);
      c.add(k);
    } catch (const InputError& e) {
      c.skip(k.name, std::string("not on this engine: ") + e.what());
    }
  }
}

// ------------------------------------------------------------------------------------------------ vibration
void vibration_group(Ctx& c) {
  if (!c.any("vibration")) return;
  const auto pair = contact::pair_properties(c.s.material, c.s.radius, contact::Geometry::sphere_sphere);
  const auto& j = pair.jkr;
  const double omega = std::sqrt(j.k_n / pair.mu);
  if (c.wanted("vibration.frequency")) {
    c.tell("vibration.frequency");
    experiments::VibrateSetup vs;
    vs.material = c.s.material;
    vs.radius = c.s.radius;
    vs.amplitude = 0.05;
    vs.periods = 20;
    vs.model = on_engine(c.engine, tangential_model());
    vs.dt_fraction = c.s.dt_fraction;
    const auto plan = experiments::plan_vibration(vs);
    const auto rec = c.engine.vibrate(plan, "frequency");
    // Period from the upward crossings of the mid overlap (linear interpolation inside the step).
    const auto [lo, hi] = std::minmax_element(rec.overlap.begin(), rec.overlap.end());
    const double mid = 0.5 * (*lo + *hi);
    std::vector<double> tc;
    for (std::size_t k = 1; k < rec.t.size(); ++k)
      if (rec.overlap[k - 1] < mid && rec.overlap[k] >= mid)
        tc.push_back(rec.t[k - 1] + (mid - rec.overlap[k - 1]) / (rec.overlap[k] - rec.overlap[k - 1]) *
                                        (rec.t[k] - rec.t[k - 1]));
    Check k = c.make("vibration.frequency");
    k.analytic = omega / (2 * kPi);
    if (tc.size() >= 3) k.simulated = static_cast<double>(tc.size() - 1) / (tc.back() - tc.front());
    const double dt = rec.t.size() > 1 ? rec.t[1] - rec.t[0] : 0;
    // Lindstedt: F = k x + k' x^2/2 + k'' x^3/6 -> d omega/omega = (k''/(16 k) - 5 k'^2/(48 k^2)) A^2.
    const double A = vs.amplitude * j.delta0, hh = 0.02 * j.delta0;
    const double k1 = (stiffness(j, j.delta0 + hh) - stiffness(j, j.delta0 - hh)) / (2 * hh);
    const double k2 = (stiffness(j, j.delta0 + hh) - 2 * stiffness(j, j.delta0) + stiffness(j, j.delta0 - hh)) / (hh * hh);
    const double anh = std::abs(k2 / (16 * j.k_n) - 5 * k1 * k1 / (48 * j.k_n * j.k_n)) * A * A;
    const double verlet = std::pow(omega * dt, 2) / 24;
    const double res = dt / (tc.size() > 1 ? tc.back() - tc.front() : 1.0) * 1e-2;
    k.tolerance = (anh + verlet + res) * k.analytic;
    k.tolerance_source = "anharmonic shift at amplitude 0.05 delta0 (Lindstedt, from the JKR curve's k', k''): " +
                         num(anh) + " + velocity-Verlet dispersion (omega dt)^2/24 = " + num(verlet) +
                         " + crossing interpolation 1e-2 dt over the run";
    k.note = std::to_string(tc.size()) + " crossings over " + num(vs.periods) + " periods, dt = " + num(dt) + " s";
    k.decide(tc.size() >= 3);
    c.add(k);
  }
  if (!c.wanted("vibration.energy_conservation") && !c.wanted("vibration.damping_decay")) return;
  c.tell("vibration.energy");
  experiments::VibrateSetup vs;
  vs.material = c.s.material;
  vs.radius = c.s.radius;
  vs.amplitude = 0.1;
  vs.periods = 110;
  vs.samples_per_period = 8;
  vs.dt_fraction = c.s.dt_fraction;
  vs.model = on_engine(c.engine, tangential_model());
  auto dm = tangential_model();
  dm[nbody::Kind::damping] = "pd08";
  experiments::VibrateSetup ds = vs;
  ds.model = on_engine(c.engine, dm);
  const auto ru = experiments::vibration(c.engine, vs, "undamped");
  const auto rd = experiments::vibration(c.engine, ds, "damped");
  const double dt = experiments::engine_timestep(experiments::plan_vibration(vs).grains, vs.model, vs.dt_fraction,
                                                 {c.s.material});
  const auto [kmin, kmax] = stiffness_range(j, j.delta0 * (1 - 1.5 * vs.amplitude), j.delta0 * (1 + vs.amplitude));
  const double wmax_dt2 = kmax / pair.mu * dt * dt;
  {
    Check k = c.make("vibration.energy_conservation");
    double dev = 0;
    for (std::size_t i = 0; i < ru.total.size(); ++i)
      if (ru.t[i] <= 100 * ru.period) dev = std::max(dev, std::abs(ru.total[i] - ru.E0) / ru.E0);
    k.analytic = 0;
    k.simulated = dev;
    k.tolerance = wmax_dt2 / 4;
    k.tolerance_source = "velocity-Verlet energy oscillation (omega dt)^2/4 with the largest JKR stiffness over the "
                         "swept overlaps (amplitude 0.1 delta0), dt = " + num(dt) + " s";
    k.decide();
    c.add(k);
  }
  {
    Check k = c.make("vibration.damping_decay");
    const double decay = ds.model.damping_decay, periods = ds.model.damping_periods;
    k.analytic = 1 - decay;
    k.simulated = rd.energy_left(periods);
    const double cdamp = contact::weak_damping_constant(pair.mu, j.k_n, decay, periods);
    const double ripple = cdamp / (pair.mu * omega);
    const double anh = 0.5 * (kmax - kmin) / j.k_n;
    k.tolerance = (ripple + wmax_dt2 / 4 + anh) * k.analytic;
    k.tolerance_source = "in-period modulation of a weakly damped oscillator's energy c/(mu omega) = " + num(ripple) +
                         " + Verlet (omega dt)^2/4 = " + num(wmax_dt2 / 4) +
                         " + the stiffness spread over the swept overlaps (kmax - kmin)/(2 k_n) = " + num(anh) +
                         " (eq. 4.11 is exact for the linear oscillator)";
    k.decide();
    io::PlotSpec ps;
    ps.title = "vibrating pair (amplitude 0.1 delta0): vibration energy / E0";
    ps.xlabel = "t / T";
    ps.ylabel = "E_vib / E0";
    ps.logy = true;
    io::Series a{"undamped", {}, {}, {}, {}, true, false, "#1f77b4", false};
    io::Series b{"damping pd08", {}, {}, {}, {}, true, false, "#d62728", false};
    io::Series e{"exp(-c t / mu) (eq. 4.11)", {}, {}, {}, {}, true, false, "#444", true};
    for (std::size_t i = 0; i < ru.t.size(); ++i) {
      a.x.push_back(ru.t[i] / ru.period);
      a.y.push_back(ru.total[i] / ru.E0);
    }
    for (std::size_t i = 0; i < rd.t.size(); ++i) {
      b.x.push_back(rd.t[i] / rd.period);
      b.y.push_back(rd.total[i] / rd.E0);
      e.x.push_back(rd.t[i] / rd.period);
      e.y.push_back(std::exp(-cdamp * rd.t[i] / pair.mu));
    }
    ps.series = {a, b, e};
    k.figure = ps;
    c.add(k);
  }
}

// ------------------------------------------------------------------------------------------------ tangential
void tangential_group(Ctx& c) {
  if (!c.any("tangential")) return;
  const auto pair = contact::pair_properties(c.s.material, c.s.radius, contact::Geometry::sphere_sphere);
  const auto& j = pair.jkr;
  const double r = c.s.radius, d = 2 * r - j.delta0;
  auto bonded = [&] {
    experiments::DrivePlan p;
    p.grains = experiments::equal_grains({Vector3d::Zero(), Vector3d(d, 0, 0)}, r, c.s.material.name);
    p.grains.contacts.emplace_back(0, 1);
    p.materials = {c.s.material};
    p.model = tangential_model();
    p.dt_fraction = c.s.dt_fraction;
    return p;
  };
  const bool drive = c.engine.features().two_grain_drive;
  const std::string no_drive = "the " + c.engine.name() + " engine has no two-grain drive protocol; its tangential "
                               "caps (lammps-2021) are load-dependent, mu |F_ne + 2 Fc|";
  if (c.wanted("tangential.rolling_energy")) {
    if (!drive) c.skip("tangential.rolling_energy", no_drive);
    else {
      c.tell("tangential.rolling_energy");
      // Grain 1 pushed along +y by 3 M_crit / r0 (1 % of the sliding threshold) rolls round the fixed grain 0
      // without slipping; between orbit angles 0.1 and 0.1 + pi/4 it turns by pi/2 relative to grain 0.
      auto p = bonded();
      const double M_crit = pair.k_r * j.R * pair.xi_roll;
      p.external_force = Vector3d(0, 3 * M_crit / r, 0);
      const double th_a = 0.1, th_b = th_a + kPi / 4;
      // Time to orbit: a ~ F/m_eff with m_eff = (7/5) m: t ~ sqrt(2 s / a) for s = d th_b; 4x margin.
      const double m = contact::sphere_mass(r, c.s.material.density);
      p.duration = 4 * std::sqrt(2 * d * th_b / (p.external_force.y() / (1.4 * m))) + 1e-9;
      const auto rec = c.engine.drive(p, "rolling");
      double Da = -1, Db = -1, step_max = 0;
      bool kept = true;
      for (std::size_t k = 0; k < rec.t.size(); ++k) {
        const double th = std::atan2(rec.x[k].y(), rec.x[k].x());
        if (rec.contacts[k] != 1) kept = false;
        if (k > 0) step_max = std::max(step_max, rec.dissipated[k].rolling - rec.dissipated[k - 1].rolling);
        if (Da < 0 && th >= th_a) Da = rec.dissipated[k].rolling;
        if (Db < 0 && th >= th_b) {
          Db = rec.dissipated[k].rolling;
          break;
        }
      }
      Check k = c.make("tangential.rolling_energy");
      k.analytic = pair.E_roll;
      k.simulated = Db >= 0 && Da >= 0 ? Db - Da : kNaN;
      k.tolerance = 2 * step_max;
      k.tolerance_source = "the window opens and closes at the first step past each orbit angle: one step's rolling "
                           "dissipation at each end (largest step " + num(step_max) + " J)";
      const double slid = rec.dissipated.empty() ? 0 : rec.dissipated.back().sliding;
      k.note = "sliding dissipation (no slip expected): " + num(slid) + " J; contact kept: " + (kept ? "yes" : "NO");
      k.decide(kept && slid == 0.0 && Db >= 0);
      c.add(k);
    }
  }
  if (c.wanted("tangential.sliding_onset")) {
    if (!drive) c.skip("tangential.sliding_onset", no_drive);
    else {
      c.tell("tangential.sliding_onset");
      // Grain 1 prescribed (no rotation) translated along y: the pointers n1 = x, n2 = -x stay, so the rolling
      // displacement R(n1 + n2) stays zero and the sliding displacement (Wada07: r1 n1 - r2 n2 projected on the
      // tangent plane) is 2 r0 sin(theta), theta the turn of the line of centres: the translation y times 2 r0/d.
      auto p = bonded();
      const double dt = experiments::engine_timestep(p.grains, p.model, p.dt_fraction, p.materials);
      const double h = pair.xi_slide / 1000, v = h / dt;
      p.legs = {{3 * pair.xi_slide / v, Vector3d(0, v, 0)}};
      const auto rec = c.engine.drive(p, "sliding");
      double y_on = kNaN, F_cap = 0;
      for (std::size_t k = 1; k < rec.t.size(); ++k) {
        if (std::isnan(y_on) && rec.dissipated[k].sliding > 0) y_on = 2 * r * rec.x[k].y() / rec.x[k].norm();
        const Vector3d n = rec.x[k].normalized();
        F_cap = std::max(F_cap, (rec.force[k] - rec.force[k].dot(n) * n).norm());
      }
      Check k = c.make("tangential.sliding_onset");
      k.analytic = pair.xi_slide;
      k.simulated = y_on;
      k.tolerance = h * 2 * r / d;
      k.tolerance_source = "one step of the prescribed travel h = xi_s,crit/1000, as sliding displacement h 2 r0/d "
                           "(dissipation is booked at the first step past the threshold)";
      k.note = "simulated: the sliding displacement 2 r0 sin(theta) at the first step with sliding dissipation; "
               "tangential force at the cap " + num(F_cap) + " N; k_s xi_s,crit (2 r0/d) = " +
               num(pair.k_s * pair.xi_slide * 2 * r / d) + " N";
      k.decide(std::isfinite(y_on));
      c.add(k);
    }
  }
  if (c.wanted("tangential.twisting_onset")) {
    if (!drive) c.skip("tangential.twisting_onset", no_drive);
    else {
      c.tell("tangential.twisting_onset");
      // Grain 1 free, spun about the line of centres with 4x the threshold's spring energy.
      auto p = bonded();
      const double m = contact::sphere_mass(r, c.s.material.density), I = 0.4 * m * r * r;
      const double w0 = std::sqrt(4 * pair.k_t * pair.phi_twist * pair.phi_twist / I);
      p.initial_spin = Vector3d(w0, 0, 0);
      p.duration = 2 * pair.phi_twist / w0 + 1e-12;
      const auto rec = c.engine.drive(p, "twisting");
      double phi = 0, phi_on = kNaN;
      for (std::size_t k = 1; k < rec.t.size(); ++k) {
        phi += 0.5 * (rec.w[k].x() + rec.w[k - 1].x()) * (rec.t[k] - rec.t[k - 1]);
        if (rec.dissipated[k].twisting > 0) {
          phi_on = phi;
          break;
        }
      }
      Check k = c.make("tangential.twisting_onset");
      k.analytic = pair.phi_twist;
      k.simulated = phi_on;
      k.tolerance = w0 * rec.dt;
      k.tolerance_source = "one step's twist at the initial spin, omega0 dt (the spin only slows down)";
      k.note = "spin " + num(w0) + " rad/s, spring energy at threshold 1/4 of the spin energy";
      k.decide(std::isfinite(phi_on));
      c.add(k);
    }
  }
  if (c.wanted("tangential.collision_energy_balance")) {
    const auto f = c.engine.features();
    if (!f.flat_walls || !f.oblique_impacts || !f.energy_balance)
      c.skip("tangential.collision_energy_balance",
             "the " + c.engine.name() + " engine has no oblique impacts on a flat with energy bookkeeping");
    else {
      c.tell("tangential.collision_energy_balance");
      experiments::CollideSetup cs;
      cs.material = c.s.material;
      cs.radius = c.s.radius;
      cs.target = experiments::Target::flat;
      cs.angle = 0.7;
      cs.model = on_engine(c.engine, tangential_model());
      cs.dt_fraction = c.s.dt_fraction;
      // Fast enough to bounce (10x the JKR-only v_crit onto a flat), oblique: it rolls, slides and breaks.
      const double v = 10 * experiments::predicted_critical_velocity(c.engine, cs);
      const auto hit = experiments::collide(c.engine, cs, v, "balance");
      const auto& D = hit.final_energies.dissipated;
      Check k = c.make("tangential.collision_energy_balance");
      k.analytic = 0;
      k.simulated = hit.energy_balance_error;
      const double w_dt = 2 * kPi * cs.dt_fraction;
      k.tolerance = w_dt * w_dt / 4;
      k.tolerance_source = "velocity-Verlet energy oscillation (omega dt)^2/4 at dt = " + num(cs.dt_fraction) +
                           " T_min (the stiffest contact mode)";
      const bool all = D.rolling > 0 && D.sliding > 0 && D.onset > 0 && D.breaking > 0 && !hit.stuck;
      k.note = "v = " + num(v) + " m/s at 0.7 rad; dissipated: rolling " + num(D.rolling) + " J, sliding " +
               num(D.sliding) + " J, onset " + num(D.onset) + " J, breaking " + num(D.breaking) +
               " J (all must be > 0: the control that every channel was exercised)";
      k.decide(all);
      c.add(k);
    }
  }
}

// ------------------------------------------------------------------------------------------------ waves
struct ChainRun {
  experiments::ChainResult res;
  experiments::ReleaseRecord rec;
};
ChainRun chain_run(Ctx& c, int n, double amplitude, const std::string& run) {
  experiments::ChainSetup cs;
  cs.material = c.s.material;
  cs.radius = c.s.radius;
  cs.grains = n;
  cs.amplitude = amplitude;
  cs.model = on_engine(c.engine, tangential_model());
  cs.dt_fraction = c.s.dt_fraction;
  const auto plan = experiments::plan_chain(cs);
  ChainRun out;
  out.rec = c.engine.release(plan.release, run);
  out.res = experiments::finish_chain(plan, out.rec);
  return out;
}

void waves_group(Ctx& c) {
  if (!c.any("waves")) return;
  if (c.wanted("waves.chain_speed_n")) {
    c.tell("waves.chain_speed_n");
    const auto r = chain_run(c, 50, 0.1, "chain50");
    Check k = c.make("waves.chain_speed_n");
    k.analytic = r.res.analytic;
    k.simulated = r.res.speed_velocity_peak;
    k.tolerance = k.analytic / 49;
    k.tolerance_source = "arrival criterion (the first velocity maximum of the last grain) resolves the front to one "
                         "grain spacing: 1/(n - 1) of the travel time";
    k.note = "arrival t = " + num(r.res.t_velocity_peak) + " s over " + num(r.res.distance) +
             " m; other criteria: half-max " + num(r.res.speed_half_max) + " m/s, 1 % threshold " +
             num(r.res.speed_threshold) + " m/s; amplitude 0.1 delta0";
    k.decide();
    io::PlotSpec ps;
    ps.title = "50-grain chain: velocity of the last grain";
    ps.xlabel = "t [s]";
    ps.ylabel = "v [m/s]";
    io::Series s{"last grain", {}, {}, {}, {}, true, false, "#1f77b4", false};
    const std::size_t stride = std::max<std::size_t>(1, r.rec.t.size() / 600);
    double vmax = 0;
    for (std::size_t i = 0; i < r.rec.t.size(); i += stride) {
      s.x.push_back(r.rec.t[i]);
      s.y.push_back(r.rec.vel[i]);
      vmax = std::max(vmax, std::abs(r.rec.vel[i]));
    }
    io::Series a{"arrival (velocity peak)", {r.res.t_velocity_peak, r.res.t_velocity_peak}, {-vmax, vmax}, {}, {},
                 true, false, "#d62728", true};
    io::Series e{"L / c(eq. 4.29)", {r.res.distance / r.res.analytic, r.res.distance / r.res.analytic}, {-vmax, vmax},
                 {}, {}, true, false, "#444", true};
    ps.series = {s, a, e};
    k.figure = ps;
    c.add(k);
  }
  if (c.wanted("waves.chain_speed_infinite")) {
    c.tell("waves.chain_speed_infinite");
    const auto a = chain_run(c, 25, 0.1, "chain25");
    const auto b = chain_run(c, 100, 0.1, "chain100");
    // PD08's bookkeeping: t(n) = L / (c_inf (1 - 1/n)) = n s / c_inf with s = 2 r0 - delta0, so the difference of
    // two arrival times gives c_inf without the start-up of the pulse.
    const double s = a.res.distance / 24;
    Check k = c.make("waves.chain_speed_infinite");
    k.analytic = a.res.analytic_infinite;
    k.simulated = 75 * s / (b.res.t_velocity_peak - a.res.t_velocity_peak);
    k.tolerance = k.analytic * 2.0 / 75;
    k.tolerance_source = "one grain spacing of the arrival criterion at each chain: 2/(n2 - n1)";
    k.note = "arrivals " + num(a.res.t_velocity_peak) + " s (n = 25), " + num(b.res.t_velocity_peak) + " s (n = 100)";
    k.decide();
    c.add(k);
  }
}

// ------------------------------------------------------------------------------------------------ lattice
void lattice_group(Ctx& c) {
  if (!c.any("lattice")) return;
  c.tell("lattice");
  aggregate::BuildOptions o;
  o.kind = aggregate::Kind::simple_cubic;
  o.grains = 125;  // 5 x 5 x 5 cells: the box (10 r0) exceeds twice the interaction range
  o.radius = c.s.radius;
  o.material = c.s.material.name;
  o.periodic = true;
  auto agg = aggregate::build(o);
  const auto j = contact::pair_properties(c.s.material, c.s.radius, contact::Geometry::sphere_sphere).jkr;
  const double a = (agg.box_hi.x() - agg.box_lo.x()) / 5.0;
  experiments::ProbeSetup p;
  // Strain rate such that the window takes ~ 100 steps at dt_fraction; the bonds break at (delta0 + delta_c)/a.
  const double e_break = (j.delta0 + j.delta_c) / a;
  p.max_strain = 3 * e_break;
  p.modulus_strain = 0.035 * e_break;
  p.sample_steps = 1;
  p.smoothing_strain = 0;
  experiments::IsotropicSetup is;
  is.model = on_engine(c.engine, tangential_model());
  is.dt_fraction = c.s.dt_fraction;
  const double dt = experiments::engine_timestep(agg, is.model, is.dt_fraction, {c.s.material});
  p.edge_speed = p.modulus_strain * a * 5 / (100 * dt);  // mean edge 5a, 100 steps over the modulus window
  const auto r = experiments::probe(c.engine, agg, p, is, "lattice");
  {
    Check k = c.make("lattice.bulk_modulus");
    k.analytic = j.k_n / (3 * a);
    k.simulated = r.bulk_modulus;
    const auto [kmin, kmax] = stiffness_range(j, j.delta0 - a * p.modulus_strain, j.delta0);
    const double tol = std::max(kmax / j.k_n - 1, 1 - kmin / j.k_n) + 4 * p.modulus_strain;
    k.tolerance = tol * k.analytic;
    k.tolerance_source = "the least-squares slope averages the JKR stiffness over the window's overlaps (range " +
                         num(std::max(kmax / j.k_n - 1, 1 - kmin / j.k_n)) + " of k_n) + the geometric terms 4 e_m = " +
                         num(4 * p.modulus_strain);
    k.note = "modulus window strain " + num(p.modulus_strain) + ", " + std::to_string(r.modulus_samples) +
             " samples, sigma " + num(r.bulk_modulus_sigma) + " Pa; a = " + num(a) + " m";
    k.decide(r.modulus_samples >= 3);
    c.add(k);
  }
  {
    Check k = c.make("lattice.tensile_strength");
    k.analytic = j.Fc / (a * a);
    k.simulated = r.tensile_strength;
    k.tolerance = (2 * e_break + 1e-5) * k.analytic;
    k.tolerance_source = "T = Fc/d^2 with d = a(1 + e*), e* below the rupture strain (delta0 + delta_c)/a: 2 e_break = " +
                         num(2 * e_break) + ", + 1e-5 sampling of the peak";
    k.note = "strain at T " + num(r.tensile_strain) + " (rupture strain " + num(e_break) + "); edge speed " +
             num(p.edge_speed) + " m/s";
    k.decide(r.tensile_strain > 0 && r.tensile_strain < 1.05 * e_break);
    io::PlotSpec ps;
    ps.title = "bonded periodic sc lattice, isotropic expansion";
    ps.xlabel = "linear strain";
    ps.ylabel = "tension -P [Pa]";
    io::Series s{"engine", {}, {}, {}, {}, true, false, "#1f77b4", false};
    for (const auto& x : r.curve) {
      s.x.push_back(x.strain);
      s.y.push_back(-x.pressure);
    }
    io::Series t{"Fc / a^2", {0, p.max_strain}, {k.analytic, k.analytic}, {}, {}, true, false, "#444", true};
    ps.series = {s, t};
    k.figure = ps;
    c.add(k);
  }
}

// ------------------------------------------------------------------------------------------------ full
void full_group(Ctx& c) {
  if (!c.s.full || !c.any("full")) return;
  // Comparisons: published laws the model is not built to reproduce exactly; reported as ratios, no verdict.
  if (c.wanted("full.vcrit_dominik_tielens")) {
    c.tell("full.vcrit_dominik_tielens");
    experiments::CollideSetup cs;
    cs.material = c.s.material;
    cs.radius = c.s.radius;
    cs.model = tangential_model();
    cs.dt_fraction = c.engine.features().resolved_events ? c.s.dt_fraction : c.s.dt_fraction / 10;
    try {
      const auto v = vcrit_run(c, cs, 1e-3);
      const auto pair = experiments::collision_pair(cs);
      Check k = c.make("full.vcrit_dominik_tielens");
      k.analytic = contact::v_crit_dominik_tielens(pair.jkr.gamma, pair.jkr.E_star, pair.jkr.R, c.s.material.density);
      k.simulated = v.cv.v_crit;
      k.status = Status::comparison;
      k.note = "ratio measured / DT97 = " + num(k.simulated / k.analytic) +
               " (DT97's 1.07 prefactor is a fit to their energy criterion, not the cycle energy)";
      c.add(k);
    } catch (const InputError& e) {
      c.skip("full.vcrit_dominik_tielens", e.what());
    }
  }
  if (c.wanted("full.chain_amplitude")) {
    c.tell("full.chain_amplitude");
    const auto r = chain_run(c, 50, 2.0, "chain50a2");
    Check k = c.make("full.chain_amplitude");
    k.analytic = r.res.analytic;
    k.simulated = r.res.speed_velocity_peak;
    k.status = Status::comparison;
    k.note = "ratio " + num(k.simulated / k.analytic) + ": JKR stiffens under compression, the speed grows with the "
             "amplitude (PD08)";
    c.add(k);
  }
  // Aggregate level: two laterally periodic RBD cakes (150 grains, seeds 1 and 2) compressed isotropically in a
  // periodic box at 0.5 m/s (scaled with the radius) to phi = 0.4; P at phi = 0.3 (samples within 0.01) against
  // the published laws, the spread being the two seeds'.
  const std::vector<std::string> laws = {"kataoka2013", "tatsuuma2023", "omnidirectional"};
  bool want_comp = false;
  for (const auto& l : laws) want_comp = want_comp || c.wanted("full.compression_" + l);
  const bool want_wave = c.wanted("full.sound_speed_teiser2007");
  if (!want_comp && !want_wave) return;
  const double r = c.s.radius, scale = r / 0.6e-6;
  std::string dropped;
  const nbody::ModelConfig model = default_on_engine(c.engine, c.s.material, dropped);
  const std::string model_note = dropped.empty() ? "" : "; on this engine: " + dropped;
  auto cake = [&](std::uint64_t seed) {
    aggregate::BuildOptions o;
    o.kind = aggregate::Kind::rbd;
    o.grains = 150;
    o.radius = r;
    o.material = c.s.material.name;
    o.periodic = true;
    o.substrate_width = 5.5e-6 * scale;
    o.seed = seed;
    return aggregate::build(o);
  };
  if (want_comp) {
    c.tell("full.compression");
    const double phi = 0.3;
    std::vector<double> P;
    io::PlotSpec ps;
    ps.title = "isotropic compression of periodic RBD cakes (150 grains) against published laws";
    ps.xlabel = "filling factor";
    ps.ylabel = "P [Pa]";
    ps.logy = true;
    for (std::uint64_t seed : {1, 2}) {
      experiments::IsotropicSetup is;
      is.edge_speed = 0.5 * std::sqrt(scale);
      is.max_filling_factor = 0.4;
      is.max_pressure = 1e9;
      is.model = model;
      is.dt_fraction = c.s.dt_fraction;
      const auto run = c.engine.compress_box(cake(seed), is, experiments::RunControl{}, {}, "rbd" + std::to_string(seed));
      double sum = 0;
      int n = 0;
      io::Series sr{"seed " + std::to_string(seed), {}, {}, {}, {}, true, false, "", false};
      for (const auto& x : run.result.samples) {
        if (std::abs(x.filling_factor - phi) < 0.01) {
          sum += x.pressure;
          ++n;
        }
        sr.x.push_back(x.filling_factor);
        sr.y.push_back(x.pressure);
      }
      ps.series.push_back(sr);
      P.push_back(n > 0 ? sum / n : kNaN);
    }
    const double mean = 0.5 * (P[0] + P[1]);
    for (const auto& name : laws) {
      const auto law = tables::laws::law(name, c.s.material, r);
      io::Series ls{law.name, {}, {}, {}, {}, true, false, "", true};
      for (int k = 0; k <= 40; ++k) {
        const double f = 0.12 + 0.28 * k / 40.0;
        ls.x.push_back(f);
        ls.y.push_back(law.value(f));
      }
      ps.series.push_back(ls);
    }
    for (const auto& name : laws) {
      const std::string cname = "full.compression_" + name;
      if (!c.wanted(cname)) continue;
      const auto law = tables::laws::law(name, c.s.material, r);
      Check k = c.make(cname);
      k.analytic = law.value(phi);
      k.simulated = mean;
      k.status = Status::comparison;
      k.note = "ratio simulated/law " + num(mean / k.analytic) + "; seeds: " + num(P[0]) + ", " + num(P[1]) +
               " Pa (spread " + num(std::abs(P[0] - P[1]) / 2) + " Pa); law: " + law.formula + " (" + law.citation +
               "; stated for phi " + num(law.phi_min) + "-" + num(law.phi_max) + ")" +
               (phi < law.phi_min || phi > law.phi_max ? "; phi = 0.3 is OUTSIDE the law's stated range" : "") +
               model_note;
      if (name == laws.front()) k.figure = ps;
      c.add(k);
    }
  }
  if (want_wave) {
    c.tell("full.sound_speed_teiser2007");
    const auto agg = cake(1);
    experiments::WaveSetup ws;
    ws.force = 5e-8 * scale;  // PD08's weak push, scaled with Fc ~ r0
    ws.duration = 2e-6 * scale;
    ws.model = model;
    ws.dt_fraction = c.s.dt_fraction;
    experiments::WaveResult res;
    try {
      res = experiments::wave(c.engine, agg, ws, "teiser");
    } catch (const InputError& e) {
      c.skip("full.sound_speed_teiser2007", std::string("not on this engine: ") + e.what());
      return;
    }
    const auto law = tables::laws::teiser2007_sound_speed(r);
    Check k = c.make("full.sound_speed_teiser2007");
    k.analytic = law.value(0.15);
    k.simulated = res.far_mean_speed;
    k.status = Status::comparison;
    k.note = "ratio " + num(res.far_mean_speed / k.analytic) + "; " + std::to_string(res.responded) +
             " grains responded; " + law.formula + " (" + law.citation + "); PD08: the laboratory lies between the "
             "weak (5e-8 N) and strong (5e-6 N) push" + model_note;
    c.add(k);
  }
}

}  // namespace

std::vector<std::string> check_names(bool full) {
  std::vector<std::string> v;
  for (const auto& s : specs())
    if (full || !s.full_only) v.push_back(s.name);
  return v;
}

void Setup::validate() const {
  material.validate();
  require_in_range("--radius", radius, 0.0, 1e-2, "m");
  require_in_range("--dt-fraction", dt_fraction, 0.0, 1.0 / 3.0, "of the shortest contact period", false, true);
  if (!only.empty()) {
    bool any = false;
    for (const auto& s : specs()) any = any || matches(only, s.name);
    if (!any) {
      std::string all;
      for (const auto& s : specs()) all += (all.empty() ? "" : ", ") + std::string(s.name);
      throw InputError("--only", only, "a check or group name: " + all);
    }
  }
}

Report run(Engine& engine, const Setup& s, const std::function<void(const std::string&)>& progress) {
  s.validate();
  const auto t0 = std::chrono::steady_clock::now();
  Report rep;
  rep.material = s.material.name;
  rep.radius = s.radius;
  rep.engine = engine.name();
  rep.full = s.full;
  Ctx c{engine, s, rep.checks, progress};
  if (!s.engine_unavailable.empty()) {
    for (const auto& sp : specs()) c.skip(sp.name, s.engine_unavailable);
  } else {
    jkr_group(c);
    sticking_group(c);
    vibration_group(c);
    tangential_group(c);
    waves_group(c);
    lattice_group(c);
    full_group(c);
  }
  // Report order = the table's order.
  std::stable_sort(rep.checks.begin(), rep.checks.end(), [](const Check& a, const Check& b) {
    auto idx = [](const std::string& n) {
      const auto& v = specs();
      for (std::size_t k = 0; k < v.size(); ++k)
        if (n == v[k].name) return k;
      return v.size();
    };
    return idx(a.name) < idx(b.name);
  });
  for (auto& k : rep.checks)
    if (k.figure) k.plot = k.name + ".svg";
  rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace dustcake::validate
