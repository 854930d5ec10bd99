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
#include <vector>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

/// `jkr/lammps-2021`: the JKR curve of `jkr` (contact::radius_of_overlap, contact::force_of_radius,
/// contact::Jkr::energy), formed only for r < R_i + R_j strictly (delta > 0: onset_overlap is the smallest
/// positive double) and broken at r > R_i + R_j + delta_p, delta_p = a_p^2/(3R), a_p = a0 4^(-1/3)
/// (contact::pulloff_overlap_load_controlled; the load-controlled pull-off point, F = -Fc there).
class NormalJkrLammps final : public NormalModel {
 public:
  std::string_view keyword() const override { return "jkr/lammps-2021"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double onset_overlap(int) const override;
  double rupture_overlap(int pt) const override { return -m_pulloff[pt]; }
  void evaluate(int pt, double delta, double& a, double& Fn) const override;
  double energy(int pt, double delta) const override { return m_jkr[pt].energy(delta); }
  double equilibrium_overlap(int pt) const override { return m_jkr[pt].delta0; }
  double stiffness(int pt) const override { return m_jkr[pt].k_n; }

 private:
  std::vector<contact::Jkr> m_jkr;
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
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override;
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override;
  double energy(int pt, const ContactGeometry& g, const ContactState& s) const override;
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override;
  double stiffness(int pt) const override { return m_k[pt]; }
  /// The cap mu_s |F_ne + 2 Fc| [N] at elastic normal force fn.
  double cap(int pt, double fn) const;

 private:
  std::vector<double> m_k, m_mu, m_Fc;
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
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override;
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override;
  double energy(int pt, const ContactGeometry& g, const ContactState& s) const override;
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override;
  double cap(int pt, double fn) const;  ///< mu_roll |F_ne + 2 Fc| [N]

 private:
  std::vector<double> m_k, m_mu, m_Fc, m_R;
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
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override;
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override;
  double energy(int pt, const ContactGeometry& g, const ContactState& s) const override;
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override;
  double cap(int pt, double fn) const;  ///< mu_twist |F_ne + 2 Fc| [N m]

 private:
  std::vector<double> m_k, m_mu, m_Fc;
};

}  // namespace dustcake::nbody
