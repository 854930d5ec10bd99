#include "dustcake/nbody/models_lammps.hpp"

#include <cmath>
#include <limits>

#include "dustcake/core/error.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/models.hpp"

namespace dustcake::nbody {

namespace {
void check_order(std::size_t size, int pt) {
  if (pt != static_cast<int>(size)) throw Error("sub-model precompute: pair types must be added in order");
}
Eigen::Map<Eigen::Vector3d> vec(ContactState& s, int off) { return Eigen::Map<Eigen::Vector3d>(&s.hist[off]); }
Eigen::Map<const Eigen::Vector3d> vec(const ContactState& s, int off) {
  return Eigen::Map<const Eigen::Vector3d>(&s.hist[off]);
}
// LAMMPS's frame update: project the history into the current tangent plane and rescale it to its previous
// length (pair_granular.cpp 2021, "rotate and update displacements").
void project_rescale(Eigen::Map<Eigen::Vector3d> h, const Eigen::Vector3d& n) {
  const double mag = h.norm();
  if (!(mag > 0.0)) return;
  h -= h.dot(n) * n;
  const double pm = h.norm();
  if (pm > 0.0)
    h *= mag / pm;
  else
    h.setZero();
}
// Caps |k x| at F_cap: rescales x and returns the booked work k x_crit (|x| - x_crit) (models.hpp).
template <class V>
double cap_history(V h, double k, double F_cap) {
  const double x = h.norm();
  const double xc = F_cap / k;
  if (!(k * x > F_cap)) return 0.0;
  h *= xc / x;
  return plastic_work(k, xc, x, 0.5 * k * xc * xc);
}
// F_ncrit = |F_ne + 2 Fc| (LAMMPS 2021 pair_granular.cpp, JKR branch).
inline double f_ncrit(double fn, double Fc) { return std::abs(fn + 2.0 * Fc); }
}  // namespace

// ---------------------------------------------------------------- normal
void NormalJkrLammps::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_jkr.size(), pt);
  m_jkr.push_back(p.jkr);
  m_pulloff.push_back(contact::pulloff_overlap_load_controlled(p.jkr));
}

double NormalJkrLammps::onset_overlap(int) const {
  // r < R_i + R_j strictly: the engine forms a contact at delta >= onset_overlap, so the smallest positive
  // double makes it delta > 0.
  return std::numeric_limits<double>::denorm_min();
}

void NormalJkrLammps::evaluate(int pt, double delta, double& a, double& Fn) const {
  const auto& j = m_jkr[pt];
  a = contact::radius_of_overlap(delta, j.a0, j.R);
  Fn = contact::force_of_radius(a, j.a0, j.Fc);
}

// ---------------------------------------------------------------- sliding: linear_history
void SlidingLinearHistory::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_s);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_s);
  m_Fc.push_back(p.jkr.Fc);
}

double SlidingLinearHistory::cap(int pt, double fn) const { return m_mu[pt] * f_ncrit(fn, m_Fc[pt]); }

void SlidingLinearHistory::advance(const ContactGeometry& g, ContactState& s, double dt) const {
  auto h = vec(s, m_offset);
  project_rescale(h, g.n);
  const Eigen::Vector3d wr = g.flat ? Eigen::Vector3d(g.r1 * g.w1) : Eigen::Vector3d(g.r1 * g.w1 + g.r2 * g.w2);
  Eigen::Vector3d v = g.v1 - g.v2;
  v -= v.dot(g.n) * g.n;
  h += (v + wr.cross(g.n)) * dt;
}

double SlidingLinearHistory::plastic_update(int pt, const ContactGeometry& g, ContactState& s) const {
  return cap_history(vec(s, m_offset), m_k[pt], cap(pt, g.fn));
}

void SlidingLinearHistory::compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const {
  const Eigen::Vector3d F = -m_k[pt] * vec(s, m_offset);
  const double delta = g.flat ? g.r1 - g.d : g.r1 + g.r2 - g.d;
  const double l1 = g.flat ? g.r1 - delta : g.r1 - 0.5 * delta;
  out.F1 += F;
  out.M1 += l1 * g.n.cross(F);
  if (!g.flat) out.M2 += (g.r2 - 0.5 * delta) * g.n.cross(F);
}

double SlidingLinearHistory::energy(int pt, const ContactGeometry&, const ContactState& s) const {
  return 0.5 * m_k[pt] * vec(s, m_offset).squaredNorm();
}

// ---------------------------------------------------------------- rolling: sds
void RollingSds::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_r);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_roll);
  m_Fc.push_back(p.jkr.Fc);
  m_R.push_back(p.jkr.R);
}

double RollingSds::cap(int pt, double fn) const { return m_mu[pt] * f_ncrit(fn, m_Fc[pt]); }

void RollingSds::advance(const ContactGeometry& g, ContactState& s, double dt) const {
  // The pair type is not passed to advance(); R_eff is recomputed from the radii as LAMMPS does.
  const double R = g.flat ? g.r1 : g.r1 * g.r2 / (g.r1 + g.r2);
  auto h = vec(s, m_offset);
  project_rescale(h, g.n);
  const Eigen::Vector3d nL = -g.n;
  h += R * (g.w1 - g.w2).cross(nL) * dt;
}

double RollingSds::plastic_update(int pt, const ContactGeometry& g, ContactState& s) const {
  return cap_history(vec(s, m_offset), m_k[pt], cap(pt, g.fn));
}

void RollingSds::compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const {
  const Eigen::Vector3d Fr = -m_k[pt] * vec(s, m_offset);
  const Eigen::Vector3d M = m_R[pt] * (-g.n).cross(Fr);
  out.M1 += M;
  out.M2 -= M;
}

double RollingSds::energy(int pt, const ContactGeometry&, const ContactState& s) const {
  return 0.5 * m_k[pt] * vec(s, m_offset).squaredNorm();
}

// ---------------------------------------------------------------- twisting: sds
void TwistingSds::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_t);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_twist);
  m_Fc.push_back(p.jkr.Fc);
}

double TwistingSds::cap(int pt, double fn) const { return m_mu[pt] * f_ncrit(fn, m_Fc[pt]); }

void TwistingSds::advance(const ContactGeometry& g, ContactState& s, double dt) const {
  s.hist[m_offset] += (g.w1 - g.w2).dot(-g.n) * dt;
}

double TwistingSds::plastic_update(int pt, const ContactGeometry& g, ContactState& s) const {
  Eigen::Map<Eigen::Matrix<double, 1, 1>> phi(&s.hist[m_offset]);
  return cap_history(phi, m_k[pt], cap(pt, g.fn));
}

void TwistingSds::compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const {
  const Eigen::Vector3d M = -m_k[pt] * s.hist[m_offset] * (-g.n);
  out.M1 += M;
  out.M2 -= M;
}

double TwistingSds::energy(int pt, const ContactGeometry&, const ContactState& s) const {
  const double phi = s.hist[m_offset];
  return 0.5 * m_k[pt] * phi * phi;
}

}  // namespace dustcake::nbody
