#include "dustcake/nbody/models.hpp"

#include <cmath>

#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"

namespace dustcake::nbody {

namespace {
template <class V>
void store(std::vector<V>& v, int pt, V value) {
  if (pt != static_cast<int>(v.size())) throw Error("sub-model precompute: pair types must be added in order");
  v.push_back(value);
}
}  // namespace

// plastic_work(): models.hpp.

// ---------------------------------------------------------------- normal
void NormalJkrCurve::add_curve(int pt, const contact::PairProperties& p) {
  store(m_jkr, pt, p.jkr);
  m_curve.push_back(contact::JkrCurve::of(p.jkr));
}

// ---------------------------------------------------------------- damping
void DampingPd08::precompute(int pt, const contact::PairProperties& p) {
  require_in_range("damping decay fraction", m_decay, 0.0, 1.0);
  require_positive("damping periods", m_periods);
  store(m_c, pt, contact::weak_damping_constant(p.mu, p.jkr.k_n, m_decay, m_periods));
}

void DampingViscoelastic::precompute(int pt, const contact::PairProperties& p) {
  store(m_c, pt, contact::viscoelastic_damping_constant(p.viscoelastic_time, p.jkr.E_star, p.nu));
}

// ---------------------------------------------------------------- rolling
void RollingWada::precompute(int pt, const contact::PairProperties& p) {
  if (!(p.xi_roll > 0.0)) throw InputError("rolling: critical displacement xi_crit", format_number(p.xi_roll), "> 0 m");
  store(m_k, pt, p.k_r);
  m_R.push_back(p.jkr.R);
  m_xi_crit.push_back(p.xi_roll);
  const double R = p.jkr.R, R2 = 2.0 * R;
  m_p.push_back(fm::RollingWadaP{-p.k_r * R * R, R2 * R2, std::pow(p.xi_roll * (1.0 - 1e-12), 2), 0.5 * p.k_r, R, p.k_r,
                                  p.xi_roll});
}

double RollingWada::update(int pt, const ContactGeometry& g, ContactState& s) const {
  if (!g.flat && g.r1 == g.r2) {
    // Wada07 appendix: move both pointers back until |xi| = xi_crit, exactly (fm::rolling_wada_slip; the vector
    // groups call the same formula).
    fm::V3<double> n1 = fm::v3(s.n1), n2 = fm::v3(s.n2);
    bool moved;
    const double work = fm::rolling_wada_slip(m_p[pt], true, n1, n2, moved);
    s.n1 = fm::eig(n1);
    s.n2 = fm::eig(n2);
    return work;
  }
  const double R = m_R[pt], xc = m_xi_crit[pt];
  const Eigen::Vector3d u = 0.5 * (s.n1 + s.n2);  // xi = 2 R u
  const double xi = 2.0 * R * u.norm();
  if (xi <= xc) return 0.0;
  if (g.flat) {
    // A flat wall: only the wall's pointer moves (the grain's pointer also carries the sliding spring). With
    // n2 = -n1 cos b + e sin b (e the unit part of xi normal to n1), |n1 + n2| = 2 sin(b/2) = xi_crit/R.
    Eigen::Vector3d e = (s.n1 + s.n2) - (s.n1 + s.n2).dot(s.n1) * s.n1;
    const double en = e.norm();
    if (!(en > 0.0)) return 0.0;
    e /= en;
    const double b = 2.0 * std::asin(std::min(1.0, xc / (2.0 * R)));
    s.n2 = (-std::cos(b) * s.n1 + std::sin(b) * e).normalized();
    return plastic_work(m_k[pt], xc, xi, 0.5 * m_k[pt] * displacement(pt, s).squaredNorm());
  }
  // Unequal radii (e.g. a cake grain on a PD08 wall grain): Wada07.s symmetric update (above) would move both
  // contact points by different distances r_i |dn| and so change the sliding displacement r1 n1 - r2 n2 by
  // (r1 - r2) dn, an unbooked jump of the sliding spring energy (it heated cakes between wall grains). Instead
  // each pointer moves so that its contact point moves by the same vector: dn_i = -excess / r_i, which leaves
  // r1 n1 - r2 n2 unchanged and reduces xi = R (n1 + n2) by R (1/r1 + 1/r2) excess = excess. Renormalising is
  // second order, so the correction is repeated until |xi| = xi_crit to round-off. For r1 = r2 it is the same
  // displacement, to first order, as the exact symmetric update (fm::rolling_wada_slip, above).
  Eigen::Vector3d xiv = 2.0 * R * u;
  for (int it = 0; it < 8; ++it) {
    const double n = xiv.norm();
    if (std::abs(n - xc) <= 1e-13 * xc) break;
    const Eigen::Vector3d excess = (1.0 - xc / n) * xiv;
    s.n1 = (s.n1 - excess / g.r1).normalized();
    s.n2 = (s.n2 - excess / g.r2).normalized();
    xiv = displacement(pt, s);
  }
  return plastic_work(m_k[pt], xc, xi, 0.5 * m_k[pt] * displacement(pt, s).squaredNorm());
}

// ---------------------------------------------------------------- sliding
void SlidingWada::precompute(int pt, const contact::PairProperties& p) {
  store(m_k, pt, p.k_s);
  m_crit.push_back(p.xi_slide);
  m_p.push_back(fm::SlidingWadaP{p.k_s, -p.k_s, std::pow(p.xi_slide * (1.0 - 1e-12), 2), 0.5 * p.k_s, p.xi_slide});
}

double SlidingWada::update(int pt, const ContactGeometry& g, ContactState& s) const {
  if (!g.flat) {
    // Wada07: shift the pointers by opposite angles, dn1 = -dn2 = -excess / (r1 + r2), so that r1 n1 - r2 n2
    // loses the excess while n1 + n2 (the rolling displacement) is unchanged; for r1 = r2 this is Wada07's
    // "half the excess divided by the radius" (bit for bit: 1/(r + r) = 0.5/r exactly). The older form
    // 0.5 excess / r_i changed the rolling displacement for unequal radii. Renormalise; repeat the (second
    // order) correction until |zeta| = xi_crit to round-off (fm::sliding_wada_slip; the vector groups call it too).
    fm::V3<double> n1 = fm::v3(s.n1), n2 = fm::v3(s.n2);
    bool moved;
    const double work = fm::sliding_wada_slip(m_p[pt], true, g.r1, g.r2, fm::v3(g.n), g.d, n1, n2, moved);
    s.n1 = fm::eig(n1);
    s.n2 = fm::eig(n2);
    return work;
  }
  const double xc = m_crit[pt];
  const Eigen::Vector3d z = displacement(g, s);
  const double zn = z.norm();
  if (zn <= xc) return 0.0;
  // The anchor is a point on the wall: shifting it by the excess gives |zeta| = xi_crit exactly.
  s.anchor += (1.0 - xc / zn) * z;
  return plastic_work(m_k[pt], xc, zn, energy(pt, g, s));
}

// ---------------------------------------------------------------- twisting
void TwistingWada::precompute(int pt, const contact::PairProperties& p) {
  store(m_k, pt, p.k_t);
  m_crit.push_back(p.phi_twist);
  m_p.push_back(fm::TwistingWadaP{-p.k_t, 0.5 * p.k_t, p.phi_twist, p.k_t});
}


// ---------------------------------------------------------------- asperity
void AsperityPd08::precompute(int pt, const contact::PairProperties& p) {
  if (!(p.asperity_epsilon > 0.0)) {
    throw InputError("asperity pd08: asperity_epsilon of the materials", format_number(p.asperity_epsilon) + " J m^-2",
                     "> 0 J m^-2 (calibrate it, e.g. --calibrate-asperity 1.2m/s, or give --asperity-epsilon, "
                     "or use --asperity none)");
  }
  store(m_pair, pt, p);
}

double AsperityPd08::energy(int pt, double E_kin) const {
  if (!(E_kin > 0.0)) return 0.0;
  const auto& p = m_pair[pt];
  return contact::asperity_energy(E_kin, p.asperity_epsilon, p.jkr, p.options.hertz_prefactor);
}

}  // namespace dustcake::nbody
