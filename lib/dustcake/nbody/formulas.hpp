#pragma once
// The per-contact, per-step formulas of the sub-models (models.hpp, models_lammps.hpp), written once as
// templates over the number type: double (the sub-model classes' methods, i.e. the generic path) and four lanes
// (simd::Vd4, the engine's vectorised kernels in kernels.cpp). Same source, same operation order, lane-wise IEEE
// operations: each lane gives bitwise the double result. The equations and their sources are documented at
// the sub-model classes; here only what the code does.
#include <Eigen/Core>
#include <cmath>

#include "dustcake/nbody/simd.hpp"

namespace dustcake::nbody::fm {

using simd::cst;
using simd::sel;
using simd::vabs;
using simd::vsqrt;

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
DUSTCAKE_INLINE V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
DUSTCAKE_INLINE V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
DUSTCAKE_INLINE V3<T> operator-(const V3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T, class S>
DUSTCAKE_INLINE V3<T> operator*(const V3<T>& a, const S& s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
DUSTCAKE_INLINE T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
DUSTCAKE_INLINE T norm2(const V3<T>& a) {
  return dot(a, a);
}
template <class T>
DUSTCAKE_INLINE V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class M, class T>
DUSTCAKE_INLINE V3<T> sel3(const M& m, const V3<T>& a, const V3<T>& b) {
  return {sel(m, a.x, b.x), sel(m, a.y, b.y), sel(m, a.z, b.z)};
}
DUSTCAKE_INLINE V3<double> v3(const Eigen::Vector3d& e) { return {e.x(), e.y(), e.z()}; }
DUSTCAKE_INLINE Eigen::Vector3d eig(const V3<double>& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

// ----------------------------------------------------------------------------------------- geometry
/// Minimum image of one component for |d| < 1.5 L (positions are kept wrapped into the box, so |d| < L).
template <class T>
DUSTCAKE_INLINE T min_image(T d, double L) {
  const double h = 0.5 * L;
  return sel(d > h, d - L, sel(d < -h, d + L, d));
}
/// Distance and unit normal of a separation.
template <class T>
DUSTCAKE_INLINE void normal_of(const V3<T>& dx, T& d, V3<T>& n) {
  d = vsqrt(norm2(dx));
  n = dx * (1.0 / d);
}
/// A unit vector turned by the unit quaternion (w, qv) and brought back to unit length by one Newton step of
/// 1/sqrt (the turn keeps |v| = 1 to a few ulp, so the step removes the round-off of every turn).
template <class T>
DUSTCAKE_INLINE V3<T> turn(const T& w, const V3<T>& qv, const V3<T>& v) {
  const V3<T> t = cross(qv, v) * 2.0;
  const V3<T> r = (v + t * w) + cross(qv, t);
  return r * (1.5 - 0.5 * norm2(r));
}
/// The rotation of one step of a grain spinning at w, as the quaternion (c, sh t) of the rotation vector
/// t = w dt: c = cos(|t|/2), sh = sin(|t|/2)/|t|. For |t| < 1e-2 (all but the fastest spins) from their series
/// in y = |t|^2/4, truncated where the next term is below 1e-29: no square root, no sine. Lanes beyond are set
/// in `big` (and get the series' value: the caller takes the exact path for them).
template <class T, class M>
DUSTCAKE_INLINE void step_rotation_series(const V3<T>& w, double dt, T& c, V3<T>& qv, M& big) {
  const V3<T> t = w * dt;
  const T t2 = norm2(t);
  big = !(t2 < 1e-4);
  const T y = 0.25 * t2;
  c = 1.0 - 0.5 * y * (1.0 - y / 12.0 * (1.0 - y / 30.0 * (1.0 - y / 56.0)));
  const T sh = 0.5 * (1.0 - y / 6.0 * (1.0 - y / 20.0 * (1.0 - y / 42.0 * (1.0 - y / 72.0))));
  qv = t * sh;
}
/// step_rotation_series for one grain, with the exact sine and cosine beyond the series' range.
DUSTCAKE_INLINE void step_rotation(const V3<double>& w, double dt, double& c, V3<double>& qv) {
  bool big;
  step_rotation_series(w, dt, c, qv, big);
  if (big) {
    const V3<double> t = w * dt;
    const double a = vsqrt(norm2(t));
    c = std::cos(0.5 * a);
    qv = t * (std::sin(0.5 * a) / a);
  }
}
/// v turned with a grain spinning at w for one step dt.
DUSTCAKE_INLINE V3<double> turn_spin(const V3<double>& w, double dt, const V3<double>& v) {
  double c;
  V3<double> qv;
  step_rotation(w, dt, c, qv);
  return turn(c, qv, v);
}

/// Eigen's normalized(): v / |v| with one division per component, v itself for v = 0 (the same bits).
template <class T>
DUSTCAKE_INLINE V3<T> normalized(const V3<T>& v) {
  const T z = norm2(v);
  const T q = vsqrt(z);
  return sel3(z > 0.0, V3<T>{v.x / q, v.y / q, v.z / q}, v);
}

// ----------------------------------------------------------------------------------------- wada springs
/// Energy booked for capping |x| > x_crit at x_crit (models.hpp: plastic_work).
template <class T>
DUSTCAKE_INLINE T capped_work(double k, const T& x_crit, const T& x) {
  const T E_crit = 0.5 * k * x_crit * x_crit;
  return k * x_crit * (x - x_crit) + (E_crit - E_crit);
}
/// Energy booked for an inelastic update from |x| > x_crit to a spring energy E_after (models.hpp: plastic_work,
/// the equation and why).
template <class T>
DUSTCAKE_INLINE T plastic_work(double k, double x_crit, const T& x, const T& E_after) {
  const double E_crit = 0.5 * k * x_crit * x_crit;
  return k * x_crit * (x - x_crit) + (E_crit - E_after);
}

struct RollingWadaP {
  double mkR2;   ///< -k_r R^2
  double c4R2;   ///< (2R)^2
  double crit2;  ///< (xi_crit (1 - 1e-12))^2
  double half_k, R;
  double k, xc;  ///< k_r, xi_crit
};
/// Whether the pointers may be beyond xi_crit (then the exact test and the update follow).
template <class T>
DUSTCAKE_INLINE auto rolling_wada_may_slip(const RollingWadaP& p, const V3<T>& n1, const V3<T>& n2) {
  const V3<T> u = (n1 + n2) * 0.5;
  return !(p.c4R2 * norm2(u) < p.crit2);
}
template <class T>
DUSTCAKE_INLINE V3<T> rolling_wada_torque(const RollingWadaP& p, const V3<T>& n1, const V3<T>& n2) {
  return cross(n1, n2) * p.mkR2;  // M1 = -M2
}
template <class T>
DUSTCAKE_INLINE T rolling_wada_energy(const RollingWadaP& p, const V3<T>& n1, const V3<T>& n2) {
  return p.half_k * norm2((n1 + n2) * p.R);
}
/// Wada07's inelastic rolling update for equal radii (appendix; RollingWada::update, models.cpp, and the vector
/// groups of kernels.cpp): with u = (n1 + n2)/2 and w = (n1 - n2)/2 (u perpendicular to w) and |xi| = 2R|u| beyond
/// xi_crit, u is scaled to |u| = xi_crit / 2R and w to keep the pointers unit vectors, n1 = u + w, n2 = u - w,
/// renormalised. Only where `active` (the caller's may-slip test); `moved` is set where the pointers changed
/// (|xi| > xi_crit and n1 != n2). Returns the booked work (plastic_work), 0 where nothing moved.
template <class T, class M>
DUSTCAKE_INLINE T rolling_wada_slip(const RollingWadaP& p, const M& active, V3<T>& n1, V3<T>& n2, M& moved) {
  const V3<T> u = (n1 + n2) * 0.5;  // xi = 2 R u
  const T xi = 2.0 * p.R * vsqrt(norm2(u));
  V3<T> w = (n1 - n2) * 0.5;
  const T wn = vsqrt(norm2(w));
  // (wn = 0: n1 == n2, xi = 2R, only possible for xi_crit >= 2R: no finite update)
  moved = active & !(xi <= p.xc) & (wn > 0.0);
  const V3<T> u_new = u * (p.xc / xi);
  const T v = 1.0 - norm2(u_new);
  const T w_len = vsqrt(sel(v > 0.0, v, cst<T>(0.0)));  // sqrt(max(0, v))
  w = w * (w_len / wn);
  n1 = sel3(moved, normalized(u_new + w), n1);
  n2 = sel3(moved, normalized(u_new - w), n2);
  const T E_after = 0.5 * p.k * norm2((n1 + n2) * p.R);
  return sel(moved, plastic_work(p.k, p.xc, xi, E_after), cst<T>(0.0));
}

struct SlidingWadaP {
  double k, mk, crit2, half_k;
  double xc;  ///< xi_s,crit
};
/// zeta = s - (s.n) n, s = r1 n1 - r2 n2, and the lever s.n/d (sphere-sphere).
template <class T>
DUSTCAKE_INLINE V3<T> sliding_wada_zeta(const V3<T>& n1, const V3<T>& n2, const T& r1, const T& r2, const V3<T>& n, const T& d,
                               T* lever) {
  const V3<T> sv = n1 * r1 - n2 * r2;
  const T sn = dot(sv, n);
  if (lever) *lever = sn / d;
  return sv - n * sn;
}
template <class T>
DUSTCAKE_INLINE auto sliding_wada_may_slip(const SlidingWadaP& p, const V3<T>& z) {
  return !(norm2(z) < p.crit2);
}
/// Adds F1, M1, M2 of the sliding spring.
template <class T>
DUSTCAKE_INLINE void sliding_wada_forces(const SlidingWadaP& p, const V3<T>& z, const T& lever, const V3<T>& n1, const V3<T>& n2,
                                const T& r1, const T& r2, V3<T>& F1, V3<T>& M1, V3<T>& M2) {
  F1 = F1 + z * (p.mk * lever);
  M1 = M1 + cross(n1, z) * (p.mk * r1);
  M2 = M2 + cross(n2, z) * (p.k * r2);
}
template <class T>
DUSTCAKE_INLINE T sliding_wada_energy(const SlidingWadaP& p, const V3<T>& z) {
  return p.half_k * norm2(z);
}
/// Wada07's inelastic sliding update between two spheres (SlidingWada::update, models.cpp, and the vector groups):
/// where |zeta| > xi_s,crit the pointers are shifted by opposite angles, dn1 = -dn2 = -excess / (r1 + r2), and
/// renormalised; the (second order) correction is repeated until |zeta| = xi_s,crit to round-off (at most 8 times).
/// Only where `active`; `moved` is set where |zeta| > xi_s,crit. Returns the booked work, 0 where nothing moved.
template <class T, class M>
DUSTCAKE_INLINE T sliding_wada_slip(const SlidingWadaP& p, const M& active, const T& r1, const T& r2, const V3<T>& n,
                                    const T& d, V3<T>& n1, V3<T>& n2, M& moved) {
  V3<T> z = sliding_wada_zeta(n1, n2, r1, r2, n, d, static_cast<T*>(nullptr));
  const T zn = vsqrt(norm2(z));
  moved = active & !(zn <= p.xc);
  const T inv_sum = 1.0 / (r1 + r2);
  M go = moved;
  for (int it = 0; it < 8; ++it) {
    const T x = vsqrt(norm2(z));
    go = go & !(vabs(x - p.xc) <= 1e-13 * p.xc);
    if (!simd::any(go)) break;
    const V3<T> excess = z * (1.0 - p.xc / x);
    n1 = sel3(go, normalized(n1 - excess * inv_sum), n1);
    n2 = sel3(go, normalized(n2 + excess * inv_sum), n2);
    z = sliding_wada_zeta(n1, n2, r1, r2, n, d, static_cast<T*>(nullptr));
  }
  return sel(moved, plastic_work(p.k, p.xc, zn, sliding_wada_energy(p, z)), cst<T>(0.0));
}

struct TwistingWadaP {
  double mk, half_k, crit;
  double k;  ///< k_t
};
template <class T>
DUSTCAKE_INLINE T twist_rate_dt(const V3<T>& w1, const V3<T>& w2, const V3<T>& n, double dt) {
  return dot(w1 - w2, n) * dt;
}
template <class T>
DUSTCAKE_INLINE auto twisting_wada_may_slip(const TwistingWadaP& p, const T& phi) {
  return !(vabs(phi) <= p.crit);
}
template <class T>
DUSTCAKE_INLINE V3<T> twisting_wada_torque(const TwistingWadaP& p, const T& phi, const V3<T>& n) {
  return n * (p.mk * phi);  // M1 = -M2
}
template <class T>
DUSTCAKE_INLINE T twisting_energy(double half_k, const T& phi) {
  return half_k * phi * phi;
}
/// The inelastic twisting update: |phi| capped at phi_crit (sign kept) where `active` (the may-slip test); returns
/// the booked work, 0 elsewhere.
DUSTCAKE_INLINE double copysign_of(double x, double s) { return std::copysign(x, s); }
DUSTCAKE_INLINE simd::Vd4 copysign_of(double x, const simd::Vd4& s) {
  typedef std::int64_t I4 __attribute__((vector_size(32)));
  const I4 sign = reinterpret_cast<I4>(s) & I4{INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN};
  return reinterpret_cast<simd::Vd4>(sign | reinterpret_cast<I4>(simd::splat(std::abs(x))));
}
template <class T, class M>
DUSTCAKE_INLINE T twisting_wada_slip(const TwistingWadaP& p, const M& active, T& phi) {
  const T x = vabs(phi);
  phi = sel(active, copysign_of(p.crit, phi), phi);
  return sel(active, plastic_work(p.k, p.crit, x, cst<T>(0.5 * p.k * p.crit * p.crit)), cst<T>(0.0));
}

// ----------------------------------------------------------------------------------------- LAMMPS 2021 springs
/// LAMMPS's frame update: the history projected into the tangent plane and rescaled to its length.
template <class T>
DUSTCAKE_INLINE V3<T> project_rescale(const V3<T>& h, const V3<T>& n) {
  const T mag = vsqrt(norm2(h));
  const V3<T> p = h - n * dot(h, n);
  const T pm = vsqrt(norm2(p));
  const V3<T> zero{cst<T>(0.0), cst<T>(0.0), cst<T>(0.0)};
  const V3<T> r = sel3(pm > 0.0, p * (mag / sel(pm > 0.0, pm, cst<T>(1.0))), zero);
  return sel3(mag > 0.0, r, h);
}
struct CapP {
  double k, mu, Fc2, mk, half_k, inv_k;  ///< spring constant, friction coefficient, 2 Fc, -k, k/2, 1/k
};
/// Caps |k h| at mu |F_ne + 2 Fc|: rescales h, returns the booked work (0 below the cap).
template <class T>
DUSTCAKE_INLINE T cap_history(const CapP& p, V3<T>& h, const T& fn) {
  const T F_cap = p.mu * vabs(fn + p.Fc2);
  const T h2 = norm2(h);
  // Where k^2 |h|^2 < F_cap^2 (1 - 1e-9) in every lane (and F_cap^2 far above the subnormals), the exact test
  // below, k sqrt(|h|^2) > F_cap, is false in every lane whatever the rounding of the sqrt and the products (a few
  // ulp against the 5e-10 margin): h stays and the work is +0, as the full path gives them, without its sqrt and
  // division. NaN and overflow fail the pre-test and take the full path.
  const T lhs = (p.k * p.k) * h2, rhs = (F_cap * F_cap) * (1.0 - 1e-9);
  if (simd::all((lhs < rhs) & (rhs >= 1e-290))) return cst<T>(0.0);
  const T x = vsqrt(h2);
  const T xc = F_cap * p.inv_k;
  const auto over = p.k * x > F_cap;
  const T f = xc / sel(over, x, cst<T>(1.0));
  h = sel3(over, h * f, h);
  return sel(over, capped_work(p.k, xc, x), cst<T>(0.0));
}
template <class T>
DUSTCAKE_INLINE T cap_scalar(const CapP& p, T& phi, const T& fn) {
  const T F_cap = p.mu * vabs(fn + p.Fc2);
  const T x = vabs(phi);
  const auto over = p.k * x > F_cap;
  if (!simd::any(over)) return cst<T>(0.0);  // phi stays, the work is +0 (the selects below), no division
  const T xc = F_cap * p.inv_k;
  phi = sel(over, phi * (xc / sel(over, x, cst<T>(1.0))), phi);
  return sel(over, capped_work(p.k, xc, x), cst<T>(0.0));
}
/// sds rolling: history advance and torque (M1 = -M2).
template <class T>
DUSTCAKE_INLINE V3<T> rolling_sds_advance(const V3<T>& h, const V3<T>& w1, const V3<T>& w2, const V3<T>& n, const T& Reff,
                                 double dt) {
  return project_rescale(h, n) + cross(w1 - w2, -n) * Reff * dt;
}
template <class T>
DUSTCAKE_INLINE V3<T> rolling_sds_torque(const CapP& p, double R, const V3<T>& h, const V3<T>& n) {
  return cross(-n, h * p.mk) * R;
}
/// linear_history sliding: history advance and forces.
template <class T>
DUSTCAKE_INLINE V3<T> sliding_lh_advance(const V3<T>& h, const V3<T>& v1, const V3<T>& v2, const V3<T>& w1, const V3<T>& w2,
                                const T& r1, const T& r2, const V3<T>& n, double dt) {
  const V3<T> hp = project_rescale(h, n);
  const V3<T> wr = w1 * r1 + w2 * r2;
  const V3<T> v0 = v1 - v2;
  const V3<T> v = v0 - n * dot(v0, n);
  return hp + (v + cross(wr, n)) * dt;
}
template <class T>
DUSTCAKE_INLINE void sliding_lh_forces(const CapP& p, const V3<T>& h, const T& r1, const T& r2, const T& d, const V3<T>& n,
                              V3<T>& F1, V3<T>& M1, V3<T>& M2) {
  const V3<T> F = h * p.mk;
  const T delta = r1 + r2 - d;
  const V3<T> nF = cross(n, F);
  F1 = F1 + F;
  M1 = M1 + nF * (r1 - 0.5 * delta);
  M2 = M2 + nF * (r2 - 0.5 * delta);
}
/// sds twisting: torque on i (M2 = -M1).
template <class T>
DUSTCAKE_INLINE V3<T> twisting_sds_torque(const CapP& p, const T& phi, const V3<T>& n) {
  return (-n) * (p.mk * phi);
}

}  // namespace dustcake::nbody::fm
