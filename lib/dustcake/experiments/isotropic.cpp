#include "dustcake/experiments/isotropic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dustcake/core/error.hpp"
#include "dustcake/core/tasks.hpp"
#include "dustcake/experiments/common.hpp"
#include "dustcake/experiments/embedded.hpp"
#include "dustcake/nbody/state.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::experiments {

IsotropicSetup::IsotropicSetup() { nbody::apply_preset("default", model); }

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) throw Error("fit_line: needs >= 2 points of (x, y)");
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) throw Error("fit_line: all x equal");
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (n > 2) {
    double ssr = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = y[k] - f.intercept - f.slope * x[k];
      ssr += r * r;
    }
    f.slope_sigma = std::sqrt(ssr / static_cast<double>(n - 2) / sxx);
  }
  return f;
}

namespace {

void validate_probe(const ProbeSetup& p) {
  require_in_range("--probe-speed", p.edge_speed, 0.0, 100.0, "m/s", true);
  require_in_range("--probe-strain", p.max_strain, 0.0, 1.0, "", false, true);
  require_in_range("--modulus-strain", p.modulus_strain, 0.0, p.max_strain, "", false, true);
  require_in_range("--smoothing-strain", p.smoothing_strain, 0.0, p.max_strain, "", true, false);
  if (p.sample_steps < 0) throw InputError("probe sample steps", std::to_string(p.sample_steps), ">= 0 (0 = automatic)");
}

}  // namespace

void IsotropicSetup::validate() const {
  require_in_range("--speed", edge_speed, 0.0, 100.0, "m/s");
  require_in_range("--margin", margin, 0.0, 1e-3, "m", true);
  require_in_range("--max-filling-factor", max_filling_factor, 0.0, 0.74);
  require_in_range("--max-pressure", max_pressure, 0.0, 1e12, "Pa");
  if (sample_steps < 1) throw InputError("sample steps", std::to_string(sample_steps), ">= 1");
  validate_probe(probe);
  strength.validate();
  for (double q : strength.phi)
    if (std::find(probe_phi.begin(), probe_phi.end(), q) == probe_phi.end())
      throw InputError("strength phi", format_number(q), "one of the probe phis (--probe-phi)");
  moduli.validate();
  for (double q : moduli.phi)
    if (std::find(probe_phi.begin(), probe_phi.end(), q) == probe_phi.end())
      throw InputError("moduli phi", format_number(q), "one of the probe phis (--probe-phi)");
}

std::string isotropic_stop(const IsotropicSetup& s, const IsotropicSample& x, double r0) {
  if (x.filling_factor >= s.max_filling_factor) return "filling factor reached --max-filling-factor";
  if (x.pressure >= s.max_pressure) return "pressure reached --max-pressure";
  if (s.max_time > 0 && x.time >= s.max_time * (1.0 - 1e-12)) return "simulated time reached --max-time";  // to round-off
  if (x.edge < 8.0 * r0) return "box edge below 8 monomer radii";
  return "";
}

DeformPlan probe_plan(const ProbeSetup& p, double L0, double dt, long default_sample_steps, double default_speed,
                      const nbody::ModelConfig& model, double dt_fraction) {
  validate_probe(p);
  const double v = p.edge_speed > 0 ? p.edge_speed : default_speed;
  // Steps over the modulus window: the edge grows by v dt per step.
  const double n_mod = p.modulus_strain * L0 / (v * dt);
  long ps = p.sample_steps;
  if (ps <= 0) ps = std::clamp(static_cast<long>(n_mod / 20.0), 1L, std::max(1L, default_sample_steps));
  if (n_mod / static_cast<double>(ps) < 3.0)
    throw InputError("--probe-speed", format_number(v) + " m/s",
                     "at most " + format_number(p.modulus_strain * L0 / (3.0 * static_cast<double>(ps) * dt)) +
                         " m/s (3 samples of " + std::to_string(ps) + " steps over --modulus-strain " +
                         format_number(p.modulus_strain) + " of the edge " + format_number(L0) + " m)");
  DeformPlan plan;
  plan.edge_speed = Eigen::Vector3d::Constant(v);
  plan.sample_steps = ps;
  plan.control_axis = -1;
  plan.max_strain = p.max_strain;
  plan.strain_reason = "linear strain reached --probe-strain";
  plan.model = model;
  plan.dt_fraction = dt_fraction;
  return plan;
}

ProbeResult finish_probe(const ProbeSetup& p, const DeformPlan& plan, const DeformRecord& rec) {
  ProbeResult pr;
  pr.edge_speed = plan.edge_speed.x();
  pr.sample_steps = plan.sample_steps;
  pr.steps = rec.steps;
  pr.stop_reason = rec.stop_reason;
  pr.curve = rec.samples;
  pr.filling_factor = rec.filling_factor;
  pr.pressure = rec.pressure;
  pr.coordination = rec.coordination;
  // K = -dP/d ln V with ln(V/V0) = 3 ln(1 + e) (the box is scaled isotropically); e is the sample's mean strain
  // (3 ln(1 + mean e) and the mean of ln(V/V0) over the sample differ by O(de^2), de the strain of one sample).
  std::vector<double> xs, ys;
  for (const auto& c : pr.curve)
    if (c.strain <= p.modulus_strain) {
      xs.push_back(3.0 * std::log1p(c.strain));
      ys.push_back(c.pressure);
    }
  pr.modulus_samples = static_cast<int>(xs.size());
  if (xs.size() >= 2) {
    const LineFit f = fit_line(xs, ys);
    pr.bulk_modulus = -f.slope;
    pr.bulk_modulus_sigma = f.slope_sigma;
  }
  // T = max of -P over the curve averaged over a strain window w (centred; only where the whole window lies in
  // the curve): removes the vibrations faster than w / (strain rate), notably the ringing when the box reverses
  // from compression to expansion. w = 0: the raw samples.
  const double w = p.smoothing_strain;
  const std::size_t nc = pr.curve.size();
  for (std::size_t k = 0; k < nc; ++k) {
    const double e = pr.curve[k].strain;
    double t = -pr.curve[k].pressure;
    if (w > 0) {
      if (e < 0.5 * w || e > pr.curve.back().strain - 0.5 * w) continue;
      double sum = 0;
      int m = 0;
      for (std::size_t q = 0; q < nc; ++q)
        if (std::abs(pr.curve[q].strain - e) <= 0.5 * w) {
          sum += pr.curve[q].pressure;
          ++m;
        }
      t = -sum / m;
    }
    if (t > pr.tensile_strength) {
      pr.tensile_strength = t;
      pr.tensile_strain = e;
    }
  }
  return pr;
}

void require_periodic_snapshot(const aggregate::Aggregate& snap) {
  if (snap.size() < 2) throw InputError("snapshot", std::to_string(snap.size()) + " grains", ">= 2 grains");
  if (!(snap.periodic[0] && snap.periodic[1] && snap.periodic[2])) {
    std::string p;
    for (int d = 0; d < 3; ++d)
      if (snap.periodic[static_cast<std::size_t>(d)]) p += "xyz"[d];
    throw InputError("snapshot", p.empty() ? "not periodic" : "periodic in " + p + " only",
                     "periodic in x, y and z with its box (a compress --periodic --snapshot file or a periodic lattice)");
  }
}

aggregate::Aggregate periodic_snapshot(const nbody::System& sys, const aggregate::Aggregate& base, double phi,
                                       double pressure) {
  std::vector<int> all(sys.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  aggregate::Aggregate a = snapshot(sys, base, all);
  const auto& b = sys.periodic_box();
  a.box_lo = b.lo;
  a.box_hi = b.hi;
  a.periodic = b.periodic;
  a.set_provenance("snapshot_filling_factor", format_number(phi));
  a.set_provenance("snapshot_pressure_Pa", format_number(pressure));
  return a;
}

// ------------------------------------------------------------------------------------------------ the run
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

IsotropicRun::~IsotropicRun() = default;

IsotropicRun::IsotropicRun(const aggregate::Aggregate& agg, const IsotropicSetup& s) : m_setup(s) {
  s.validate();
  if (agg.size() < 2) throw InputError("aggregate", std::to_string(agg.size()) + " grains", ">= 2 grains");
  std::sort(m_setup.probe_phi.begin(), m_setup.probe_phi.end());
  std::sort(m_setup.snapshot_phi.begin(), m_setup.snapshot_phi.end());
  for (double r : agg.radius) m_r0 += r;
  m_r0 /= static_cast<double>(agg.size());
  m_vol = grain_volume(agg.radius);
  const nbody::PeriodicBox box = isotropic_initial_box(agg, s.margin);
  const double phi0 = m_vol / box.volume();
  m_res.initial_filling_factor = phi0;
  const std::string range = "(" + format_number(phi0) + ", " + format_number(s.max_filling_factor) +
                            ") (above the initial filling factor, below --max-filling-factor)";
  for (double p : m_setup.probe_phi)
    if (!(p > phi0 && p < s.max_filling_factor)) throw InputError("--probe-phi", format_number(p), range);
  for (double p : m_setup.snapshot_phi)
    if (!(p > phi0 && p < s.max_filling_factor)) throw InputError("--snapshot", format_number(p), range);
  m_grains.position = agg.position;
  m_grains.radius = agg.radius;
  m_grains.material = agg.material;
  m_grains.materials = agg.materials;
  m_provenance = agg.provenance;
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  // Built with the aggregate's own periodic directions, so that listed contacts across its boundary are formed
  // with the minimum image; the full periodic box replaces that box at once.
  m_sys = std::make_unique<nbody::System>(agg, opt);
  m_sys->set_periodic_box(box);
  m_sys->refresh_forces();
  m_res.grains = agg.size();
  m_res.dt = m_sys->dt();
}

aggregate::Aggregate IsotropicRun::cake() const {
  aggregate::Aggregate base = m_grains;
  base.provenance = m_provenance;
  const double V = m_sys->periodic_box().volume();
  const double P = m_res.samples.empty() ? 0.0 : m_res.samples.back().pressure;
  return periodic_snapshot(*m_sys, base, m_vol / V, P);
}

ProbeResult fork_probe(const LiveFork& fork, const IsotropicSetup& s, double target_phi, double phi, double pressure,
                       double coordination) {
  // The probe and the forks each run from their own copy of the live state. They are tasks (core/tasks.hpp): in
  // parallel inside the table build's pool, else one after the other in this order.
  const double L = fork.edge;
  const DeformPlan plan = probe_plan(s.probe, L, fork.dt, s.sample_steps, s.edge_speed, s.model, s.dt_fraction);
  ProbeResult pr;
  TaskGroup expansion;
  expansion.run([&] {
    DeformRecord rec = fork.deform(plan, "expansion");
    rec.filling_factor = phi;
    rec.pressure = pressure;
    rec.coordination = coordination;
    pr = finish_probe(s.probe, plan, rec);
  });
  const double rate = s.edge_speed / L;
  LiveStrengthResult strength;
  const auto& sp = s.strength.phi;
  if (std::find(sp.begin(), sp.end(), target_phi) != sp.end()) {
    // Tension, shear, their half-rate runs and the control.
    strength = live_strength(fork, s.strength, rate, s.model, s.dt_fraction, phi, pressure, coordination);
  }
  LiveModulusResult moduli;
  const auto& mp = s.moduli.phi;
  if (std::find(mp.begin(), mp.end(), target_phi) != mp.end()) {
    // The +/- modulus probes, their halved set and their held control.
    moduli = live_moduli(fork, s.moduli, rate, s.model, s.dt_fraction, phi, pressure, coordination);
  }
  expansion.wait();
  // The expansion task assigns pr wholesale: the forks' results go in after it.
  pr.strength = std::move(strength);
  pr.moduli = std::move(moduli);
  return pr;
}

void IsotropicRun::do_probe(double target_phi, double phi, double pressure, double coordination) {
  nbody::EngineOptions opt;
  opt.model = m_setup.model;
  opt.dt_fraction = m_setup.dt_fraction;
  // The probe and the forks run on Systems restored from the live state, saved once (the compression's own System
  // is only read, so the compression continues exactly as without them).
  const nbody::SystemState live = m_sys->save_state();
  LiveFork fork;
  fork.edge = m_sys->periodic_box().length().mean();
  fork.dt = m_sys->dt();
  // Every run (the expansion, strength and moduli forks) on its own copy of the live state (velocities, spins,
  // forces, contact history).
  fork.deform = [&](const DeformPlan& plan, const std::string&) {
    nbody::System sys(m_grains, opt);
    sys.restore_state(live);
    return deform_system(sys, m_vol, plan);
  };
  ProbeResult pr = fork_probe(fork, m_setup, target_phi, phi, pressure, coordination);
  aggregate::Aggregate base = m_grains;
  base.provenance = m_provenance;
  pr.snapshot = periodic_snapshot(*m_sys, base, phi, pressure);
  m_res.probes.push_back(std::move(pr));
  if (on_probe) on_probe(m_res.probes.back());
}

void IsotropicRun::take_sample() {
  IsotropicSample x;
  x.time = m_sys->time();
  x.edge = m_sys->periodic_box().length().mean();
  x.volume = m_sys->periodic_box().volume();
  x.filling_factor = m_vol / x.volume;
  x.pressure = m_sumP / static_cast<double>(m_nP);
  m_sumP = 0;
  m_nP = 0;
  x.coordination = 2.0 * static_cast<double>(grain_contacts(*m_sys)) / static_cast<double>(m_sys->size());
  m_res.samples.push_back(x);
  if (on_sample) on_sample(x);
  while (m_next_snapshot < m_setup.snapshot_phi.size() && x.filling_factor >= m_setup.snapshot_phi[m_next_snapshot]) {
    aggregate::Aggregate base = m_grains;
    base.provenance = m_provenance;
    IsotropicSnapshot snap{x.filling_factor, x.pressure, periodic_snapshot(*m_sys, base, x.filling_factor, x.pressure)};
    m_res.snapshots.push_back(std::move(snap));
    if (on_snapshot) on_snapshot(m_res.snapshots.back());
    ++m_next_snapshot;
  }
  while (m_next_probe < m_setup.probe_phi.size() && x.filling_factor >= m_setup.probe_phi[m_next_probe]) {
    do_probe(m_setup.probe_phi[m_next_probe], x.filling_factor, x.pressure, x.coordination);
    ++m_next_probe;
  }
  m_res.stop_reason = isotropic_stop(m_setup, x, m_r0);
  m_done = !m_res.stop_reason.empty();
}

void IsotropicRun::advance(long max_steps) {
  for (long k = 0; !m_done && (max_steps <= 0 || k < max_steps); ++k) {
    const double L = m_sys->periodic_box().length().mean();
    m_sys->step_scaled(Eigen::Vector3d::Constant((L - m_setup.edge_speed * m_sys->dt()) / L));  // step, then shrink
    ++m_res.steps;
    m_sumP += m_sys->virial_pressure();
    ++m_nP;
    if (m_res.steps % m_setup.sample_steps == 0) take_sample();
  }
}

double IsotropicRun::progress() const {
  if (m_done) return 1.0;
  const double phi = m_vol / m_sys->periodic_box().volume();
  double f = (phi - m_res.initial_filling_factor) / (m_setup.max_filling_factor - m_res.initial_filling_factor);
  if (m_setup.max_time > 0) f = std::max(f, m_sys->time() / m_setup.max_time);
  return std::clamp(f, 0.0, 1.0);
}

// ------------------------------------------------------------------------------------------- checkpoints
namespace {
struct SampleColumn {
  const char* name;
  double IsotropicSample::* d;
};
const std::vector<SampleColumn>& sample_columns() {
  static const std::vector<SampleColumn> c = {
      {"time_s", &IsotropicSample::time},         {"edge_m", &IsotropicSample::edge},
      {"volume_m3", &IsotropicSample::volume},     {"filling_factor", &IsotropicSample::filling_factor},
      {"pressure_Pa", &IsotropicSample::pressure}, {"coordination", &IsotropicSample::coordination},
      {"strain", &IsotropicSample::strain},
  };
  return c;
}

void store_samples(Checkpoint& c, const std::string& prefix, const std::vector<IsotropicSample>& v) {
  for (const auto& col : sample_columns()) {
    std::vector<double> a;
    for (const auto& s : v) a.push_back(s.*(col.d));
    c.set(prefix + col.name, a);
  }
}

std::vector<IsotropicSample> load_samples(const Checkpoint& c, const std::string& prefix) {
  const std::size_t n = c.array(prefix + "time_s").size();
  std::vector<IsotropicSample> v(n);
  for (const auto& col : sample_columns()) {
    const auto& a = c.array(prefix + col.name);
    if (a.size() != n) throw IoError("checkpoint: column " + prefix + col.name + " has the wrong length");
    for (std::size_t k = 0; k < n; ++k) v[k].*(col.d) = a[k];
  }
  return v;
}

/// A periodic aggregate's geometry (positions, box, contacts, pointers) as checkpoint arrays; radii and materials
/// are those of the checkpoint's grains.
void store_aggregate(Checkpoint& c, const std::string& prefix, const aggregate::Aggregate& a) {
  std::vector<double> x, ij, n1, n2;
  for (const auto& p : a.position) x.insert(x.end(), {p.x(), p.y(), p.z()});
  for (const auto& [i, j] : a.contacts) ij.insert(ij.end(), {static_cast<double>(i), static_cast<double>(j)});
  for (const auto& p : a.contact_n1) n1.insert(n1.end(), {p.x(), p.y(), p.z()});
  for (const auto& p : a.contact_n2) n2.insert(n2.end(), {p.x(), p.y(), p.z()});
  c.set(prefix + "x", x);
  c.set(prefix + "contacts", ij);
  c.set(prefix + "n1", n1);
  c.set(prefix + "n2", n2);
  c.set(prefix + "twist", a.contact_twist);
  c.set(prefix + "box", std::vector<double>{a.box_lo.x(), a.box_lo.y(), a.box_lo.z(), a.box_hi.x(), a.box_hi.y(),
                                            a.box_hi.z(), a.periodic[0] ? 1.0 : 0.0, a.periodic[1] ? 1.0 : 0.0,
                                            a.periodic[2] ? 1.0 : 0.0});
}

aggregate::Aggregate load_aggregate(const Checkpoint& c, const std::string& prefix, const aggregate::Aggregate& grains,
                                    const std::vector<std::pair<std::string, std::string>>& provenance, double phi,
                                    double pressure) {
  aggregate::Aggregate a;
  a.radius = grains.radius;
  a.material = grains.material;
  a.materials = grains.materials;
  a.provenance = provenance;
  const auto& x = c.array(prefix + "x");
  const auto& ij = c.array(prefix + "contacts");
  const auto& n1 = c.array(prefix + "n1");
  const auto& n2 = c.array(prefix + "n2");
  const auto& tw = c.array(prefix + "twist");
  const auto& box = c.array(prefix + "box");
  const std::size_t m = ij.size() / 2;
  if (x.size() != 3 * grains.size() || ij.size() != 2 * m || n1.size() != 3 * m || n2.size() != 3 * m ||
      tw.size() != m || box.size() != 9)
    throw IoError("checkpoint: snapshot " + prefix + " of inconsistent length");
  for (std::size_t i = 0; i < grains.size(); ++i) a.position.emplace_back(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  for (std::size_t k = 0; k < m; ++k) {
    a.contacts.emplace_back(static_cast<int>(ij[2 * k]), static_cast<int>(ij[2 * k + 1]));
    a.contact_n1.emplace_back(n1[3 * k], n1[3 * k + 1], n1[3 * k + 2]);
    a.contact_n2.emplace_back(n2[3 * k], n2[3 * k + 1], n2[3 * k + 2]);
  }
  a.contact_twist = tw;
  a.box_lo = Eigen::Vector3d(box[0], box[1], box[2]);
  a.box_hi = Eigen::Vector3d(box[3], box[4], box[5]);
  a.periodic = {box[6] != 0.0, box[7] != 0.0, box[8] != 0.0};
  a.set_provenance("snapshot_filling_factor", format_number(phi));
  a.set_provenance("snapshot_pressure_Pa", format_number(pressure));
  return a;
}
}  // namespace

namespace {

bool has_array(const Checkpoint& c, const std::string& key) {
  return std::any_of(c.arrays.begin(), c.arrays.end(), [&](const auto& a) { return a.first == key; });
}

// The figures of a probe's strength forks (not their records): rate, rate change, then per run (tension, shear,
// tension_half) peak, strain, passed flag, steps, and the control's start, change, peak, signal.
// Then (since the shear's own rate check and control) the shear_half run, the shear rate change and the shear
// control's four figures; checkpoints of earlier versions end before them.
// Then (campaign revision 9) the shear's and the half-rate shear's flow stress (value, reached, end strain, samples)
// and the flow control's four figures.
constexpr std::size_t strength_value_count_v1 = 2 + 3 * 4 + 4, strength_value_count_v2 = strength_value_count_v1 + 4 + 1 + 4,
                      strength_value_count = strength_value_count_v2 + 2 * 4 + 4;

std::vector<double> strength_values(const LiveStrengthResult& r) {
  std::vector<double> v{r.strain_rate, r.rate_change};
  auto run = [&](const StrengthResult& x) {
    v.push_back(x.peak_stress);
    v.push_back(x.peak_strain);
    v.push_back(LiveStrengthResult::passed(x) ? 1.0 : 0.0);
    v.push_back(static_cast<double>(x.record.steps));
  };
  auto control = [&](const StrengthControl& c) {
    for (double y : {c.start, c.change, c.peak, c.signal}) v.push_back(y);
  };
  for (const StrengthResult* x : {&r.tension, &r.shear, &r.tension_half}) run(*x);
  control(r.control);
  run(r.shear_half);
  v.push_back(r.shear_rate_change);
  control(r.shear_control);
  for (const FlowStress* f : {&r.shear_flow, &r.shear_half_flow})
    for (double y : {f->value, f->reached ? 1.0 : 0.0, f->end_strain, static_cast<double>(f->samples)}) v.push_back(y);
  control(r.flow_control);
  return v;
}

LiveStrengthResult strength_from_values(const std::vector<double>& v) {
  if (v.size() != strength_value_count && v.size() != strength_value_count_v2 && v.size() != strength_value_count_v1)
    throw IoError("checkpoint: probe strength values of the wrong length");
  LiveStrengthResult r;
  r.run = true;
  r.strain_rate = v[0];
  r.rate_change = v[1];
  std::size_t k = 2;
  auto run = [&](StrengthResult& x) {
    x.peak_stress = v[k++];
    x.peak_strain = v[k++];
    x.peak_passed = v[k++] != 0;
    x.record.steps = static_cast<long>(v[k++]);
  };
  auto control = [&](StrengthControl& c) {
    c.start = v[k++];
    c.change = v[k++];
    c.peak = v[k++];
    c.signal = v[k++];
  };
  for (StrengthResult* x : {&r.tension, &r.shear, &r.tension_half}) run(*x);
  control(r.control);
  if (v.size() >= strength_value_count_v2) {
    run(r.shear_half);
    r.shear_rate_change = v[k++];
    control(r.shear_control);
  }
  if (v.size() == strength_value_count) {
    for (FlowStress* f : {&r.shear_flow, &r.shear_half_flow}) {
      f->value = v[k++];
      f->reached = v[k++] != 0;
      f->end_strain = v[k++];
      f->samples = static_cast<int>(v[k++]);
    }
    control(r.flow_control);
  }
  return r;
}

// The figures of a probe's modulus forks (not their records): amplitude, rate, duration, steps, the changes, then
// per pair (bulk, shear, bulk_half, shear_half) modulus, sigma, plus, minus, response, asymmetry, drift, above_solid.
constexpr std::size_t moduli_value_count = 7 + 4 * 9;

std::vector<double> moduli_values(const LiveModulusResult& r) {
  std::vector<double> v{r.amplitude, r.strain_rate, r.duration, static_cast<double>(r.steps), r.bulk_change, r.shear_change,
                        r.unloading_change};
  for (const LiveModulusPair* x : {&r.bulk, &r.shear, &r.bulk_half, &r.shear_half})
    for (double y : {x->modulus, x->sigma, x->plus, x->minus, x->response, x->asymmetry, x->drift, x->above_solid ? 1.0 : 0.0,
                     x->plus_sigma})
      v.push_back(y);
  return v;
}

LiveModulusResult moduli_from_values(const std::vector<double>& v) {
  if (v.size() != moduli_value_count) throw IoError("checkpoint: probe moduli values of the wrong length");
  LiveModulusResult r;
  r.run = true;
  r.amplitude = v[0];
  r.strain_rate = v[1];
  r.duration = v[2];
  r.steps = static_cast<long>(v[3]);
  r.bulk_change = v[4];
  r.shear_change = v[5];
  r.unloading_change = v[6];
  std::size_t k = 7;
  for (LiveModulusPair* x : {&r.bulk, &r.shear, &r.bulk_half, &r.shear_half}) {
    x->modulus = v[k++];
    x->sigma = v[k++];
    x->plus = v[k++];
    x->minus = v[k++];
    x->response = v[k++];
    x->asymmetry = v[k++];
    x->drift = v[k++];
    x->above_solid = v[k++] != 0;
    x->plus_sigma = v[k++];
  }
  return r;
}

}  // namespace

Checkpoint IsotropicRun::checkpoint() const {
  Checkpoint c;
  c.kind = "compress-periodic";
  c.grains = m_grains;
  c.system = m_sys->save_state();
  const auto& s = m_setup;
  store_model(c, s.model);
  c.set("edge_speed", s.edge_speed);
  c.set("margin", s.margin);
  c.set("max_filling_factor", s.max_filling_factor);
  c.set("max_pressure", s.max_pressure);
  c.set("max_time", s.max_time);
  c.set("sample_steps", static_cast<double>(s.sample_steps));
  c.set("dt_fraction", s.dt_fraction);
  c.set("probe_phi", s.probe_phi);
  c.set("snapshot_phi", s.snapshot_phi);
  c.set("probe.edge_speed", s.probe.edge_speed);
  c.set("probe.max_strain", s.probe.max_strain);
  c.set("probe.modulus_strain", s.probe.modulus_strain);
  c.set("probe.sample_steps", static_cast<double>(s.probe.sample_steps));
  c.set("probe.smoothing_strain", s.probe.smoothing_strain);
  c.set("strength.phi", s.strength.phi);
  c.set("strength.values", std::vector<double>{s.strength.strain_rate, static_cast<double>(s.strength.axis),
                                               s.strength.max_strain, s.strength.stress_fraction,
                                               s.strength.shear ? 1.0 : 0.0, s.strength.control ? 1.0 : 0.0,
                                               s.strength.rate_check ? 1.0 : 0.0, s.strength.smoothing_strain,
                                               s.strength.min_strain, s.strength.shear_max_strain,
                                               s.strength.flow_lo, s.strength.flow_hi});
  if (!s.moduli.phi.empty()) {  // absent: no modulus forks (and the checkpoints of earlier versions)
    c.set("moduli.phi", s.moduli.phi);
    std::vector<double> mv{s.moduli.amplitude, s.moduli.strain_rate, static_cast<double>(s.moduli.samples),
                           static_cast<double>(s.moduli.axis), s.moduli.convergence ? 1.0 : 0.0,
                           s.moduli.solid_bulk, s.moduli.solid_shear};
    if (s.moduli.hold_time > 0) mv.push_back(s.moduli.hold_time);  // ramp and hold (7 values: no hold)
    c.set("moduli.values", mv);
  }
  c.set("vol", m_vol);
  c.set("r0", m_r0);
  c.set("sumP", m_sumP);
  c.set("nP", static_cast<double>(m_nP));
  c.set("next_probe", static_cast<double>(m_next_probe));
  c.set("next_snapshot", static_cast<double>(m_next_snapshot));
  c.set("done", m_done ? 1.0 : 0.0);
  c.set("steps", static_cast<double>(m_res.steps));
  c.set("dt", m_res.dt);
  c.set("initial_filling_factor", m_res.initial_filling_factor);
  c.set("stop", m_res.stop_reason);
  for (std::size_t k = 0; k < m_provenance.size(); ++k) {
    c.set("provenance.key." + std::to_string(k), m_provenance[k].first);
    c.set("provenance.value." + std::to_string(k), m_provenance[k].second);
  }
  c.set("provenance_count", static_cast<double>(m_provenance.size()));
  store_samples(c, "sample.", m_res.samples);
  for (std::size_t k = 0; k < m_res.probes.size(); ++k) {
    const auto& p = m_res.probes[k];
    const std::string pre = "probe" + std::to_string(k) + ".";
    c.set(pre + "values", std::vector<double>{p.filling_factor, p.pressure, p.bulk_modulus, p.bulk_modulus_sigma,
                                              p.tensile_strength, p.tensile_strain, p.coordination, p.edge_speed,
                                              static_cast<double>(p.sample_steps),
                                              static_cast<double>(p.modulus_samples), static_cast<double>(p.steps)});
    c.set(pre + "stop", p.stop_reason);
    if (p.strength.run) c.set(pre + "strength", strength_values(p.strength));
    if (p.moduli.run) c.set(pre + "moduli", moduli_values(p.moduli));
    store_samples(c, pre + "curve.", p.curve);
    store_aggregate(c, pre + "snapshot.", p.snapshot);
  }
  for (std::size_t k = 0; k < m_res.snapshots.size(); ++k) {
    const auto& sn = m_res.snapshots[k];
    const std::string pre = "snapshot" + std::to_string(k) + ".";
    c.set(pre + "values", std::vector<double>{sn.filling_factor, sn.pressure});
    store_aggregate(c, pre, sn.cake);
  }
  return c;
}

IsotropicRun::IsotropicRun(const Checkpoint& c) {
  if (c.kind != "compress-periodic")
    throw IoError("checkpoint kind '" + c.kind + "' is not a periodic compression run (compress --periodic)");
  auto& s = m_setup;
  s.model = load_model(c);
  s.edge_speed = c.scalar("edge_speed");
  s.margin = c.scalar("margin");
  s.max_filling_factor = c.scalar("max_filling_factor");
  s.max_pressure = c.scalar("max_pressure");
  s.max_time = c.scalar("max_time");
  s.sample_steps = static_cast<long>(c.scalar("sample_steps"));
  s.dt_fraction = c.scalar("dt_fraction");
  s.probe_phi = c.array("probe_phi");
  s.snapshot_phi = c.array("snapshot_phi");
  s.probe.edge_speed = c.scalar("probe.edge_speed");
  s.probe.max_strain = c.scalar("probe.max_strain");
  s.probe.modulus_strain = c.scalar("probe.modulus_strain");
  s.probe.sample_steps = static_cast<long>(c.scalar("probe.sample_steps"));
  s.probe.smoothing_strain = c.scalar("probe.smoothing_strain");
  if (has_array(c, "strength.phi")) {  // checkpoints of earlier versions have no strength forks
    s.strength.phi = c.array("strength.phi");
    const auto& v = c.array("strength.values");
    if (v.size() != 9 && v.size() != 12) throw IoError("checkpoint: strength.values of the wrong length");
    s.strength.strain_rate = v[0];
    s.strength.axis = static_cast<int>(v[1]);
    s.strength.max_strain = v[2];
    s.strength.stress_fraction = v[3];
    s.strength.shear = v[4] != 0;
    s.strength.control = v[5] != 0;
    s.strength.rate_check = v[6] != 0;
    s.strength.smoothing_strain = v[7];
    s.strength.min_strain = v[8];
    // 12 values from campaign revision 9 on (the shear's own strain limit, its flow window); 9: as before (the shear
    // to max_strain, the flow window the default's).
    if (v.size() == 12) {
      s.strength.shear_max_strain = v[9];
      s.strength.flow_lo = v[10];
      s.strength.flow_hi = v[11];
    } else {
      s.strength.shear_max_strain = 0;
    }
  }
  if (has_array(c, "moduli.phi")) {
    s.moduli.phi = c.array("moduli.phi");
    const auto& v = c.array("moduli.values");
    if (v.size() != 7 && v.size() != 8) throw IoError("checkpoint: moduli.values of the wrong length");
    s.moduli.amplitude = v[0];
    s.moduli.strain_rate = v[1];
    s.moduli.samples = static_cast<long>(v[2]);
    s.moduli.axis = static_cast<int>(v[3]);
    s.moduli.convergence = v[4] != 0;
    s.moduli.solid_bulk = v[5];
    s.moduli.solid_shear = v[6];
    s.moduli.hold_time = v.size() == 8 ? v[7] : 0.0;
  }
  s.validate();
  m_grains = c.grains;
  m_vol = c.scalar("vol");
  m_r0 = c.scalar("r0");
  m_sumP = c.scalar("sumP");
  m_nP = static_cast<long>(c.scalar("nP"));
  m_next_probe = static_cast<std::size_t>(c.scalar("next_probe"));
  m_next_snapshot = static_cast<std::size_t>(c.scalar("next_snapshot"));
  m_done = c.scalar("done") != 0.0;
  m_res.steps = static_cast<long>(c.scalar("steps"));
  m_res.dt = c.scalar("dt");
  m_res.initial_filling_factor = c.scalar("initial_filling_factor");
  m_res.stop_reason = c.string("stop");
  m_res.grains = m_grains.size();
  const auto np = static_cast<std::size_t>(c.scalar("provenance_count"));
  for (std::size_t k = 0; k < np; ++k)
    m_provenance.emplace_back(c.string("provenance.key." + std::to_string(k)),
                              c.string("provenance.value." + std::to_string(k)));
  if (m_next_probe > s.probe_phi.size() || m_next_snapshot > s.snapshot_phi.size() || s.sample_steps < 1)
    throw IoError("checkpoint: probe or snapshot counters out of range");
  m_res.samples = load_samples(c, "sample.");
  for (std::size_t k = 0; k < m_next_probe; ++k) {
    const std::string pre = "probe" + std::to_string(k) + ".";
    const auto& v = c.array(pre + "values");
    if (v.size() != 11) throw IoError("checkpoint: " + pre + "values of the wrong length");
    ProbeResult p;
    p.filling_factor = v[0];
    p.pressure = v[1];
    p.bulk_modulus = v[2];
    p.bulk_modulus_sigma = v[3];
    p.tensile_strength = v[4];
    p.tensile_strain = v[5];
    p.coordination = v[6];
    p.edge_speed = v[7];
    p.sample_steps = static_cast<long>(v[8]);
    p.modulus_samples = static_cast<int>(v[9]);
    p.steps = static_cast<long>(v[10]);
    p.stop_reason = c.string(pre + "stop");
    if (has_array(c, pre + "strength")) p.strength = strength_from_values(c.array(pre + "strength"));
    if (has_array(c, pre + "moduli")) p.moduli = moduli_from_values(c.array(pre + "moduli"));
    p.curve = load_samples(c, pre + "curve.");
    p.snapshot = load_aggregate(c, pre + "snapshot.", m_grains, m_provenance, p.filling_factor, p.pressure);
    m_res.probes.push_back(std::move(p));
  }
  for (std::size_t k = 0; k < m_next_snapshot; ++k) {
    const std::string pre = "snapshot" + std::to_string(k) + ".";
    const auto& v = c.array(pre + "values");
    if (v.size() != 2) throw IoError("checkpoint: " + pre + "values of the wrong length");
    m_res.snapshots.push_back({v[0], v[1], load_aggregate(c, pre, m_grains, m_provenance, v[0], v[1])});
  }
  nbody::EngineOptions opt;
  opt.model = s.model;
  opt.dt_fraction = s.dt_fraction;
  m_sys = std::make_unique<nbody::System>(m_grains, opt);
  m_sys->restore_state(c.system);
}

// ---------------------------------------------------------------------------------------------- drivers
void run(IsotropicRun& r, const RunControl& rc) {
  Progress bar("compress --periodic", rc.progress);
  CheckpointTimer timer(rc.checkpoint_steps, rc.checkpoint_seconds);
  timer.reset(r.result().steps);
  const long chunk = std::max(1L, r.setup().sample_steps);
  long done_here = 0;
  while (!r.done()) {
    long n = chunk;
    if (rc.stop_after_steps > 0) n = std::min(n, rc.stop_after_steps - done_here);
    if (n <= 0) break;
    r.advance(n);
    done_here += n;
    if (!rc.checkpoint_path.empty() && timer.due(r.result().steps)) {
      write_checkpoint(rc.checkpoint_path, r.checkpoint());
      timer.reset(r.result().steps);
    }
    if (!r.result().samples.empty()) {
      const auto& x = r.result().samples.back();
      std::ostringstream os;
      os.precision(3);
      os << "P = " << x.pressure << " Pa  phi = " << x.filling_factor;
      bar.update(r.progress(), os.str());
    }
  }
  bar.finish();
  if (!rc.checkpoint_path.empty() && !r.done()) write_checkpoint(rc.checkpoint_path, r.checkpoint());
}

bool is_periodic_checkpoint(const Checkpoint& c) { return c.kind == "compress-periodic"; }

IsotropicResult run_isotropic(const aggregate::Aggregate& agg, const IsotropicSetup& s, bool progress,
                              const IsotropicObserver& observer) {
  IsotropicRun r(agg, s);
  r.on_sample = observer;
  RunControl rc;
  rc.progress = progress;
  run(r, rc);
  return r.result();
}

ProbeResult run_probe(const aggregate::Aggregate& snap, const ProbeSetup& p, const IsotropicSetup& s) {
  EmbeddedEngine engine;
  return probe(engine, snap, p, s, "");
}

ProbeResult probe(Engine& engine, const aggregate::Aggregate& snap, const ProbeSetup& p, const IsotropicSetup& s,
                  const std::string& run) {
  return probe(engine, snap, p, s, DeformHooks{}, run);
}

ProbeResult probe(Engine& engine, const aggregate::Aggregate& snap, const ProbeSetup& p, const IsotropicSetup& s,
                  const DeformHooks& hooks, const std::string& run) {
  validate_probe(p);
  require_in_range("--speed", s.edge_speed, 0.0, 100.0, "m/s");
  if (s.sample_steps < 1) throw InputError("sample steps", std::to_string(s.sample_steps), ">= 1");
  require_periodic_snapshot(snap);
  const double dt = engine_timestep(snap, s.model, s.dt_fraction);
  const DeformPlan plan =
      probe_plan(p, (snap.box_hi - snap.box_lo).mean(), dt, s.sample_steps, s.edge_speed, s.model, s.dt_fraction);
  ProbeResult pr = finish_probe(p, plan, engine.deform(snap, plan, hooks, run));
  pr.snapshot = snap;
  return pr;
}

}  // namespace dustcake::experiments
