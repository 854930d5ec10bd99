#pragma once
// The concrete contact sub-models (registered by keyword in registry.cpp). Each one derives its constants
// in precompute() from contact::PairProperties, i.e. from the closed-form layer; nothing here re-derives a
// formula that exists in lib/dustcake/contact/. See docs/engine.md for the model and the equations.
// The per-step methods are defined here (inline), so that the engine's specialised kernels (kernels.cpp), which
// call them through the final classes, compile them into one loop; the generic path calls the same code
// through the base classes. Rare branches (the inelastic updates themselves) live in models.cpp.
#include <cmath>
#include <vector>

#include "dustcake/contact/jkr.hpp"
#include "dustcake/nbody/formulas.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

// Energy booked for an inelastic update from |x| > x_crit back to x_crit: the work of the capped spring
// force over the slip, k x_crit (|x| - x_crit) (Seizinger's code; physics.md section 3). It differs from the
// spring energy removed, 1/2 k (|x|^2 - x_crit^2), by 1/2 k (|x| - x_crit)^2 = O(dt^2) per update: that part
// is the spring energy velocity Verlet never delivered (its kicks use the capped force), so booking the work
// keeps the energy balance second order in dt. If the update did not land exactly on x_crit (iterated
// sliding correction), the residual of the spring energy is added.
inline double plastic_work(double k, double x_crit, double x, double E_after) {
  return fm::plastic_work(k, x_crit, x, E_after);
}


/// The JKR curve shared by `jkr` and `jkr/lammps-2021` (they differ only in where a contact forms and breaks):
/// a(delta) from contact::radius_of_overlap, F from contact::force_of_radius, U from contact::Jkr::energy. In the
/// engine (evaluate_contact) a(delta) is contact::JkrCurve::root warm-started from the contact's previous
/// s = sqrt(a), kept as 1 double of history, and F = contact::force_of_root_radius: the same curve to round-off.
/// The per-step methods are final, so the specialised kernels' calls through NormalJkr / NormalJkrLammps are direct.
class NormalJkrCurve : public NormalModel {
 public:
  int history_size() const final { return 1; }
  void evaluate(int pt, double delta, double& a, double& Fn) const final {
    const auto& j = m_jkr[pt];
    a = contact::radius_of_overlap(delta, j.a0, j.R);
    Fn = contact::force_of_radius(a, j.a0, j.Fc);
  }
  void evaluate_contact(int pt, double delta, double& a, double& Fn, ContactState& st) const final {
    const auto& c = m_curve[pt];
    double& s = st.hist[m_offset];
    s = c.root(delta, s);
    a = s * s;
    Fn = c.force(s);
  }
  /// evaluate_contact() keeps s = sqrt(a) in the history: a = s^2 and Fn(s) again, the same bits.
  bool evaluation_in_history() const final { return true; }
  void last_evaluation(int pt, const ContactState& st, double& a, double& Fn) const final {
    const double s = st.hist[m_offset];
    a = s * s;
    Fn = m_curve[pt].force(s);
  }
  double energy(int pt, double delta) const final { return m_jkr[pt].energy(delta); }
  double equilibrium_overlap(int pt) const final { return m_jkr[pt].delta0; }
  double stiffness(int pt) const final { return m_jkr[pt].k_n; }
  const contact::Jkr& jkr(int pt) const { return m_jkr[pt]; }
  const contact::JkrCurve& curve(int pt) const { return m_curve[pt]; }

 protected:
  /// The curve of pair type pt (types are precomputed in order).
  void add_curve(int pt, const contact::PairProperties& p);

 private:
  std::vector<contact::Jkr> m_jkr;
  std::vector<contact::JkrCurve> m_curve;
};

/// `jkr`: JKR with hysteresis (PD08 eqs. 4.13, 4.15, 4.16; physics.md section 2). Forms at delta = 0 (snap
/// onto the stable branch, F = -(8/9) Fc), breaks at delta = -delta_c (F = -(5/9) Fc); the curve of
/// NormalJkrCurve.
class NormalJkr final : public NormalJkrCurve {
 public:
  std::string_view keyword() const override { return "jkr"; }
  void precompute(int pt, const contact::PairProperties& p) override { add_curve(pt, p); }
  double onset_overlap(int) const override { return 0.0; }
  double rupture_overlap(int pt) const override { return -jkr(pt).delta_c; }
};

/// `none` damping.
class DampingNone final : public DampingModel {
 public:
  std::string_view keyword() const override { return "none"; }
  void precompute(int, const contact::PairProperties&) override {}
  double force(int, double, double) const override { return 0.0; }
  bool active() const override { return false; }
};

/// `pd08`: weak normal damping F = c v_n (PD08 eq. 4.11) with c = mu ln(1/(1-decay)) / (periods T) from
/// contact::weak_damping_constant (95 % of the vibration energy gone in 100 periods by default).
class DampingPd08 final : public DampingModel {
 public:
  DampingPd08(double decay, double periods) : m_decay(decay), m_periods(periods) {}
  std::string_view keyword() const override { return "pd08"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double force(int pt, double ddelta_dt, double) const override { return m_c[pt] * ddelta_dt; }
  double constant(int pt) const { return m_c[pt]; }

 private:
  double m_decay, m_periods;
  std::vector<double> m_c;
};

/// `viscoelastic`: F = (2 T_vis E* / nu^2) a d delta/dt (Krijt et al. 2013 as implemented in the public
/// DustSimulation code: viscoelastic_damping_constant = 2 T_vis E* / nu^2, times the contact radius and the
/// normal relative velocity). T_vis from the materials (viscoelastic_time > 0 required).
class DampingViscoelastic final : public DampingModel {
 public:
  std::string_view keyword() const override { return "viscoelastic"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double force(int pt, double ddelta_dt, double a) const override { return m_c[pt] * a * ddelta_dt; }

 private:
  std::vector<double> m_c;  // 2 T_vis E*/nu^2 [Pa s]
};

/// `none` for rolling, sliding or twisting.
class TangentialNone final : public TangentialModel {
 public:
  explicit TangentialNone(Kind k) : m_kind(k) {}
  Kind kind() const override { return m_kind; }
  std::string_view keyword() const override { return "none"; }
  void precompute(int, const contact::PairProperties&) override {}
  double plastic_update(int, const ContactGeometry&, ContactState&) const override { return 0.0; }
  void compute(int, const ContactGeometry&, const ContactState&, TangentialResult&) const override {}
  double energy(int, const ContactGeometry&, const ContactState&) const override { return 0.0; }
  bool active() const override { return false; }

 private:
  Kind m_kind;
};

/// `wada` rolling (Wada et al. 2007): xi = R (n1 + n2), U = 1/2 k_r |xi|^2, k_r = 4 Fc / R (times the
/// material multiplier; contact::PairProperties::k_r). Torques M1 = -k_r R^2 (n1 x n2) = -M2 (exact
/// gradient of U for body-fixed pointers). Beyond xi_crit both pointers are moved symmetrically in their
/// common plane so that |xi| = xi_crit exactly (on a flat wall only the wall's pointer moves). The booked
/// dissipation is the work of the capped spring, k_r xi_crit (|xi| - xi_crit) (see plastic_work in models.cpp).
class RollingWada final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::rolling; }
  std::string_view keyword() const override { return "wada"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override {
    // |xi| <= xi_crit: nothing to do. Decided on |xi|^2 with a margin, the exact test in update().
    if (!fm::rolling_wada_may_slip(m_p[pt], fm::v3(s.n1), fm::v3(s.n2))) return 0.0;
    return update(pt, g, s);
  }
  void compute(int pt, const ContactGeometry&, const ContactState& s, TangentialResult& out) const override {
    // U = 1/2 k_r R^2 |n1 + n2|^2; rotating grain i by d theta changes n1 by d theta x n1, so
    // dU = k_r R^2 d theta . (n1 x n2) and M1 = -k_r R^2 (n1 x n2) = -M2 (physics.md section 3).
    const Eigen::Vector3d M = fm::eig(fm::rolling_wada_torque(m_p[pt], fm::v3(s.n1), fm::v3(s.n2)));
    out.M1 += M;
    out.M2 -= M;
  }
  double energy(int pt, const ContactGeometry&, const ContactState& s) const override {
    return fm::rolling_wada_energy(m_p[pt], fm::v3(s.n1), fm::v3(s.n2));
  }
  bool energy_of_state() const override { return true; }
  const fm::RollingWadaP& params(int pt) const { return m_p[pt]; }
  Eigen::Vector3d displacement(int pt, const ContactState& s) const { return m_R[pt] * (s.n1 + s.n2); }

 private:
  double update(int pt, const ContactGeometry& g, ContactState& s) const;  // the inelastic update (models.cpp)
  std::vector<double> m_k, m_R, m_xi_crit;
  std::vector<fm::RollingWadaP> m_p;
};

/// `wada` sliding (Wada et al. 2007): zeta = s - (s.n) n with s = r1 n1 - r2 n2; U = 1/2 k_s |zeta|^2,
/// k_s = 8 G* a0 (PairProperties::k_s). Exact gradients: F1 = -k_s (s.n / d) zeta = -F2,
/// M1 = -k_s r1 (n1 x zeta), M2 = +k_s r2 (n2 x zeta). On a flat wall s is replaced by the vector from the
/// wall anchor point to the grain's contact pointer tip, F1 = -k_s zeta. Beyond xi_s,crit = (2-nu) a0/(16 pi)
/// the pointers (or the wall anchor) are shifted so that |zeta| = xi_s,crit.
class SlidingWada final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::sliding; }
  std::string_view keyword() const override { return "wada"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const override {
    if (!fm::sliding_wada_may_slip(m_p[pt], fm::v3(displacement(g, s)))) return 0.0;  // exact test in update()
    return update(pt, g, s);
  }
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override {
    // Exact gradient of U = 1/2 k_s |zeta|^2 (docs/engine.md): d zeta/d x1 through n = (x2 - x1)/d.
    const double k = m_k[pt];
    if (g.flat) {
      double lever = 1.0;
      const Eigen::Vector3d z = displacement(g, s, &lever);
      out.F1 += -k * lever * z;
      out.M1 += -k * g.r1 * s.n1.cross(z);
      return;
    }
    double lever;
    const fm::V3<double> n1 = fm::v3(s.n1), n2 = fm::v3(s.n2);
    const fm::V3<double> z = fm::sliding_wada_zeta(n1, n2, g.r1, g.r2, fm::v3(g.n), g.d, &lever);
    fm::V3<double> F1 = fm::v3(out.F1), M1 = fm::v3(out.M1), M2 = fm::v3(out.M2);
    fm::sliding_wada_forces(m_p[pt], z, lever, n1, n2, g.r1, g.r2, F1, M1, M2);
    out.F1 = fm::eig(F1);
    out.M1 = fm::eig(M1);
    out.M2 = fm::eig(M2);
  }
  double energy(int pt, const ContactGeometry& g, const ContactState& s) const override {
    return fm::sliding_wada_energy(m_p[pt], fm::v3(displacement(g, s)));
  }
  const fm::SlidingWadaP& params(int pt) const { return m_p[pt]; }
  double stiffness(int pt) const override { return m_k[pt]; }
  /// zeta and the lever factor s.n/d (1 for a flat wall).
  Eigen::Vector3d displacement(const ContactGeometry& g, const ContactState& s, double* lever = nullptr) const {
    if (g.flat) {
      const Eigen::Vector3d sv = g.x1 + g.r1 * s.n1 - (g.wall_point + s.anchor);
      if (lever) *lever = 1.0;
      return sv - sv.dot(g.n) * g.n;
    }
    return fm::eig(fm::sliding_wada_zeta(fm::v3(s.n1), fm::v3(s.n2), g.r1, g.r2, fm::v3(g.n), g.d, lever));
  }

 private:
  double update(int pt, const ContactGeometry& g, ContactState& s) const;  // the inelastic update (models.cpp)
  std::vector<double> m_k, m_crit;
  std::vector<fm::SlidingWadaP> m_p;
};

/// `wada` twisting (Wada et al. 2007): phi integrates the relative spin about n, d phi/dt = (w1 - w2).n;
/// U = 1/2 k_t phi^2 with k_t = (16/3) G_t a0^3 (PairProperties::k_t, G_t per --twisting-modulus);
/// M1 = -k_t phi n = -M2; |phi| is capped at phi_crit = 1/(16 pi). History: phi (1 double).
class TwistingWada final : public TangentialModel {
 public:
  Kind kind() const override { return Kind::twisting; }
  std::string_view keyword() const override { return "wada"; }
  int history_size() const override { return 1; }
  void precompute(int pt, const contact::PairProperties& p) override;
  void init_contact(ContactState& s) const override { s.hist[m_offset] = 0.0; }
  double plastic_update(int pt, const ContactGeometry&, ContactState& s) const override {
    double& phi = s.hist[m_offset];
    if (!fm::twisting_wada_may_slip(m_p[pt], phi)) return 0.0;
    return fm::twisting_wada_slip(m_p[pt], true, phi);
  }
  void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const override {
    const Eigen::Vector3d M = fm::eig(fm::twisting_wada_torque(m_p[pt], s.hist[m_offset], fm::v3(g.n)));
    out.M1 += M;
    out.M2 -= M;
  }
  double energy(int pt, const ContactGeometry&, const ContactState& s) const override {
    return fm::twisting_energy(m_p[pt].half_k, s.hist[m_offset]);
  }
  bool energy_of_state() const override { return true; }
  void advance(const ContactGeometry& g, ContactState& s, double dt) const override {
    s.hist[m_offset] += fm::twist_rate_dt(fm::v3(g.w1), fm::v3(g.w2), fm::v3(g.n), dt);
  }
  const fm::TwistingWadaP& params(int pt) const { return m_p[pt]; }
  double angle(const ContactState& s) const override { return s.hist[m_offset]; }

 private:
  std::vector<double> m_k, m_crit;
  std::vector<fm::TwistingWadaP> m_p;
};

/// `none` asperity model.
class AsperityNone final : public AsperityModel {
 public:
  std::string_view keyword() const override { return "none"; }
  void precompute(int, const contact::PairProperties&) override {}
  double energy(int, double) const override { return 0.0; }
  bool active() const override { return false; }
};

/// `pd08`: plastic asperities (PD08 eqs. 4.7-4.10): at contact formation remove
/// E_asp = eps pi a_max^2 (contact::asperity_energy) from the relative normal kinetic energy.
/// eps is PairProperties::asperity_epsilon (the materials' asperity_epsilon); must be > 0.
class AsperityPd08 final : public AsperityModel {
 public:
  std::string_view keyword() const override { return "pd08"; }
  void precompute(int pt, const contact::PairProperties& p) override;
  double energy(int pt, double E_kin) const override;

 private:
  std::vector<contact::PairProperties> m_pair;
};

}  // namespace dustcake::nbody
