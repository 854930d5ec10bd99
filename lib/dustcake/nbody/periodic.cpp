// System members for periodic boundaries (periodic.hpp).
#include "dustcake/core/error.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::nbody {

void System::set_periodic_box(const PeriodicBox& b) {
  for (int k = 0; k < 3; ++k)
    if (b.periodic[static_cast<std::size_t>(k)] && !(b.hi[k] > b.lo[k]))
      throw InputError("periodic box", "edge " + std::to_string(k) + " of length " + format_number(b.hi[k] - b.lo[k]) + " m",
                       "> 0 m");
  m_box = b;
  for (auto& x : m_x) x = m_box.wrap(x);
  m_ready = false;
}

void System::scale_periodic_box(double factor) { scale_periodic_box(Eigen::Vector3d::Constant(factor)); }

void System::scale_periodic_box(const Eigen::Vector3d& factors) {
  for (int k = 0; k < 3; ++k) require_in_range("box scale factor", factors[k], 0.0, 10.0);
  const Eigen::Vector3d c = 0.5 * (m_box.lo + m_box.hi);
  for (std::size_t k = 0; k < 3; ++k) {
    if (!m_box.periodic[k]) continue;
    const int d = static_cast<int>(k);
    const double factor = factors[d];
    m_box.lo[d] = c[d] + factor * (m_box.lo[d] - c[d]);
    m_box.hi[d] = c[d] + factor * (m_box.hi[d] - c[d]);
    for (auto& x : m_x) x[d] = c[d] + factor * (x[d] - c[d]);
  }
  for (auto& x : m_x) x = m_box.wrap(x);
  // The candidate list is refreshed by the usual displacement check (m_x_build is not remapped, so the affine
  // displacement counts), and at once if the shrink alone could bring new pairs into range. An expansion
  // (all factors > 1) only moves pairs apart, so it cannot bring a pair into range: the displacement check of the
  // next step() (which includes the affine part, conservatively) is enough (expansion probes, isotropic.hpp).
  if (m_ready && factors.minCoeff() < 1.0) {
    double max_d2 = 0;
    for (std::size_t i = 0; i < size(); ++i) max_d2 = std::max(max_d2, m_box.min_image(m_x[i] - m_x_build[i]).squaredNorm());
    if (max_d2 > 0.25 * m_skin * m_skin) rebuild_neighbors();
  }
}

double System::virial_pressure() const {
  double s = 0;
  for (std::size_t i = 0; i < size(); ++i)
    if (m_invm[i] > 0.0) s += m_m[i] * m_v[i].squaredNorm();
  for (const auto& c : m_contacts)
    if (!c.wall()) s += -separation(c.i, c.j).dot(c.F1);  // r_ij . F_ij with r_ij = x_i - x_j, F1 on i
  const double V = m_box.any() ? m_box.volume() : 0.0;
  if (!(V > 0.0)) throw Error("virial pressure: no periodic box (volume undefined)");
  return s / (3.0 * V);
}

Eigen::Vector3d System::virial_stress() const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < size(); ++i)
    if (m_invm[i] > 0.0) s += m_m[i] * m_v[i].cwiseProduct(m_v[i]);
  for (const auto& c : m_contacts)
    if (!c.wall()) s -= separation(c.i, c.j).cwiseProduct(c.F1);  // r_ij,k F_ij,k with r_ij = x_i - x_j, F1 on i
  const double V = m_box.any() ? m_box.volume() : 0.0;
  if (!(V > 0.0)) throw Error("virial stress: no periodic box (volume undefined)");
  return s / V;
}

}  // namespace dustcake::nbody
