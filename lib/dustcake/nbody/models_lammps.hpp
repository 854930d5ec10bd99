#pragma once
// Sub-models that reproduce LAMMPS 29 Sep 2021 - Update 2 `pair_style granular` (the Debian `lmp`) with
//   jkr E eta_n0 nu gamma damping velocity tangential linear_history k_t 0 mu_s
//   rolling sds k_roll 0 mu_roll twisting sds k_twist 0 mu_twist
// as written by the exporter (lib/dustcake/lammps/mapping.hpp), so that the embedded engine and lmp run the
// same problem (docs/lammps.md; docs/engine.md, "LAMMPS-equivalent sub-models"). Every constant comes from
// contact::PairProperties, contact::pulloff_overlap_load_controlled and contact::coulomb_coefficients (the
// same functions the exporter calls); nothing is re-derived.
//
// Vector conventions follow LAMMPS's pair_granular.cpp (2021) with its normal n_L = -n (from j to i):
// relrot = w_i - w_j; the histories are projected into the current tangent plane every step and rescaled to
// their previous length, then advanced by the relative velocity times dt, then capped at
// mu F_ncrit, F_ncrit = |F_ne + 2 Fc| (F_ne the elastic normal force, Fc = 3 pi gamma R).
#include <cmath>
#include <vector>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

// The per-step methods are inline here for the engine's specialised kernels (see models.hpp).
namespace lammps_detail {
inline Eigen::Map<Eigen::Vector3d> vec(ContactState& s, int off) { return Eigen::Map<Eigen::Vector3d>(&s.hist[off]); }
inline Eigen::Map<const Eigen::Vector3d> vec(const ContactState& s, int off) {
  return Eigen::Map<const Eigen::Vector3d>(&s.hist[off]);
}
inline fm::V3<double> get(const ContactState& s, int off) {
  return {s.hist[static_cast<std::size_t>(off)], s.hist[static_cast<std::size_t>(off) + 1], s.hist[static_cast<std::size_t>(off) + 2]};
}
inline void put(ContactState& s, int off, const fm::V3<double>& h) {
  s.hist[static_cast<std::size_t>(off)] = h.x;
  s.hist[static_cast<std::size_t>(off) + 1] = h.y;
  s.hist[static_cast<std::size_t>(off) + 2] = h.z;
}
// F_ncrit = |F_ne + 2 Fc| (LAMMPS 2021 pair_granular.cpp, JKR branch).
inline double f_ncrit(double fn, double Fc) { return std::abs(fn + 2.0 * Fc); }
}  // namespace lammps_detail

/// `jkr/lammps-2021`: the JKR curve of `jkr` (contact::radius_of_overlap, contact::force_of_radius,
/// contact::Jkr::energy), formed only for r < R_i + R_j strictly (delta > 0: onset_overlap is the smallest
/// positive double) and broken at r > R_i + R_j + delta_p, delta_p = a_p^2/(3R), a_p = a0 4^(-1/3)
/// (contact::pulloff_overlap_load_controlled; the load-controlled pull-off point, F = -Fc there). The curve and its
/// warm-started a(delta) are `jkr`'s (NormalJkrCurve).
class NormalJkrLammps final : public NormalJkrCurve {
 public:
  std::string_view keyword() const override { return "jkr/lammps-2021"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double onset_overlap(int) const override;
  double rupture_overlap(int pt) const override { return -m_pulloff[pt]; }

 private:
  std::vector<double> m_pulloff;
};

/// `linear_history` sliding (x_gamma_t = 0): xi_t += v_t,rel dt with v_t,rel the tangential velocity of
/// i's contact point relative to j's, v_i - v_j + (r_i w_i + r_j w_j) x n (flat wall: r_i w_i); F_i = -k_t xi_t
/// = -F_j, k_t = k_s = 8 G* a0; |k_t xi_t| <= mu_s F_ncrit (xi_t rescaled); torques l (n x F_i) on both
/// grains with lever l = R - delta/2 (flat wall: R - delta). History: xi_t (3 doubles).
class SlidingLinearHistory final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::sliding; }
  std::string_view keyword() const override { return "linear_history"; }
  int history_size() const override { return 3; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override {
    fm::V3<double> h = lammps_detail::get(s, m_offset);
    const double w = fm::cap_history(m_p[pt], h, g.fn);
    lammps_detail::put(s, m_offset, h);
    return w;
  }
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override {
    if (g.flat) {  // lever r1 - delta, delta = r1 - d
      const Eigen::Vector3d F = -m_k[pt] * lammps_detail::vec(s, m_offset);
      const double delta = g.r1 - g.d;
      out.F1 += F;
      out.M1 += (g.r1 - delta) * g.n.cross(F);
      return;
    }
    fm::V3<double> F1 = fm::v3(out.F1), M1 = fm::v3(out.M1), M2 = fm::v3(out.M2);
    fm::sliding_lh_forces(m_p[pt], lammps_detail::get(s, m_offset), g.r1, g.r2, g.d, fm::v3(g.n), F1, M1, M2);
    out.F1 = fm::eig(F1);
    out.M1 = fm::eig(M1);
    out.M2 = fm::eig(M2);
  }
  double energy(int pt, const ContactGeometry&, const ContactState& s) const override {
    return m_p[pt].half_k * fm::norm2(lammps_detail::get(s, m_offset));
  }
  bool energy_of_state() const override { return true; }
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override {
    const fm::V3<double> h = lammps_detail::get(s, m_offset);
    if (g.flat) {
      const fm::V3<double> z{0.0, 0.0, 0.0};
      lammps_detail::put(s, m_offset, fm::sliding_lh_advance(h, fm::v3(g.v1), fm::v3(g.v2), fm::v3(g.w1), z, g.r1, 0.0,
                                                             fm::v3(g.n), dt));
      return;
    }
    lammps_detail::put(s, m_offset, fm::sliding_lh_advance(h, fm::v3(g.v1), fm::v3(g.v2), fm::v3(g.w1), fm::v3(g.w2),
                                                           g.r1, g.r2, fm::v3(g.n), dt));
  }
  const fm::CapP& params(int pt) const { return m_p[pt]; }
  double stiffness(int pt) const override { return m_k[pt]; }
  /// The cap mu_s |F_ne + 2 Fc| [N] at elastic normal force fn.
  double cap(int pt, double fn) const { return m_mu[pt] * lammps_detail::f_ncrit(fn, m_Fc[pt]); }

 private:
  std::vector<double> m_k, m_mu, m_Fc;
  std::vector<fm::CapP> m_p;
};

/// `sds` rolling (gamma_roll = 0): xi_r += R_eff (relrot x n_L) dt, pseudo-force F_r = -k_roll xi_r with
/// k_roll = k_r = 4 Fc/R, |F_r| <= mu_roll F_ncrit; torque R_eff (n_L x F_r) on i, the opposite on j.
/// History: xi_r (3 doubles).
class RollingSds final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::rolling; }
  std::string_view keyword() const override { return "sds"; }
  int history_size() const override { return 3; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override {
    fm::V3<double> h = lammps_detail::get(s, m_offset);
    const double w = fm::cap_history(m_p[pt], h, g.fn);
    lammps_detail::put(s, m_offset, h);
    return w;
  }
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override {
    const Eigen::Vector3d M = fm::eig(fm::rolling_sds_torque(m_p[pt], m_R[pt], lammps_detail::get(s, m_offset), fm::v3(g.n)));
    out.M1 += M;
    out.M2 -= M;
  }
  double energy(int pt, const ContactGeometry&, const ContactState& s) const override {
    return m_p[pt].half_k * fm::norm2(lammps_detail::get(s, m_offset));
  }
  bool energy_of_state() const override { return true; }
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override {
    // The pair type is not passed to advance(); R_eff is recomputed from the radii as LAMMPS does.
    const double R = g.flat ? g.r1 : g.r1 * g.r2 / (g.r1 + g.r2);
    lammps_detail::put(s, m_offset, fm::rolling_sds_advance(lammps_detail::get(s, m_offset), fm::v3(g.w1), fm::v3(g.w2),
                                                            fm::v3(g.n), R, dt));
  }
  const fm::CapP& params(int pt) const { return m_p[pt]; }
  double lever(int pt) const { return m_R[pt]; }
  double cap(int pt, double fn) const { return m_mu[pt] * lammps_detail::f_ncrit(fn, m_Fc[pt]); }  ///< mu_roll |F_ne + 2 Fc| [N]

 private:
  std::vector<double> m_k, m_mu, m_Fc, m_R;
  std::vector<fm::CapP> m_p;
};

/// `sds` twisting (gamma_twist = 0): phi += (relrot . n_L) dt, M = -k_twist phi n_L on i (opposite on j),
/// k_twist = k_t (Wada), |k_twist phi| <= mu_twist F_ncrit. History: phi (1 double). (LAMMPS sets the capped
/// torque's sign from the twist rate; here from phi: the same whenever the spring is loaded by the rate.)
class TwistingSds final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::twisting; }
  std::string_view keyword() const override { return "sds"; }
  int history_size() const override { return 1; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override {
    return fm::cap_scalar(m_p[pt], s.hist[m_offset], g.fn);
  }
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override {
    const Eigen::Vector3d M = fm::eig(fm::twisting_sds_torque(m_p[pt], s.hist[m_offset], fm::v3(g.n)));
    out.M1 += M;
    out.M2 -= M;
  }
  double energy(int pt, const ContactGeometry&, const ContactState& s) const override {
    return fm::twisting_energy(m_p[pt].half_k, s.hist[m_offset]);
  }
  bool energy_of_state() const override { return true; }
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override {
    s.hist[m_offset] += fm::twist_rate_dt(fm::v3(g.w1), fm::v3(g.w2), -fm::v3(g.n), dt);
  }
  const fm::CapP& params(int pt) const { return m_p[pt]; }
  double cap(int pt, double fn) const { return m_mu[pt] * lammps_detail::f_ncrit(fn, m_Fc[pt]); }  ///< mu_twist |F_ne + 2 Fc| [N m]

 private:
  std::vector<double> m_k, m_mu, m_Fc;
  std::vector<fm::CapP> m_p;
};

}  // namespace dustcake::nbody
