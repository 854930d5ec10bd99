#include "dustcake/experiments/deform.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dustcake/core/error.hpp"
#include "dustcake/core/format.hpp"
#include "dustcake/core/tasks.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/engine.hpp"
#include "dustcake/experiments/isotropic.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

void DeformPlan::validate() const {
  if (max_steps < 0) throw InputError("deformation max steps", std::to_string(max_steps), ">= 0 (0 = off)");
  if (hold_steps < 0) throw InputError("deformation hold steps", std::to_string(hold_steps), ">= 0 (0 = no hold)");
  const bool held = !(edge_speed.cwiseAbs().maxCoeff() > 0.0);
  if (held && max_steps == 0)
    throw InputError("deformation edge speed", "0 on every axis", "non-zero (0 only for a control with max steps > 0)");
  if (held && !(response_weights.cwiseAbs().maxCoeff() > 0.0))
    throw InputError("control response weights", "0 on every axis", "the weights of the run it controls");
  require_in_range("--speed", edge_speed.cwiseAbs().maxCoeff(), 0.0, 100.0, "m/s", held);
  if (sample_steps < 1) throw InputError("sample steps", std::to_string(sample_steps), ">= 1");
  if (control_axis < -1 || control_axis > 2) throw InputError("control axis", std::to_string(control_axis), "-1, 0, 1, 2");
  require_in_range("--max-strain", max_strain, 0.0, 1.0, "", false, true);
  require_in_range("--stress-fraction", stress_fraction, 0.0, 1.0, "", true, false);
  require_in_range("--min-strain", min_strain, 0.0, max_strain, "", true, false);
}

Eigen::Vector3d DeformPlan::direction() const {
  if (response_weights.cwiseAbs().maxCoeff() > 0.0) return response_weights / response_weights.cwiseAbs().maxCoeff();
  return edge_speed / edge_speed.cwiseAbs().maxCoeff();
}

double tensile_response(const DeformPlan& plan, const IsotropicSample& x) {
  const Eigen::Vector3d n = plan.direction();
  return -n.dot(x.stress) / n.cwiseAbs().sum();
}

std::string DeformStopRule::after(const IsotropicSample& x, double control, long contacts) {
  const double resp = tensile_response(m_plan, x);
  if (std::abs(control) >= m_plan.min_strain) m_peak = std::max(m_peak, resp);
  if (std::abs(control) >= m_plan.max_strain) return m_plan.strain_reason;
  if (m_plan.max_steps > 0 && m_steps_done >= m_plan.max_steps) return "steps reached the control's length";
  if (m_plan.stress_fraction > 0 && m_peak > 0 && std::abs(control) >= m_plan.min_strain &&
      resp < m_plan.stress_fraction * m_peak)
    return "stress fell below --stress-fraction of its peak";
  if (contacts == 0) return "no contacts left";  // contacts < 0: unknown to the engine, not applied
  return "";
}

DeformRecord deform_system(nbody::System& sys, double vol, const DeformPlan& plan,
                           const std::function<void(const DeformRecord&)>& after_sample) {
  plan.validate();
  DeformRecord rec;
  rec.dt = sys.dt();
  const double dt = sys.dt();
  const Eigen::Vector3d Lk0 = sys.periodic_box().length();
  const double L0 = Lk0.mean();
  Eigen::Vector3d s = plan.edge_speed;  // set to 0 when a ramp-and-hold plan starts its hold
  const bool isotropic = s.x() == s.y() && s.y() == s.z();
  long hold_end = -1;  // the step the hold ends at (ramp and hold), -1 before the hold
  const auto n = static_cast<double>(sys.size());
  const long S = plan.sample_steps;
  double sumP = 0, sumE = 0;
  Eigen::Vector3d sumS = Eigen::Vector3d::Zero(), sumEk = Eigen::Vector3d::Zero();
  DeformStopRule stop(plan);
  long k = 0;
  while (true) {
    const Eigen::Vector3d Lk = sys.periodic_box().length();
    const double L = Lk.mean();
    // The step, then the box rescaled (System::step_scaled: the numbers of step() and scale_periodic_box(f)).
    Eigen::Vector3d f;
    if (isotropic) {
      f = Eigen::Vector3d::Constant((L + s.x() * dt) / L);
    } else {
      // lambda_k = L_k L0 / L_k0: edge k in mean-edge units; lambda_k(t) = L0 + s_k t.
      for (int a = 0; a < 3; ++a) {
        const double lambda = Lk[a] * L0 / Lk0[a];
        f[a] = (lambda + s[a] * dt) / lambda;
      }
    }
    sys.step_scaled(f);
    ++rec.steps;
    ++k;
    const auto [P, sigma] = sys.virial_pressure_and_stress();
    sumP += P;
    sumS += sigma;
    const Eigen::Vector3d Lnow = sys.periodic_box().length();
    const double e = Lnow.mean() / L0 - 1.0;
    const Eigen::Vector3d ek = Lnow.cwiseQuotient(Lk0) - Eigen::Vector3d::Ones();
    sumE += e;
    sumEk += ek;
    if (k < S) continue;
    IsotropicSample x;
    x.time = sys.time();
    x.edge = Lnow.mean();
    x.lengths = Lnow;
    x.volume = sys.periodic_box().volume();
    x.filling_factor = vol / x.volume;
    x.pressure = sumP / static_cast<double>(k);
    x.strain = sumE / static_cast<double>(k);
    x.stress = sumS / static_cast<double>(k);
    x.axis_strain = sumEk / static_cast<double>(k);
    const long cc = grain_contacts(sys);
    x.coordination = 2.0 * static_cast<double>(cc) / n;
    rec.samples.push_back(x);
    sumP = sumE = 0;
    sumS.setZero();
    sumEk.setZero();
    k = 0;
    // The stop rule: on the strain at this step (not the sample mean), the response of the sample, the contacts.
    stop.set_steps(rec.steps);
    if (hold_end >= 0) {  // the hold: only its length and the contacts end it
      if (rec.steps >= hold_end) rec.stop_reason = "hold time reached";
      else if (cc == 0) rec.stop_reason = "no contacts left";
    } else {
      rec.stop_reason = stop.after(x, plan.control_axis < 0 ? e : ek[plan.control_axis], cc);
      if (plan.hold_steps > 0 && rec.stop_reason == plan.strain_reason) {
        // The ramp is done: hold the box from the next step on (f = 1 exactly: the edges stay as they are).
        s.setZero();
        hold_end = rec.steps + plan.hold_steps;
        rec.hold_from = rec.samples.size();
        rec.stop_reason.clear();
      }
    }
    if (after_sample) after_sample(rec);
    if (!rec.stop_reason.empty()) break;
  }
  return rec;
}

// ----------------------------------------------------------------------------------- tension and shear
namespace {
constexpr std::array<Keyword<DeformMode>, 3> kModes{
    {{DeformMode::isotropic, "isotropic"}, {DeformMode::uniaxial, "uniaxial"}, {DeformMode::pure_shear, "shear"}}};
}  // namespace

DeformMode parse_deform_mode(const std::string& s) { return parse_keyword(kModes, s, "--mode"); }
std::string to_string(DeformMode m) { return std::string(keyword_of(kModes, m)); }

StrengthSetup::StrengthSetup() { nbody::apply_preset("default", model); }

DeformPlan strength_plan(const StrengthSetup& s, double L0, double dt) {
  if (s.axis < 0 || s.axis > 2) throw InputError("--axis", std::to_string(s.axis), "0, 1 or 2 (x, y, z)");
  require_in_range("--speed", s.edge_speed, 0.0, 100.0, "m/s");
  require_in_range("--max-strain", s.max_strain, 0.0, 1.0, "", false, true);
  require_in_range("--stress-fraction", s.stress_fraction, 0.0, 1.0, "", true, false);
  if (s.sample_steps < 0) throw InputError("--sample-steps", std::to_string(s.sample_steps), ">= 0 (0 = automatic)");
  DeformPlan p;
  p.model = s.model;
  p.dt_fraction = s.dt_fraction;
  p.max_strain = s.max_strain;
  p.stress_fraction = s.stress_fraction;
  p.min_strain = s.min_strain;
  p.strain_reason = "strain reached --max-strain";
  switch (s.mode) {
    case DeformMode::isotropic:
      p.edge_speed = Eigen::Vector3d::Constant(s.edge_speed);
      p.control_axis = -1;
      break;
    case DeformMode::uniaxial:
      p.edge_speed[s.axis] = s.edge_speed;
      p.control_axis = s.axis;
      break;
    case DeformMode::pure_shear:
      p.edge_speed[s.axis] = s.edge_speed;
      p.edge_speed[(s.axis + 1) % 3] = -s.edge_speed;
      p.control_axis = s.axis;
      break;
  }
  // Automatic sampling: about 200 samples up to max_strain, at most 200 steps each.
  const double steps_total = s.max_strain * L0 / (s.edge_speed * dt);
  p.sample_steps = s.sample_steps > 0 ? s.sample_steps : std::clamp(static_cast<long>(steps_total / 200.0), 1L, 200L);
  p.validate();
  return p;
}

StrengthResult finish_strength(const StrengthSetup& s, const DeformPlan& plan, DeformRecord rec) {
  StrengthResult r;
  r.mode = s.mode;
  r.axis = s.axis;
  std::vector<double> xs, ys;
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t kpeak = npos;
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    const auto& x = rec.samples[k];
    const double e = plan.control_axis < 0 ? x.strain : x.axis_strain[plan.control_axis];
    const double S = tensile_response(plan, x);
    const bool eligible = std::abs(e) >= plan.min_strain;
    if (eligible && (kpeak == npos || S > r.peak_stress)) {
      r.peak_stress = S;
      r.peak_strain = e;
      kpeak = k;
    }
    if (std::abs(e) <= 0.1 * s.max_strain) {
      xs.push_back(e);
      ys.push_back(S);
    }
  }
  r.peak_passed = kpeak != npos && kpeak + 1 < rec.samples.size();
  if (xs.size() >= 2) r.modulus = fit_line(xs, ys).slope;
  r.plan = plan;
  r.record = std::move(rec);
  return r;
}

StrengthResult strength(Engine& engine, const aggregate::Aggregate& snap, const StrengthSetup& s, const std::string& run) {
  return strength(engine, snap, s, DeformHooks{}, run);
}

StrengthResult strength(Engine& engine, const aggregate::Aggregate& snap, const StrengthSetup& s,
                        const DeformHooks& hooks, const std::string& run) {
  require_periodic_snapshot(snap);
  const double dt = engine_timestep(snap, s.model, s.dt_fraction);
  const DeformPlan plan = strength_plan(s, (snap.box_hi - snap.box_lo).mean(), dt);
  return finish_strength(s, plan, engine.deform(snap, plan, hooks, run));
}

// ----------------------------------------------------------------------------------- strength of the live state
void LiveStrengthSetup::validate() const {
  for (double p : phi) require_in_range("strength phi", p, 0.0, 0.74);
  require_in_range("strength strain rate", strain_rate, 0.0, 1e9, "1/s", true);
  if (axis < 0 || axis > 2) throw InputError("strength axis", std::to_string(axis), "0, 1 or 2 (x, y, z)");
  require_in_range("strength max strain", max_strain, 0.0, 1.0, "", false, true);
  require_in_range("strength stress fraction", stress_fraction, 0.0, 1.0, "", true, false);
  require_in_range("strength smoothing strain", smoothing_strain, 0.0, max_strain, "", false, false);
  require_in_range("strength min strain", min_strain, 0.0, max_strain, "", true, false);
  require_in_range("strength shear max strain", shear_max_strain, 0.0, 1.0, "", true, true);
  if (shear && shear_max_strain > 0) {
    require_in_range("strength smoothing strain", smoothing_strain, 0.0, shear_max_strain, "", false, false);
    require_in_range("strength min strain", min_strain, 0.0, shear_max_strain, "", true, false);
  }
  if (flow_hi > 0) {
    require_in_range("strength flow window start", flow_lo, 0.0, flow_hi, "", true, false);
    require_in_range("strength flow window end", flow_hi, flow_lo, 1.0, "", false, true);
  }
}

FlowStress flow_stress(const std::vector<double>& strain, const std::vector<double>& stress, double lo, double hi) {
  if (strain.size() != stress.size())
    throw InputError("flow stress curve", std::to_string(strain.size()) + " strains for " + std::to_string(stress.size()) +
                                              " stresses", "one strain per stress");
  if (!(lo >= 0 && hi > lo)) throw InputError("flow stress window", format_number(lo) + " .. " + format_number(hi), "0 <= lo < hi");
  FlowStress f;
  double sum = 0;
  for (std::size_t k = 0; k < strain.size(); ++k) {
    const double e = std::abs(strain[k]);
    f.end_strain = std::max(f.end_strain, e);
    if (e < lo || e > hi) continue;
    if (f.samples == 0) f.first = k;
    f.last = k;
    sum += stress[k];
    ++f.samples;
  }
  f.reached = f.samples > 0 && f.end_strain >= hi;
  f.value = f.reached ? sum / f.samples : 0.0;
  return f;
}

FlowStress flow_stress(const StrengthResult& r, double lo, double hi) {
  std::vector<double> e, S;
  const int ax = r.plan.control_axis < 0 ? 2 : r.plan.control_axis;
  for (const auto& x : r.record.samples) {
    e.push_back(r.plan.control_axis < 0 ? x.strain : x.axis_strain[ax]);
    S.push_back(tensile_response(r.plan, x));
  }
  return flow_stress(e, S, lo, hi);
}

StrengthControl finish_flow_control(const StrengthResult& shear, const FlowStress& flow, const DeformRecord& control) {
  StrengthControl c;
  const auto& ts = shear.record.samples;
  if (!flow.reached || ts.empty() || control.samples.empty()) return c;
  const int ax = shear.plan.control_axis < 0 ? 2 : shear.plan.control_axis;
  std::size_t k0 = 0;
  while (k0 + 1 < ts.size() && std::abs(ts[k0].axis_strain[ax]) < shear.plan.min_strain) ++k0;
  const std::size_t last = control.samples.size() - 1;
  c.start = tensile_response(shear.plan, control.samples[std::min(k0, last)]);
  double sum = 0;
  int n = 0;
  for (std::size_t k = flow.first; k <= flow.last; ++k) {
    sum += tensile_response(shear.plan, control.samples[std::min(k, last)]);
    ++n;
  }
  c.change = sum / n - c.start;
  c.peak = tensile_response(shear.plan, control.samples.front());
  for (const auto& x : control.samples) c.peak = std::max(c.peak, tensile_response(shear.plan, x));
  c.signal = flow.value - tensile_response(shear.plan, ts[k0]);
  return c;
}

StrengthControl finish_control(const StrengthResult& tension, DeformRecord control) {
  StrengthControl c;
  const auto& ts = tension.record.samples;
  if (ts.empty() || control.samples.empty()) throw DomainError("strength control: an empty record");
  const int ax = tension.plan.control_axis < 0 ? 2 : tension.plan.control_axis;
  // The window: from the first tension sample at min_strain to the tension's peak sample (the first with the peak).
  std::size_t k0 = 0, kpeak = 0;
  while (k0 + 1 < ts.size() && std::abs(ts[k0].axis_strain[ax]) < tension.plan.min_strain) ++k0;
  for (std::size_t k = k0; k < ts.size(); ++k)
    if (tensile_response(tension.plan, ts[k]) == tension.peak_stress) {
      kpeak = k;
      break;
    }
  kpeak = std::max(kpeak, k0);
  const std::size_t last = control.samples.size() - 1;
  c.start = tensile_response(tension.plan, control.samples[std::min(k0, last)]);
  c.change = tensile_response(tension.plan, control.samples[std::min(kpeak, last)]) - c.start;
  c.peak = tensile_response(tension.plan, control.samples.front());
  for (const auto& x : control.samples) c.peak = std::max(c.peak, tensile_response(tension.plan, x));
  c.signal = tension.peak_stress - tensile_response(tension.plan, ts[k0]);
  c.record = std::move(control);
  return c;
}

LiveFork embedded_fork(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol) {
  LiveFork f;
  {
    auto sys = fork();
    f.edge = sys->periodic_box().length().mean();
    f.dt = sys->dt();
  }
  f.deform = [fork, vol](const DeformPlan& plan, const std::string&) {
    auto sys = fork();
    return deform_system(*sys, vol, plan);
  };
  return f;
}

LiveStrengthResult live_strength(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol,
                                 const LiveStrengthSetup& ls, double compression_rate, const nbody::ModelConfig& model,
                                 double dt_fraction, double phi, double pressure, double coordination) {
  return live_strength(embedded_fork(fork, vol), ls, compression_rate, model, dt_fraction, phi, pressure, coordination);
}

LiveStrengthResult live_strength(const LiveFork& fork, const LiveStrengthSetup& ls, double compression_rate,
                                 const nbody::ModelConfig& model, double dt_fraction, double phi, double pressure,
                                 double coordination) {
  ls.validate();
  LiveStrengthResult r;
  r.run = true;
  r.strain_rate = ls.strain_rate > 0 ? ls.strain_rate : 10.0 * compression_rate;
  auto start = [&](DeformRecord& rec) {
    rec.filling_factor = phi;
    rec.pressure = pressure;
    rec.coordination = coordination;
  };
  auto one = [&](DeformMode mode, double rate, const std::string& tag) {
    const double L0 = fork.edge, dt = fork.dt;
    StrengthSetup s;
    s.mode = mode;
    s.axis = ls.axis;
    s.edge_speed = rate * L0;
    s.max_strain = mode == DeformMode::pure_shear ? ls.shear_limit() : ls.max_strain;
    s.stress_fraction = 0;  // run to max_strain; passed is decided on the whole curve below
    s.min_strain = ls.min_strain;
    s.model = model;
    s.dt_fraction = dt_fraction;
    s.sample_steps = std::max(1L, std::lround(ls.smoothing_strain * L0 / (s.edge_speed * dt)));
    const DeformPlan plan = strength_plan(s, L0, dt);
    DeformRecord rec = fork.deform(plan, tag);
    start(rec);
    StrengthResult r = finish_strength(s, plan, std::move(rec));
    // Passed: a sample after the peak (the first sample with the peak stress, from min_strain on) fell below
    // stress_fraction of it.
    r.peak_passed = false;
    bool after = false;
    for (const auto& x : r.record.samples) {
      const double S = tensile_response(plan, x);
      if (after && S < ls.stress_fraction * r.peak_stress) r.peak_passed = true;
      if (std::abs(x.axis_strain[plan.control_axis]) >= ls.min_strain && S == r.peak_stress) after = true;
    }
    if (!(r.peak_stress > 0)) r.peak_passed = false;
    return r;
  };
  auto change = [](const StrengthResult& half, const StrengthResult& full) {
    return full.peak_stress != 0 ? std::abs(half.peak_stress / full.peak_stress - 1.0) : 1e300;
  };
  // Each run on its own fork, so they are independent tasks (core/tasks.hpp: in parallel inside the table build's
  // pool, else one after the other in this order).
  TaskGroup forks;
  forks.run([&] { r.tension = one(DeformMode::uniaxial, r.strain_rate, "tension"); });
  if (ls.shear) forks.run([&] { r.shear = one(DeformMode::pure_shear, r.strain_rate, "shear"); });
  if (ls.rate_check) {
    forks.run([&] { r.tension_half = one(DeformMode::uniaxial, 0.5 * r.strain_rate, "tension-half"); });
    if (ls.shear) forks.run([&] { r.shear_half = one(DeformMode::pure_shear, 0.5 * r.strain_rate, "shear-half"); });
  }
  forks.wait();
  if (ls.rate_check) {
    r.rate_change = change(r.tension_half, r.tension);
    if (ls.shear) r.shear_rate_change = change(r.shear_half, r.shear);
  }
  if (ls.shear && ls.flow_hi > 0) {
    r.shear_flow = flow_stress(r.shear, ls.flow_lo, ls.flow_hi);
    if (ls.rate_check) r.shear_half_flow = flow_stress(r.shear_half, ls.flow_lo, ls.flow_hi);
  }
  if (ls.control) {
    // After tension and shear: it runs as long as the longer of the two (each stops when its stress has fallen).
    DeformPlan plan = r.tension.plan;
    plan.edge_speed.setZero();
    plan.response_weights = r.tension.plan.direction();
    plan.stress_fraction = 0;
    plan.max_steps = std::max(r.tension.record.steps, r.shear.record.steps);
    DeformRecord rec = fork.deform(plan, "control");
    start(rec);
    // The shear's control: the same held fork, read with the shear's weights (the same steps per sample).
    if (ls.shear) {
      r.shear_control = finish_control(r.shear, rec);
      r.shear_control.record = DeformRecord{};
      r.flow_control = finish_flow_control(r.shear, r.shear_flow, rec);
    }
    r.control = finish_control(r.tension, std::move(rec));
  }
  return r;
}

// ----------------------------------------------------------------------------------- moduli of the live state
void LiveModulusSetup::validate() const {
  for (double p : phi) require_in_range("moduli phi", p, 0.0, 0.74);
  require_in_range("moduli amplitude", amplitude, 0.0, 0.05, "", false, true);
  require_in_range("moduli strain rate", strain_rate, 0.0, 1e9, "1/s", true);
  if (samples < 2) throw InputError("moduli samples", std::to_string(samples), ">= 2");
  if (axis < 0 || axis > 2) throw InputError("moduli axis", std::to_string(axis), "0, 1 or 2 (x, y, z)");
  require_in_range("moduli solid bulk modulus", solid_bulk, 0.0, 1e15, "Pa", true);
  require_in_range("moduli solid shear modulus", solid_shear, 0.0, 1e15, "Pa", true);
  require_in_range("moduli hold time", hold_time, 0.0, 1.0, "s", true);
}

LiveModulusPair finish_live_modulus(DeformMode mode, const DeformPlan& plan, DeformRecord plus, DeformRecord minus,
                                    const DeformRecord& control, double solid) {
  LiveModulusPair r;
  const std::size_t n = std::min({plus.samples.size(), minus.samples.size(), control.samples.size()});
  r.plan = plan;
  // A run that stopped after its first sample (the sample lost its last contact: the stop rule's "no contacts
  // left") measures nothing: modulus and sigma 0, which the table's significance check leaves out.
  if (n < 2) return r;
  auto strain = [&](const IsotropicSample& x) {
    if (mode == DeformMode::isotropic) return 3.0 * std::log1p(x.strain);
    return x.axis_strain[plan.control_axis];
  };
  // Every sample relative to the control's at the same time (the same steps per sample): the drift subtracted.
  // The +/- modulus from the antisymmetric part sample by sample, (S+ - S-)/2 against (e+ - e-)/2 (the control
  // cancels exactly; a response offset odd in the rate, e.g. a one-step lag of the stress behind the box or a
  // viscous stress, goes into the intercept instead of biasing a pooled fit's slope).
  std::vector<double> xa, ya, xp, yp, xm, ym;
  for (std::size_t k = 0; k < n; ++k) {
    const double S0 = tensile_response(plan, control.samples[k]);
    const double Sp = tensile_response(plan, plus.samples[k]) - S0, Sm = tensile_response(plan, minus.samples[k]) - S0;
    const double ep = strain(plus.samples[k]), em = strain(minus.samples[k]);
    xp.push_back(ep);
    yp.push_back(Sp);
    xm.push_back(em);
    ym.push_back(Sm);
    xa.push_back(0.5 * (ep - em));
    ya.push_back(0.5 * (Sp - Sm));
    if (k + 1 == n) {
      r.response = 0.5 * (Sp - Sm);
      r.asymmetry = 0.5 * (Sp + Sm);
      r.drift = S0 - tensile_response(plan, control.samples.front());
    }
  }
  const double scale = mode == DeformMode::pure_shear ? 0.5 : 1.0;
  if (plan.hold_steps > 0) {
    // Ramp and hold: the plateau, the second half of the held samples (of all three runs: the shortest decides).
    const std::size_t h0 = std::max(plus.hold_from, minus.hold_from);
    if (plus.hold_from == 0 || minus.hold_from == 0 || h0 + 2 > n) return r;  // no plateau of >= 2 samples
    const std::size_t from = std::min(h0 + (n - h0) / 2, n - 2);
    // mean(y) / mean(x) over the plateau, and its standard error from the scatter of y about x mean(y)/mean(x).
    auto plateau = [&](const std::vector<double>& x, const std::vector<double>& y, double& sigma) {
      double sx = 0, sy = 0;
      for (std::size_t k = from; k < n; ++k) {
        sx += x[k];
        sy += y[k];
      }
      const auto m = static_cast<double>(n - from);
      if (sx == 0) {
        sigma = 0;
        return 0.0;
      }
      const double ratio = sy / sx;
      double ss = 0;
      for (std::size_t k = from; k < n; ++k) ss += (y[k] - ratio * x[k]) * (y[k] - ratio * x[k]);
      sigma = std::sqrt(ss / (m - 1.0) / m) / std::abs(sx / m);
      return ratio;
    };
    double sa = 0, sp = 0, sm = 0;
    r.modulus = scale * plateau(xa, ya, sa);
    r.sigma = scale * sa;
    r.plus = scale * plateau(xp, yp, sp);
    r.plus_sigma = scale * sp;
    r.minus = scale * plateau(xm, ym, sm);
  } else {
    const LineFit f = fit_line(xa, ya);
    r.modulus = scale * f.slope;
    r.sigma = scale * f.slope_sigma;
    const LineFit fp = fit_line(xp, yp);
    r.plus = scale * fp.slope;
    r.plus_sigma = scale * fp.slope_sigma;
    r.minus = scale * fit_line(xm, ym).slope;
  }
  r.above_solid = solid > 0 && std::max({r.modulus, r.plus, r.minus}) > solid;
  r.plan = plan;
  r.plus_record = std::move(plus);
  r.minus_record = std::move(minus);
  return r;
}

LiveModulusResult live_moduli(const std::function<std::unique_ptr<nbody::System>()>& fork, double vol,
                              const LiveModulusSetup& ms, double compression_rate, const nbody::ModelConfig& model,
                              double dt_fraction, double phi, double pressure, double coordination) {
  return live_moduli(embedded_fork(fork, vol), ms, compression_rate, model, dt_fraction, phi, pressure, coordination);
}

LiveModulusResult live_moduli(const LiveFork& fork, const LiveModulusSetup& ms, double compression_rate,
                              const nbody::ModelConfig& model, double dt_fraction, double phi, double pressure,
                              double coordination) {
  ms.validate();
  LiveModulusResult r;
  r.run = true;
  r.amplitude = ms.amplitude;
  r.strain_rate = ms.strain_rate > 0 ? ms.strain_rate : compression_rate;
  r.duration = r.amplitude / r.strain_rate;
  auto start = [&](DeformRecord& rec) {
    rec.filling_factor = phi;
    rec.pressure = pressure;
    rec.coordination = coordination;
  };
  ModulusSetup s;
  s.samples = ms.samples;
  s.axis = ms.axis;
  s.model = model;
  s.dt_fraction = dt_fraction;
  // One plan per run; the halved set has the same duration and, by the floor in modulus_plan, the same steps per
  // sample (so the one control serves both).
  auto run = [&](const DeformPlan& plan, const std::string& tag) {
    DeformRecord rec = fork.deform(plan, tag);
    start(rec);
    r.steps += rec.steps;
    return rec;
  };
  const double L0 = fork.edge, dt = fork.dt;
  auto plan = [&](DeformMode mode, double sign, double amp, double rate) {
    return modulus_plan(s, mode, sign, amp, rate, L0, dt);
  };
  // Ramp and hold: the hold the nearest whole number of the ramp's samples (at least 4: a plateau of >= 2), every
  // run alike.
  long hold_steps = 0;
  auto held = [&](DeformPlan p) {
    if (ms.hold_time > 0) {
      if (hold_steps == 0) {
        const double samples = std::max(4.0, std::round(ms.hold_time / (dt * static_cast<double>(p.sample_steps))));
        hold_steps = static_cast<long>(samples) * p.sample_steps;
        r.hold_time = static_cast<double>(hold_steps) * dt;
      }
      p.hold_steps = hold_steps;
      p.validate();
    }
    return p;
  };
  const DeformPlan bp = held(plan(DeformMode::isotropic, 1, r.amplitude, r.strain_rate));
  const DeformPlan sp = held(plan(DeformMode::pure_shear, 1, r.amplitude, r.strain_rate));
  DeformRecord bplus = run(bp, "bulk-plus"), bminus = run(held(plan(DeformMode::isotropic, -1, r.amplitude, r.strain_rate)), "bulk-minus");
  DeformRecord splus = run(sp, "shear-plus"), sminus = run(held(plan(DeformMode::pure_shear, -1, r.amplitude, r.strain_rate)), "shear-minus");
  // The control: the box held for as long as the longest probe, sampled like them.
  DeformPlan cp = bp;
  cp.edge_speed.setZero();
  cp.response_weights = Eigen::Vector3d::Ones();
  cp.max_steps = std::max({bplus.steps, bminus.steps, splus.steps, sminus.steps});
  cp.max_strain = 1.0;
  cp.hold_steps = 0;  // held throughout: it stops on max_steps
  r.control = run(cp, "moduli-control");
  r.bulk = finish_live_modulus(DeformMode::isotropic, bp, std::move(bplus), std::move(bminus), r.control, ms.solid_bulk);
  r.shear = finish_live_modulus(DeformMode::pure_shear, sp, std::move(splus), std::move(sminus), r.control, ms.solid_shear);
  if (ms.convergence) {
    const double a = 0.5 * r.amplitude, v = 0.5 * r.strain_rate;
    // The same duration, so the same steps per sample as the control (set, not left to the rounding).
    auto half = [&](DeformMode mode, double sign) {
      DeformPlan h = plan(mode, sign, a, v);
      h.sample_steps = cp.sample_steps;
      return held(h);
    };
    const DeformPlan bh = half(DeformMode::isotropic, 1), sh = half(DeformMode::pure_shear, 1);
    DeformRecord b1 = run(bh, "bulk-half-plus"), b2 = run(half(DeformMode::isotropic, -1), "bulk-half-minus");
    DeformRecord s1 = run(sh, "shear-half-plus"), s2 = run(half(DeformMode::pure_shear, -1), "shear-half-minus");
    r.bulk_half = finish_live_modulus(DeformMode::isotropic, bh, std::move(b1), std::move(b2), r.control, ms.solid_bulk);
    r.shear_half = finish_live_modulus(DeformMode::pure_shear, sh, std::move(s1), std::move(s2), r.control, ms.solid_shear);
    auto change = [](double half, double full) { return full != 0 ? std::abs(half / full - 1.0) : 1e300; };
    r.bulk_change = change(r.bulk_half.modulus, r.bulk.modulus);
    r.shear_change = change(r.shear_half.modulus, r.shear.modulus);
    r.unloading_change = change(r.bulk_half.plus, r.bulk.plus);
  }
  return r;
}

// ----------------------------------------------------------------------------------- elastic moduli
ModulusSetup::ModulusSetup() { nbody::apply_preset("default", model); }

DeformPlan modulus_plan(const ModulusSetup& s, DeformMode mode, double sign, double amplitude, double rate, double L0,
                        double dt) {
  require_in_range("--amplitude", amplitude, 0.0, 0.05, "", false, true);
  require_in_range("--strain-rate", rate, 0.0, 1e9, "1/s");
  if (s.samples < 2) throw InputError("modulus samples", std::to_string(s.samples), ">= 2");
  if (s.axis < 0 || s.axis > 2) throw InputError("--axis", std::to_string(s.axis), "0, 1 or 2 (x, y, z)");
  DeformPlan p;
  p.model = s.model;
  p.dt_fraction = s.dt_fraction;
  p.max_strain = amplitude;
  p.strain_reason = "probe amplitude reached";
  const double v = sign * rate * L0;
  switch (mode) {
    case DeformMode::isotropic:
      p.edge_speed = Eigen::Vector3d::Constant(v);
      p.control_axis = -1;
      break;
    case DeformMode::uniaxial:
      p.edge_speed[s.axis] = v;
      p.control_axis = s.axis;
      break;
    case DeformMode::pure_shear:
      p.edge_speed[s.axis] = v;
      p.edge_speed[(s.axis + 1) % 3] = -v;
      p.control_axis = s.axis;
      break;
  }
  const double steps = amplitude / (rate * dt);
  p.sample_steps = std::max(1L, static_cast<long>(std::floor(steps / static_cast<double>(s.samples))));
  p.validate();
  return p;
}

ModulusPair finish_modulus_pair(DeformMode mode, const DeformPlan& plan, DeformRecord plus, DeformRecord minus) {
  ModulusPair r;
  const std::size_t n = std::min(plus.samples.size(), minus.samples.size());
  if (n < 2) throw DomainError("modulus probe: fewer than 2 samples in a +/- pair");
  // Both runs' response with the plus plan's weights (the same stress combination), sample by sample (the same
  // steps per sample, so the samples are at the same times).
  std::vector<double> xs, ys;
  auto strain = [&](const IsotropicSample& x) {
    if (mode == DeformMode::isotropic) return 3.0 * std::log1p(x.strain);
    return x.axis_strain[plan.control_axis];
  };
  double first = 0;  // the symmetric part of the first sample: the drift is its change over the probe
  for (std::size_t k = 0; k < n; ++k) {
    const double Sp = tensile_response(plan, plus.samples[k]), Sm = tensile_response(plan, minus.samples[k]);
    xs.push_back(0.5 * (strain(plus.samples[k]) - strain(minus.samples[k])));
    ys.push_back(0.5 * (Sp - Sm));
    if (k == 0) first = 0.5 * (Sp + Sm);
    if (k + 1 == n) {
      r.response = 0.5 * (Sp - Sm);
      r.drift = 0.5 * (Sp + Sm) - first;
    }
  }
  const LineFit f = fit_line(xs, ys);
  const double scale = mode == DeformMode::pure_shear ? 0.5 : 1.0;
  r.modulus = scale * f.slope;
  r.sigma = scale * f.slope_sigma;
  r.plus = std::move(plus);
  r.minus = std::move(minus);
  return r;
}

ModulusResult moduli(Engine& engine, const aggregate::Aggregate& snap, const ModulusSetup& s, const std::string& run) {
  require_periodic_snapshot(snap);
  const double dt = engine_timestep(snap, s.model, s.dt_fraction);
  const double L0 = (snap.box_hi - snap.box_lo).mean();
  ModulusResult r;
  r.amplitude = s.amplitude;
  r.strain_rate = s.strain_rate;
  r.duration = s.amplitude / s.strain_rate;
  auto pair = [&](DeformMode mode, double amp, double rate, const std::string& tag) {
    const DeformPlan pp = modulus_plan(s, mode, +1.0, amp, rate, L0, dt);
    const DeformPlan pm = modulus_plan(s, mode, -1.0, amp, rate, L0, dt);
    DeformRecord a = engine.deform(snap, pp, run + tag + "p");
    DeformRecord b = engine.deform(snap, pm, run + tag + "m");
    r.steps += a.steps + b.steps;
    r.filling_factor = a.filling_factor;
    r.pressure = a.pressure;
    return finish_modulus_pair(mode, pp, std::move(a), std::move(b));
  };
  r.bulk = pair(DeformMode::isotropic, s.amplitude, s.strain_rate, "-bulk");
  r.shear = pair(DeformMode::pure_shear, s.amplitude, s.strain_rate, "-shear");
  if (s.uniaxial) r.uniaxial = pair(DeformMode::uniaxial, s.amplitude, s.strain_rate, "-uniaxial");
  if (s.convergence) {
    r.bulk_half = pair(DeformMode::isotropic, 0.5 * s.amplitude, 0.5 * s.strain_rate, "-bulk-half");
    r.shear_half = pair(DeformMode::pure_shear, 0.5 * s.amplitude, 0.5 * s.strain_rate, "-shear-half");
    auto change = [](double half, double full) { return full != 0 ? std::abs(half / full - 1.0) : 1e300; };
    r.bulk_change = change(r.bulk_half.modulus, r.bulk.modulus);
    r.shear_change = change(r.shear_half.modulus, r.shear.modulus);
    r.converged = r.bulk_change < 0.1 && r.shear_change < 0.1;
  }
  return r;
}

double engine_timestep(const aggregate::Aggregate& agg, const nbody::ModelConfig& model, double dt_fraction,
                       const std::vector<Material>& materials, const std::vector<int>& flat_walls) {
  // One grain per (material, radius) class, far apart: nbody::System's time step covers every class pair.
  aggregate::Aggregate a;
  double rmax = 0;
  for (double r : agg.radius) rmax = std::max(rmax, r);
  a.materials = agg.materials;
  std::vector<std::pair<int, double>> classes;
  for (std::size_t i = 0; i < agg.size(); ++i) {
    const std::pair<int, double> c{agg.material.empty() ? 0 : agg.material[i], agg.radius[i]};
    if (std::find(classes.begin(), classes.end(), c) != classes.end()) continue;
    classes.push_back(c);
    a.position.emplace_back(static_cast<double>(a.position.size()) * 10.0 * rmax, 0, 0);
    a.radius.push_back(c.second);
    a.material.push_back(c.first);
    if (classes.size() > 64) break;  // the engine evaluates only like pairs beyond 64 classes: no exact match anyway
  }
  nbody::EngineOptions opt;
  opt.model = model;
  opt.dt_fraction = dt_fraction;
  std::vector<Material> mats = materials;
  if (mats.empty())
    for (const auto& name : agg.materials) mats.push_back(find_material(name));
  nbody::System sys(a, mats, opt);
  for (int m : flat_walls) {  // far below the grains: a pair type of the rule, no contact
    nbody::Wall w;
    w.point0 = Eigen::Vector3d(0, 0, -100.0 * rmax);
    w.normal = Eigen::Vector3d::UnitZ();
    w.material = m;
    sys.add_wall(w);
  }
  sys.refresh_forces();  // finishes the set-up, which computes the time step
  return sys.dt();
}

}  // namespace dustcake::experiments
