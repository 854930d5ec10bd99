#include "dustcake/nbody/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/nbody/omp.hpp"

namespace dustcake::nbody {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this many grains/contacts a loop runs serially: thread start-up would cost more than the work.
constexpr long kParallelMin = 4096;
}

Eigen::Vector3d rotate(const Eigen::Vector3d& v, const Eigen::Vector3d& theta) {
  const double ang = theta.norm();
  if (!(ang > 0.0)) return v;
  const Eigen::Vector3d k = theta / ang;
  const double c = std::cos(ang), s = std::sin(ang);
  return v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c));
}

// ------------------------------------------------------------------------------------------- set-up
System::System(const aggregate::Aggregate& agg, std::vector<Material> materials, const EngineOptions& opt)
    : m_opt(opt), m_model(opt.model), m_materials(std::move(materials)) {
  init_from(agg);
}

namespace {
std::vector<Material> resolve(const aggregate::Aggregate& agg) {
  std::vector<Material> v;
  for (const auto& name : agg.materials) v.push_back(find_material(name));
  return v;
}
}  // namespace

System::System(const aggregate::Aggregate& agg, const EngineOptions& opt)
    : m_opt(opt), m_model(opt.model), m_materials(resolve(agg)) {
  init_from(agg);
}

void System::init_from(const aggregate::Aggregate& agg) {
  const std::size_t n = agg.size();
  if (agg.radius.size() != n || agg.material.size() != n)
    throw InputError("aggregate", std::to_string(n) + " positions", "as many radii and material indices");
  for (auto& m : m_materials) m.validate();
  m_x = agg.position;
  if (agg.any_periodic()) {  // periodic aggregate: the engine uses its box (periodic.hpp)
    m_box.lo = agg.box_lo;
    m_box.hi = agg.box_hi;
    m_box.periodic = agg.periodic;
    for (auto& x : m_x) x = m_box.wrap(x);
  }
  m_r = agg.radius;
  m_mat = agg.material;
  m_v.assign(n, Eigen::Vector3d::Zero());
  m_w = m_F = m_T = m_Fext = m_v_sync = m_v;
  m_m.resize(n);
  m_I.resize(n);
  m_invm.resize(n);
  m_invI.resize(n);
  m_species.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (m_mat[i] < 0 || m_mat[i] >= static_cast<int>(m_materials.size()))
      throw InputError("aggregate material index of grain " + std::to_string(i), std::to_string(m_mat[i]),
                       "0 .. " + std::to_string(static_cast<int>(m_materials.size()) - 1));
    require_in_range("radius of grain " + std::to_string(i), m_r[i], 0.0, 1e-2, "m");
    m_m[i] = contact::sphere_mass(m_r[i], m_materials[m_mat[i]].density);
    m_I[i] = 0.4 * m_m[i] * m_r[i] * m_r[i];
    m_invm[i] = 1.0 / m_m[i];
    m_invI[i] = 1.0 / m_I[i];
    m_species[i] = species_of(m_mat[i], m_r[i]);
  }
  for (const auto& [i, j] : agg.contacts) {
    if (i < 0 || j < 0 || i >= static_cast<int>(n) || j >= static_cast<int>(n) || i == j)
      throw InputError("aggregate contact", std::to_string(i) + "-" + std::to_string(j), "two distinct grain indices");
    form_contact(std::min(i, j), std::max(i, j), -1, true);
  }
  std::sort(m_contacts.begin(), m_contacts.end(),
            [](const Contact& a, const Contact& b) { return std::tie(a.i, a.j) < std::tie(b.i, b.j); });
}

int System::species_of(int material, double radius) {
  for (std::size_t s = 0; s < m_species_def.size(); ++s)
    if (m_species_def[s].first == material && m_species_def[s].second == radius) return static_cast<int>(s);
  m_species_def.emplace_back(material, radius);
  return static_cast<int>(m_species_def.size()) - 1;
}

int System::add_material(const Material& m) {
  m.validate();
  m_materials.push_back(m);
  return static_cast<int>(m_materials.size()) - 1;
}

int System::add_wall(const Wall& w) {
  if (w.material < 0 || w.material >= static_cast<int>(m_materials.size()))
    throw InputError("wall material index", std::to_string(w.material), "an index into the materials");
  const double nn = w.normal.norm();
  if (!(nn > 0.0) || !std::isfinite(nn)) throw InputError("wall normal", "(zero or non-finite)", "a non-zero vector");
  Wall ww = w;
  ww.normal /= nn;
  m_walls.push_back(ww);
  m_wall_in_contact.emplace_back(size(), 0);
  m_ready = false;
  return static_cast<int>(m_walls.size()) - 1;
}

void System::set_prescribed(int i, const Eigen::Vector3d& v) {
  m_invm[i] = 0.0;
  m_invI[i] = 0.0;
  m_v[i] = v;
  m_w[i].setZero();
}

void System::set_position(int i, const Eigen::Vector3d& x) {
  m_x[i] = x;
  m_ready = false;
}

void System::set_external_force(int i, const Eigen::Vector3d& f) {
  m_Fext[i] = f;
  if (f.squaredNorm() > 0.0) m_has_ext = true;
}

int System::pair_type(int i, int j) {
  int si = m_species[i], sj = m_species[j];
  if (si > sj) std::swap(si, sj);
  auto it = m_pair_type.find({si, sj});
  if (it != m_pair_type.end()) return it->second;
  const auto& [mi, ri] = m_species_def[si];
  const auto& [mj, rj] = m_species_def[sj];
  const int pt = m_model.add_pair_type(
      contact::pair_properties(m_materials[mi], ri, m_materials[mj], rj, m_opt.model.pair_options));
  m_pair_type[{si, sj}] = pt;
  return pt;
}

int System::wall_pair_type(int i, int w) {
  const int s = m_species[i], wm = m_walls[w].material;
  auto it = m_wall_pair_type.find({s, wm});
  if (it != m_wall_pair_type.end()) return it->second;
  const auto& [mi, ri] = m_species_def[s];
  const int pt = m_model.add_pair_type(contact::pair_properties(m_materials[mi], ri, m_materials[wm], kInf,
                                                                m_opt.model.pair_options));
  m_wall_pair_type[{s, wm}] = pt;
  return pt;
}

void System::compute_time_step() {
  // Shortest contact period over the pair types that can occur: normal T = 2 pi sqrt(mu/k_n), and, with a
  // sliding spring, the tangential period 2 pi sqrt(m_s/k_s) with m_s = mu/3.5 (the contact point of a solid
  // sphere moves with effective mass m/(1 + m r^2/I) = m/3.5 per grain).
  const int S = static_cast<int>(m_species_def.size());
  std::vector<int> pts;
  // A representative grain per species.
  std::vector<int> rep(S, -1);
  for (int i = 0; i < static_cast<int>(size()); ++i)
    if (rep[m_species[i]] < 0) rep[m_species[i]] = i;
  for (int a = 0; a < S; ++a)
    for (int b = a; b < S; ++b)
      if (S <= 64 || a == b) pts.push_back(pair_type(rep[a], rep[b]));
  for (int w = 0; w < static_cast<int>(m_walls.size()); ++w)
    for (int a = 0; a < S; ++a) pts.push_back(wall_pair_type(rep[a], w));
  double T = kInf;
  for (int pt : pts) {
    const auto& p = m_model.pair(pt);
    T = std::min(T, contact::vibration_period(p.mu, m_model.normal().stiffness(pt)));
    const double ks = m_model.sliding().stiffness(pt);
    if (m_model.sliding().active() && ks > 0.0) T = std::min(T, contact::vibration_period(p.mu / 3.5, ks));
  }
  if (!std::isfinite(T)) T = 1.0;  // a single grain: nothing to resolve
  m_T_min = T;
  if (m_opt.dt > 0.0) {
    if (m_opt.dt > kDtMaxFraction * T)
      throw InputError("time step", format_number(m_opt.dt) + " s",
                       "<= " + format_number(kDtMaxFraction * T) + " s (T_min/3; T_min = " + format_number(T) +
                           " s is the shortest contact period; default T_min/50)");
    if (m_opt.dt > kDtWarnFraction * T)
      m_warnings.push_back("time step " + format_number(m_opt.dt) + " s is larger than T_min/10 = " +
                           format_number(kDtWarnFraction * T) + " s: energies and verdicts lose accuracy");
    m_dt = m_opt.dt;
  } else {
    require_in_range("dt fraction of the contact period", m_opt.dt_fraction, 0.0, kDtMaxFraction, "", false, true);
    if (m_opt.dt_fraction > kDtWarnFraction)
      m_warnings.push_back("time step " + format_number(m_opt.dt_fraction) + " T_min is larger than T_min/10: " +
                           "energies and verdicts lose accuracy");
    m_dt = m_opt.dt_fraction * T;
  }
}

void System::finalize_setup() {
  if (m_opt.skin > 0.0) {
    m_skin = m_opt.skin;
  } else {
    double rmin = kInf;
    for (double r : m_r) rmin = std::min(rmin, r);
    m_skin = std::isfinite(rmin) ? 0.2 * rmin : 1e-9;
  }
  for (auto& f : m_wall_in_contact) f.resize(size(), 0);
  compute_time_step();
  rebuild_neighbors();
  // Pairs that already touch at set-up (and are not listed contacts) become contacts without an event: the
  // initial state is taken as given (no snap-in, no asperity).
  const NormalModel& nm = m_model.normal();
  for (std::size_t k = 0; k < m_cand.size(); ++k) {
    if (m_cand_in_contact[k]) continue;
    const auto [i, j] = m_cand[k];
    if (m_r[i] + m_r[j] - separation(i, j).norm() >= nm.onset_overlap(pair_type(i, j))) {
      form_contact(i, j, static_cast<int>(k), true);
      m_cand_in_contact[k] = 1;
    }
  }
  for (int w = 0; w < static_cast<int>(m_walls.size()); ++w)
    for (int i = 0; i < static_cast<int>(size()); ++i) {
      if (m_wall_in_contact[w][i]) continue;
      const double delta = m_r[i] - (m_x[i] - m_walls[w].point(m_t)).dot(m_walls[w].normal);
      if (delta >= nm.onset_overlap(wall_pair_type(i, w))) {
        form_contact(i, -1 - w, -1, true);
        m_wall_in_contact[w][i] = 1;
      }
    }
  m_ready = true;
  compute_forces();
  reduce_forces(0.0);
}

void System::refresh_forces() {
  if (!m_ready) {
    finalize_setup();
    return;
  }
  compute_forces();
  reduce_forces(0.0);
}

void System::rebuild_neighbors() {
  m_cand = m_box.any() ? find_pairs_periodic(m_x, m_r, m_skin, m_box) : find_pairs(m_x, m_r, m_skin);
  m_cand_in_contact.assign(m_cand.size(), 0);
  for (auto& c : m_contacts) {
    if (c.wall()) continue;
    auto it = std::lower_bound(m_cand.begin(), m_cand.end(), std::make_pair(c.i, c.j));
    if (it == m_cand.end() || *it != std::make_pair(c.i, c.j))
      throw Error("neighbour list: contact " + std::to_string(c.i) + "-" + std::to_string(c.j) +
                  " is not a candidate pair (skin too small?)");
    c.cand = static_cast<int>(it - m_cand.begin());
    m_cand_in_contact[c.cand] = 1;
  }
  m_x_build = m_x;
  ++m_rebuilds;
}

// ------------------------------------------------------------------------------------------- helpers
ContactGeometry System::geometry(const Contact& c) const {
  ContactGeometry g;
  g.r1 = m_r[c.i];
  g.x1 = m_x[c.i];
  g.w1 = m_w[c.i];
  g.v1 = m_v[c.i];
  if (c.wall()) {
    const Wall& W = m_walls[c.wall_index()];
    g.flat = true;
    g.r2 = kInf;
    g.n = -W.normal;
    g.wall_point = W.point(m_t);
    g.d = (m_x[c.i] - g.wall_point).dot(W.normal);
    g.w2.setZero();
    g.v2 = W.velocity;
  } else {
    const Eigen::Vector3d dx = separation(c.i, c.j);
    g.d = dx.norm();
    g.n = dx / g.d;
    g.r2 = m_r[c.j];
    g.w2 = m_w[c.j];
    g.v2 = m_v[c.j];
    g.wall_point.setZero();
  }
  return g;
}

double System::overlap_of(const Contact& c, Eigen::Vector3d* n) const {
  if (c.wall()) {
    const Wall& W = m_walls[c.wall_index()];
    if (n) *n = -W.normal;
    return m_r[c.i] - (m_x[c.i] - W.point(m_t)).dot(W.normal);
  }
  const Eigen::Vector3d dx = separation(c.i, c.j);
  const double d = dx.norm();
  if (n) *n = dx / d;
  return m_r[c.i] + m_r[c.j] - d;
}

Eigen::Vector3d System::partner_velocity(const Contact& c) const {
  return c.wall() ? m_walls[c.wall_index()].velocity : m_v[c.j];
}

double System::inv_mass_partner(const Contact& c) const { return c.wall() ? 0.0 : m_invm[c.j]; }

void System::normal_eval(int pt, double delta, double& a, double& Fn) const {
  const NormalModel& nm = m_model.normal();
  const double rupt = nm.rupture_overlap(pt);
  // Beyond the rupture point the contact only survives inside a step whose pair energy cannot reach it
  // (event resolution): continue F linearly (constant F(rupture)), so dU/d delta = F stays exact.
  nm.evaluate(pt, std::max(delta, rupt), a, Fn);
}

double System::normal_energy(int pt, double delta) const {
  const NormalModel& nm = m_model.normal();
  const double rupt = nm.rupture_overlap(pt);
  if (delta >= rupt) return nm.energy(pt, delta);
  double a, Fr;
  nm.evaluate(pt, rupt, a, Fr);
  return nm.energy(pt, rupt) + Fr * (delta - rupt);
}

void System::form_contact(int i, int j, int cand, bool initial) {
  Contact c;
  c.i = i;
  c.j = j;
  c.cand = cand;
  c.pt = j >= 0 ? pair_type(i, j) : wall_pair_type(i, -1 - j);
  Eigen::Vector3d n;
  c.delta = overlap_of(c, &n);
  c.n = n;
  c.s.n1 = n;
  c.s.n2 = -n;
  if (c.wall()) c.s.anchor = m_x[i] + m_r[i] * n - m_walls[c.wall_index()].point(m_t);
  m_model.init_contact(c.s);
  c.asperity_taken = initial || !m_model.asperity().active();
  m_contacts.push_back(c);
  m_adj_valid = false;
}

// ------------------------------------------------------------------------------------------- stepping
void System::step() {
  if (!m_ready) finalize_setup();
  const double dt = m_dt, h = 0.5 * dt;
  const long n = static_cast<long>(size());
  m_v_sync = m_v;
DUSTCAKE_OMP(omp parallel for schedule(static) if (n > kParallelMin))
  for (long i = 0; i < n; ++i) {
    if (m_invm[i] > 0.0) {
      m_v[i] += h * m_invm[i] * m_F[i];
      m_w[i] += h * m_invI[i] * m_T[i];
    }
    m_x[i] += dt * m_v[i];
    if (m_box.any()) m_x[i] = m_box.wrap(m_x[i]);
  }
  if (m_has_ext) {  // exact work of the (constant) external forces over the drift; serial, so deterministic
    for (long i = 0; i < n; ++i)
      if (m_invm[i] > 0.0) m_ext_work += m_Fext[i].dot(dt * m_v[i]);
  }
  m_t += dt;
  // Contact pointers are attached to the grains: rotate them with the drift angular velocities; integrate
  // the twisting angle (sub-model history) over the same interval.
  const long nc = static_cast<long>(m_contacts.size());
DUSTCAKE_OMP(omp parallel for schedule(static) if (nc > kParallelMin))
  for (long k = 0; k < nc; ++k) {
    Contact& c = m_contacts[k];
    c.s.n1 = rotate(c.s.n1, dt * m_w[c.i]).normalized();
    if (!c.wall()) c.s.n2 = rotate(c.s.n2, dt * m_w[c.j]).normalized();
    const ContactGeometry g = geometry(c);
    m_model.rolling().advance(g, c.s, dt);
    m_model.sliding().advance(g, c.s, dt);
    m_model.twisting().advance(g, c.s, dt);
  }
  // Neighbour list: rebuild when any grain moved more than half the skin since the last build.
  double max_d2 = 0.0;
DUSTCAKE_OMP(omp parallel for schedule(static) reduction(max : max_d2) if (n > kParallelMin))
  for (long i = 0; i < n; ++i) max_d2 = std::max(max_d2, m_box.min_image(m_x[i] - m_x_build[i]).squaredNorm());
  if (max_d2 > 0.25 * m_skin * m_skin) rebuild_neighbors();
  detect_events();
  compute_forces();
  reduce_forces(dt);
DUSTCAKE_OMP(omp parallel for schedule(static) if (n > kParallelMin))
  for (long i = 0; i < n; ++i) {
    if (m_invm[i] > 0.0) {
      m_v[i] += h * m_invm[i] * m_F[i];
      m_w[i] += h * m_invI[i] * m_T[i];
    }
  }
  apply_event_corrections();
  for (auto& W : m_walls)
    if (W.record) W.history.emplace_back(m_t, W.force);
}

void System::detect_events() {
  m_pending.clear();
  const NormalModel& nm = m_model.normal();
  // 1. Ruptures. The pair's normal energy at the start of the step, E = 1/2 mu u^2 + U(delta_old), decides
  // whether the exact trajectory reaches delta = -delta_c inside the step; if so the contact breaks and the
  // pair leaves with exactly E - U(-delta_c) (applied in apply_event_corrections).
  bool removed = false;
  const long nc = static_cast<long>(m_contacts.size());
  m_scratch.resize(std::max<std::size_t>(m_contacts.size(), m_cand.size()));
DUSTCAKE_OMP(omp parallel for schedule(static) if (nc > kParallelMin))
  for (long k = 0; k < nc; ++k) m_scratch[k] = overlap_of(m_contacts[k]) - nm.rupture_overlap(m_contacts[k].pt);
  for (long k = 0; k < nc; ++k) {
    if (!(m_scratch[k] < 0.0)) continue;
    Contact& c = m_contacts[k];
    Eigen::Vector3d n;
    overlap_of(c, &n);
    const double rupt = nm.rupture_overlap(c.pt);
    const double invsum = m_invm[c.i] + inv_mass_partner(c);
    const Eigen::Vector3d vj = c.wall() ? m_walls[c.wall_index()].velocity : m_v_sync[c.j];
    const double u = (vj - m_v_sync[c.i]).dot(n);
    const double mu = invsum > 0.0 ? 1.0 / invsum : kInf;
    const double E = (invsum > 0.0 ? 0.5 * mu * u * u : 0.0) + normal_energy(c.pt, c.delta);
    const double U_r = nm.energy(c.pt, rupt);
    // Turns round before rupture: stays on the continued branch. Safety net: a contact pulled far beyond
    // rupture by other forces breaks anyway (the energy mismatch goes to the event channel), which also keeps
    // every live contact inside the neighbour-list skin.
    if (invsum > 0.0 && E < U_r && m_scratch[k] > -0.25 * m_skin) continue;
    // Break. The JKR energy at rupture is dissipated. The tangential springs are released at the start of the
    // step: their energies at the last evaluation are dissipated and the half kick their forces gave at the
    // start of this step is taken back, so that no spring energy appears or vanishes unbooked.
    m_diss.breaking += U_r;
    m_diss.rolling += c.u_roll;
    m_diss.sliding += c.u_slide;
    m_diss.twisting += c.u_twist;
    if (m_opt.resolve_events) {
      const double h = 0.5 * m_dt;
      m_v[c.i] -= h * m_invm[c.i] * c.Ft;
      m_w[c.i] -= h * m_invI[c.i] * c.M1;
      if (!c.wall()) {
        m_v[c.j] += h * m_invm[c.j] * c.Ft;
        m_w[c.j] -= h * m_invI[c.j] * c.M2;
      }
    }
    if (invsum > 0.0) m_pending.push_back(Event{false, -1, c.i, c.j, n, u, E - U_r, c.fn_el, mu});
    if (c.wall())
      m_wall_in_contact[c.wall_index()][c.i] = 0;
    else if (c.cand >= 0)
      m_cand_in_contact[c.cand] = 0;
    c.pt = -2;  // marks removal
    removed = true;
    ++m_events.ruptures;
  }
  if (removed) {
    m_contacts.erase(std::remove_if(m_contacts.begin(), m_contacts.end(), [](const Contact& c) { return c.pt == -2; }),
                     m_contacts.end());
    m_adj_valid = false;
  }
  // 2. Formations (delta >= onset overlap, i.e. touching for JKR).
  auto onset_event = [&](Contact& c, int index) {
    const double invsum = m_invm[c.i] + inv_mass_partner(c);
    const double U_touch = nm.energy(c.pt, nm.onset_overlap(c.pt));
    m_diss.onset -= U_touch;  // snap-in: U jumps from 0 (apart) to U(touch) < 0
    ++m_events.onsets;
    if (!(invsum > 0.0)) return;
    const double mu = 1.0 / invsum;
    const Eigen::Vector3d vj = c.wall() ? m_walls[c.wall_index()].velocity : m_v_sync[c.j];
    const double u = (vj - m_v_sync[c.i]).dot(c.n);
    const double E_kin = 0.5 * mu * u * u;
    double E_asp = 0.0;
    if (m_model.asperity().active() && u < 0.0) {
      // PD08: E_asp comes out of the relative (normal) kinetic energy at first contact, at most all of it.
      E_asp = std::min(m_model.asperity().energy(c.pt, E_kin), E_kin);
      m_diss.asperity += E_asp;
      c.asperity_taken = true;
    }
    // The pair must have exactly the energy it had at the threshold: E_kin - E_asp + U(touch) = K + U(delta).
    m_pending.push_back(
        Event{true, index, c.i, c.j, c.n, u, E_kin - E_asp + U_touch - normal_energy(c.pt, c.delta), 0.0, mu});
  };
  const long ncand = static_cast<long>(m_cand.size());
  m_scratch.resize(std::max<std::size_t>(m_scratch.size(), m_cand.size()));
DUSTCAKE_OMP(omp parallel for schedule(static) if (ncand > kParallelMin))
  for (long k = 0; k < ncand; ++k) {
    const auto [i, j] = m_cand[k];
    m_scratch[k] = m_cand_in_contact[k] ? -kInf : m_r[i] + m_r[j] - separation(i, j).norm();
  }
  for (long k = 0; k < ncand; ++k) {
    const double delta = m_scratch[k];
    if (delta < -m_skin) continue;
    const auto [i, j] = m_cand[k];
    const int pt = pair_type(i, j);
    if (delta < nm.onset_overlap(pt)) continue;
    form_contact(i, j, static_cast<int>(k), false);
    m_cand_in_contact[k] = 1;
    m_adj_valid = false;
    onset_event(m_contacts.back(), static_cast<int>(m_contacts.size()) - 1);
  }
  for (int w = 0; w < static_cast<int>(m_walls.size()); ++w) {
    const Wall& W = m_walls[w];
    const Eigen::Vector3d p = W.point(m_t);
    for (int i = 0; i < static_cast<int>(size()); ++i) {
      if (m_wall_in_contact[w][i]) continue;
      const double delta = m_r[i] - (m_x[i] - p).dot(W.normal);
      if (delta < -m_skin) continue;
      const int pt = wall_pair_type(i, w);
      if (delta < nm.onset_overlap(pt)) continue;
      form_contact(i, -1 - w, -1, false);
      m_wall_in_contact[w][i] = 1;
      m_adj_valid = false;
      onset_event(m_contacts.back(), static_cast<int>(m_contacts.size()) - 1);
    }
  }
}

void System::compute_forces() {
  const long nc = static_cast<long>(m_contacts.size());
  const DampingModel& damp = m_model.damping();
  const TangentialModel& roll = m_model.rolling();
  const TangentialModel& slide = m_model.sliding();
  const TangentialModel& twist = m_model.twisting();
DUSTCAKE_OMP(omp parallel for schedule(static) if (nc > kParallelMin))
  for (long k = 0; k < nc; ++k) {
    Contact& c = m_contacts[k];
    ContactGeometry g = geometry(c);
    c.n = g.n;
    c.delta = g.flat ? g.r1 - g.d : g.r1 + g.r2 - g.d;
    normal_eval(c.pt, c.delta, c.a, c.fn_el);
    g.fn = c.fn_el;
    const double ddelta_dt = -(partner_velocity(c) - m_v[c.i]).dot(g.n);
    c.fn_damp = damp.force(c.pt, ddelta_dt, c.a);
    c.p_damp = c.fn_damp * ddelta_dt;
    // Inelastic pointer updates first, so the springs act at (at most) the critical displacement.
    // A pointer update of one spring can change the energy of another one that shares the pointers (rolling
    // and sliding, for unequal radii); that change is booked to the channel of the update, so the sum closes.
    {
      const ContactState before = c.s;
      c.d_roll = roll.plastic_update(c.pt, g, c.s);
      if (c.d_roll != 0.0) c.d_roll -= slide.energy(c.pt, g, c.s) - slide.energy(c.pt, g, before);
    }
    {
      const ContactState before = c.s;
      c.d_slide = slide.plastic_update(c.pt, g, c.s);
      if (c.d_slide != 0.0) c.d_slide -= roll.energy(c.pt, g, c.s) - roll.energy(c.pt, g, before);
    }
    c.d_twist = twist.plastic_update(c.pt, g, c.s);
    TangentialResult t;
    roll.compute(c.pt, g, c.s, t);
    slide.compute(c.pt, g, c.s, t);
    twist.compute(c.pt, g, c.s, t);
    c.F1 = -(c.fn_el + c.fn_damp) * g.n + t.F1;
    c.Ft = t.F1;
    c.M1 = t.M1;
    c.M2 = t.M2;
    c.u_roll = roll.active() ? roll.energy(c.pt, g, c.s) : 0.0;
    c.u_slide = slide.active() ? slide.energy(c.pt, g, c.s) : 0.0;
    c.u_twist = twist.active() ? twist.energy(c.pt, g, c.s) : 0.0;
  }
}

void System::build_adjacency() {
  const int n = static_cast<int>(size());
  m_adj_start.assign(n + 1, 0);
  for (const auto& c : m_contacts) {
    ++m_adj_start[c.i + 1];
    if (!c.wall()) ++m_adj_start[c.j + 1];
  }
  for (int i = 0; i < n; ++i) m_adj_start[i + 1] += m_adj_start[i];
  m_adj.resize(m_adj_start[n]);
  std::vector<int> fill(m_adj_start.begin(), m_adj_start.end() - 1);
  for (int k = 0; k < static_cast<int>(m_contacts.size()); ++k) {  // contact order within each grain's list
    const auto& c = m_contacts[k];
    m_adj[fill[c.i]++] = 2 * k;
    if (!c.wall()) m_adj[fill[c.j]++] = 2 * k + 1;
  }
  m_adj_valid = true;
}

void System::reduce_forces(double dt_weight) {
  if (!m_adj_valid) build_adjacency();
  const long n = static_cast<long>(size());
  // Per grain, in contact order: the same sums as a serial loop over the contacts, bitwise, for any number
  // of threads.
DUSTCAKE_OMP(omp parallel for schedule(static) if (n > kParallelMin))
  for (long i = 0; i < n; ++i) {
    Eigen::Vector3d F = m_Fext[i], T = Eigen::Vector3d::Zero();
    for (int a = m_adj_start[i]; a < m_adj_start[i + 1]; ++a) {
      const Contact& c = m_contacts[m_adj[a] >> 1];
      if ((m_adj[a] & 1) == 0) {
        F += c.F1;
        T += c.M1;
      } else {
        F -= c.F1;
        T += c.M2;
      }
    }
    m_F[i] = F;
    m_T[i] = T;
  }
  for (auto& W : m_walls) W.force.setZero();
  double P_presc = 0.0;
  for (const auto& c : m_contacts) {
    if (c.wall()) {
      Wall& W = m_walls[c.wall_index()];
      W.force -= c.F1;
      P_presc += c.F1.dot(W.velocity);
    } else {
      if (m_invm[c.j] == 0.0 && m_invm[c.i] > 0.0) P_presc += c.F1.dot(m_v[c.j]);
      if (m_invm[c.i] == 0.0 && m_invm[c.j] > 0.0) P_presc -= c.F1.dot(m_v[c.i]);
    }
    m_diss.rolling += c.d_roll;
    m_diss.sliding += c.d_slide;
    m_diss.twisting += c.d_twist;
    m_diss.damping += c.p_damp * dt_weight;
  }
  m_ext_work += P_presc * dt_weight;
}

void System::apply_event_corrections() {
  // Event resolution (docs/engine.md): a momentum-conserving normal impulse gives the pair exactly the
  // relative normal kinetic energy it would have had if the force jump had happened at the threshold
  // (delta = 0 for formation, -delta_c for rupture). Only the pair's own elastic force is replaced: the change
  // of u by other forces during the step (u_act - u_pair_only) is kept.
  if (!m_opt.resolve_events) {
    m_pending.clear();
    return;
  }
  for (const Event& e : m_pending) {
    double fn_new = 0.0;
    Eigen::Vector3d n = e.n;
    if (e.onset) {
      fn_new = m_contacts[e.contact].fn_el;
      n = m_contacts[e.contact].n;
    }
    const double u_pair_only = e.u_n + 0.5 * m_dt * (e.fn_old + fn_new) / e.mu;
    double K = e.K_target, u_target = 0.0;
    if (K < 0.0) {
      m_diss.event += K;  // energy the clamp adds (negative dissipation)
      ++m_events.clamped;
    } else {
      const double sign = e.onset ? (e.u_n <= 0.0 ? -1.0 : 1.0) : (e.u_n >= 0.0 ? 1.0 : -1.0);
      u_target = sign * std::sqrt(2.0 * K / e.mu);
    }
    const double J = e.mu * (u_target - u_pair_only);
    m_v[e.i] -= J * m_invm[e.i] * n;
    if (e.j >= 0) m_v[e.j] += J * m_invm[e.j] * n;
  }
  m_pending.clear();
}

// ------------------------------------------------------------------------------------------- energies
Energies System::energies() const {
  Energies E;
  for (std::size_t i = 0; i < size(); ++i) {
    if (m_invm[i] == 0.0) continue;
    E.kinetic_translational += 0.5 * m_m[i] * m_v[i].squaredNorm();
    E.kinetic_rotational += 0.5 * m_I[i] * m_w[i].squaredNorm();
  }
  for (const auto& c : m_contacts) {
    const ContactGeometry g = geometry(c);
    const double delta = g.flat ? g.r1 - g.d : g.r1 + g.r2 - g.d;
    E.normal_elastic += normal_energy(c.pt, delta);
    E.rolling_elastic += m_model.rolling().energy(c.pt, g, c.s);
    E.sliding_elastic += m_model.sliding().energy(c.pt, g, c.s);
    E.twisting_elastic += m_model.twisting().energy(c.pt, g, c.s);
  }
  E.dissipated = m_diss;
  E.external_work = m_ext_work;
  return E;
}

}  // namespace dustcake::nbody
