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
}  // namespace

// ---------------------------------------------------------------- normal
void NormalJkrLammps::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_pulloff.size(), pt);
  add_curve(pt, p);
  m_pulloff.push_back(contact::pulloff_overlap_load_controlled(p.jkr));
}

double NormalJkrLammps::onset_overlap(int) const {
  // r < R_i + R_j strictly: the engine forms a contact at delta >= onset_overlap, so the smallest positive
  // double makes it delta > 0.
  return std::numeric_limits<double>::denorm_min();
}

// ---------------------------------------------------------------- sliding: linear_history
void SlidingLinearHistory::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_s);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_s);
  m_Fc.push_back(p.jkr.Fc);
  m_p.push_back(fm::CapP{p.k_s, m_mu.back(), 2.0 * p.jkr.Fc, -p.k_s, 0.5 * p.k_s, 1.0 / p.k_s});
}

// ---------------------------------------------------------------- rolling: sds
void RollingSds::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_r);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_roll);
  m_Fc.push_back(p.jkr.Fc);
  m_R.push_back(p.jkr.R);
  m_p.push_back(fm::CapP{p.k_r, m_mu.back(), 2.0 * p.jkr.Fc, -p.k_r, 0.5 * p.k_r, 1.0 / p.k_r});
}

// ---------------------------------------------------------------- twisting: sds
void TwistingSds::precompute(int pt, const contact::PairProperties& p) {
  check_order(m_k.size(), pt);
  m_k.push_back(p.k_t);
  m_mu.push_back(contact::coulomb_coefficients(p).mu_twist);
  m_Fc.push_back(p.jkr.Fc);
  m_p.push_back(fm::CapP{p.k_t, m_mu.back(), 2.0 * p.jkr.Fc, -p.k_t, 0.5 * p.k_t, 1.0 / p.k_t});
}

}  // namespace dustcake::nbody
