// The engine's contact pass (kernels.hpp): one function template over the sub-model types, instantiated for the
// generic path (base classes, virtual calls) and for the registry's specialised combinations (final classes,
// devirtualised and inlined). Per contact it does what System::step's contact phase needs:
//   1. the geometry at the new positions (minimum image in a periodic box); a contact beyond its rupture
//      overlap is only flagged, and left as it was, for the serial event phase (System::process_events);
//   2. the contact pointers turned with each grain's rotation of the step (a unit quaternion per grain, so no
//      sine per contact), the sub-model histories advanced;
//   3. the normal force (warm-started a(delta)), damping, inelastic updates, spring forces and energies,
//      stored per contact for the per-grain reduction and the events.
// Contacts are processed in fixed blocks (the dissipation is summed per block), candidates and wall grains are
// checked for onsets in the same parallel region.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dustcake/core/error.hpp"
#include "dustcake/nbody/kernels.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/models_lammps.hpp"
#include "dustcake/nbody/omp.hpp"
#include "dustcake/nbody/system.hpp"

namespace dustcake::nbody {

template <class NM, class DM, class RM, class SM, class TM>
struct ModelSet {
  using Normal = NM;
  using Damping = DM;
  using Rolling = RM;
  using Sliding = SM;
  using Twisting = TM;
};

namespace {
constexpr std::size_t kBlock = 256;  // as in system.cpp
// Below this much work (contacts + candidates/4) the pass runs on one thread.
constexpr std::size_t kPassParallelMin = 2048;
constexpr double kInf = std::numeric_limits<double>::infinity();

// v turned by the unit quaternion q = (w, x, y, z): v + w t + q_v x t with t = 2 q_v x v; then brought back
// to unit length by one Newton step of 1/sqrt (the rotation keeps |v| = 1 to a few ulp).
inline Eigen::Vector3d turn(const Eigen::Vector4d& q, const Eigen::Vector3d& v) {
  const Eigen::Vector3d qv(q[1], q[2], q[3]);
  const Eigen::Vector3d t = 2.0 * qv.cross(v);
  const Eigen::Vector3d r = v + q[0] * t + qv.cross(t);
  return r * (1.5 - 0.5 * r.squaredNorm());
}
}  // namespace

template <class Set>
struct ContactKernel {
  using NM = typename Set::Normal;
  using DM = typename Set::Damping;
  using RM = typename Set::Rolling;
  using SM = typename Set::Sliding;
  using TM = typename Set::Twisting;
  struct Models {
    const NM& nm;
    const DM& dm;
    const RM& rm;
    const SM& sm;
    const TM& tm;
  };
  static Models models(const System& S) {
    // The types were checked by dynamic_cast when the kernel was chosen (select_kernel).
    return Models{static_cast<const NM&>(S.m_model.normal()), static_cast<const DM&>(S.m_model.damping()),
                  static_cast<const RM&>(S.m_model.rolling()), static_cast<const SM&>(S.m_model.sliding()),
                  static_cast<const TM&>(S.m_model.twisting())};
  }
  enum Mode { pass, forces, advance_only };

  /// One contact. pass: flags (te) and returns false for a contact beyond rupture, else turns, advances and
  /// evaluates it; forces: evaluates at the current state; advance_only: turns and advances.
  static inline bool eval(System& S, const Models& m, std::size_t k, Mode mode, System::ThreadEvents* te) {
    System::HotContact& h = S.m_hc[k];
    const int i = h.i, j = h.j, pt = h.pt;
    ContactGeometry g;
    g.r1 = S.m_r[i];
    g.x1 = S.m_x[i];
    g.w1 = S.m_w[i];
    g.v1 = S.m_v[i];
    double delta;
    if (j < 0) {
      const Wall& W = S.m_walls[static_cast<std::size_t>(-1 - j)];
      g.flat = true;
      g.r2 = kInf;
      g.n = -W.normal;
      g.wall_point = W.point(S.m_t);
      g.d = (g.x1 - g.wall_point).dot(W.normal);
      g.w2.setZero();
      g.v2 = W.velocity;
      delta = g.r1 - g.d;
    } else {
      const Eigen::Vector3d dx = S.m_box.min_image(S.m_x[j] - g.x1);
      g.d = dx.norm();
      g.n = dx / g.d;
      g.r2 = S.m_r[j];
      g.w2 = S.m_w[j];
      g.v2 = S.m_v[j];
      g.wall_point.setZero();
      delta = g.r1 + g.r2 - g.d;
    }
    const double rupt = S.m_rupt[pt];
    if (mode == pass) {
      const double sc = delta - rupt;
      if (sc < 0.0) {
        te->rupt.emplace_back(static_cast<int>(k), sc);
        return false;
      }
    }
    const std::size_t H = static_cast<std::size_t>(S.m_H);
    double* hist = S.m_hist.data() + k * H;
    ContactState s;
    s.n1 = h.n1;
    s.n2 = h.n2;
    if (j < 0) s.anchor = S.m_anchor[k];
    for (std::size_t q = 0; q < H; ++q) s.hist[q] = hist[q];
    if (mode != forces) {
      s.n1 = turn(S.m_q[i], s.n1);
      if (j >= 0) s.n2 = turn(S.m_q[j], s.n2);
      m.rm.advance(g, s, S.m_dt);
      m.sm.advance(g, s, S.m_dt);
      m.tm.advance(g, s, S.m_dt);
    }
    if (mode != advance_only) {
      System::ContactCache& cc = S.m_cc[k];
      cc.delta = delta;
      double a, fn;
      m.nm.evaluate_contact(pt, std::max(delta, rupt), a, fn, s);
      g.fn = fn;
      const double ddelta_dt = -(g.v2 - g.v1).dot(g.n);
      const double fd = m.dm.force(pt, ddelta_dt, a);
      // Inelastic pointer updates first, so the springs act at (at most) the critical displacement. A pointer
      // update of one spring can change the energy of another one that shares the pointers (rolling and
      // sliding, for unequal radii); that change is booked to the channel of the update, so the sum closes.
      double d_roll, d_slide;
      {
        const ContactState before = s;
        d_roll = m.rm.plastic_update(pt, g, s);
        if (d_roll != 0.0) d_roll -= m.sm.energy(pt, g, s) - m.sm.energy(pt, g, before);
      }
      {
        const ContactState before = s;
        d_slide = m.sm.plastic_update(pt, g, s);
        if (d_slide != 0.0) d_slide -= m.rm.energy(pt, g, s) - m.rm.energy(pt, g, before);
      }
      const double d_twist = m.tm.plastic_update(pt, g, s);
      TangentialResult t;
      m.rm.compute(pt, g, s, t);
      m.sm.compute(pt, g, s, t);
      m.tm.compute(pt, g, s, t);
      System::ContactOut& o = S.m_out[k];
      o.F1 = -(fn + fd) * g.n + t.F1;
      o.M1 = t.M1;
      o.M2 = t.M2;
      cc.fn_el = fn;
      cc.a = a;
      cc.fn_damp = fd;
      cc.p_damp = fd * ddelta_dt;
      cc.Ft = t.F1;
      cc.d_roll = d_roll;
      cc.d_slide = d_slide;
      cc.d_twist = d_twist;
      cc.u_roll = m.rm.active() ? m.rm.energy(pt, g, s) : 0.0;
      cc.u_slide = m.sm.active() ? m.sm.energy(pt, g, s) : 0.0;
      cc.u_twist = m.tm.active() ? m.tm.energy(pt, g, s) : 0.0;
    }
    h.n1 = s.n1;
    h.n2 = s.n2;
    if (j < 0) S.m_anchor[k] = s.anchor;
    for (std::size_t q = 0; q < H; ++q) hist[q] = s.hist[q];
    return true;
  }

  static void eval_one(System& S, std::size_t k, int what) {
    eval(S, models(S), k, what == System::kEvalAdvance ? advance_only : forces, nullptr);
  }

  static void run(System& S, double dtw) {
    const Models m = models(S);
    const bool moving = dtw > 0.0;
    const std::size_t nc = S.m_hc.size();
    const long nb = static_cast<long>((nc + kBlock - 1) / kBlock);
    S.m_bsum.resize(static_cast<std::size_t>(nb));
    const long ncand = moving ? static_cast<long>(S.m_cand.size()) : 0;
    const long n = moving && !S.m_walls.empty() ? static_cast<long>(S.size()) : 0;
    const int nw = static_cast<int>(S.m_walls.size());
    const int T = team_size(nc + static_cast<std::size_t>(ncand) / 4 + static_cast<std::size_t>(n) / 8, kPassParallelMin);
    S.m_tev.resize(static_cast<std::size_t>(T));
    for (auto& te : S.m_tev) {
      te.rupt.clear();
      te.onset.clear();
      te.wall_onset.clear();
    }
    const Mode mode = moving ? pass : forces;
    const double skin = S.m_skin;
    team(T, [&](int t, int nt) {
      System::ThreadEvents& te = S.m_tev[static_cast<std::size_t>(t)];
      const auto [bb, eb] = slice(static_cast<std::size_t>(nb), t, nt);
      for (std::size_t b = bb; b < eb; ++b) {
        System::BlockSum bs;
        const std::size_t k1 = std::min(nc, (b + 1) * kBlock);
        for (std::size_t k = b * kBlock; k < k1; ++k) {
          if (!eval(S, m, k, mode, &te)) continue;
          const System::ContactCache& cc = S.m_cc[k];
          bs.roll += cc.d_roll;
          bs.slide += cc.d_slide;
          bs.twist += cc.d_twist;
          bs.damp += cc.p_damp * dtw;
        }
        S.m_bsum[b] = bs;
      }
      // Onsets: candidate pairs not in contact whose overlap reaches the onset overlap.
      const auto [cb, ce] = slice(static_cast<std::size_t>(ncand), t, nt);
      for (std::size_t c = cb; c < ce; ++c) {
        if (S.m_cand_in_contact[c]) continue;
        const auto [i, j] = S.m_cand[c];
        const double delta = S.m_r[i] + S.m_r[j] - S.m_box.min_image(S.m_x[j] - S.m_x[i]).norm();
        if (delta < -skin) continue;
        if (delta < S.m_onset[S.m_cand_pt[c]]) continue;
        te.onset.push_back(static_cast<int>(c));
      }
      const auto [gb, ge] = slice(static_cast<std::size_t>(n), t, nt);
      for (int w = 0; w < nw; ++w) {
        const Wall& W = S.m_walls[static_cast<std::size_t>(w)];
        const Eigen::Vector3d p = W.point(S.m_t);
        const auto& in = S.m_wall_in_contact[static_cast<std::size_t>(w)];
        for (std::size_t i = gb; i < ge; ++i) {
          if (in[i]) continue;
          const double delta = S.m_r[i] - (S.m_x[i] - p).dot(W.normal);
          if (delta < -skin) continue;
          te.wall_onset.emplace_back(w, static_cast<int>(i));
        }
      }
    });
    // Wall onsets still need their pair type's onset overlap (serial: it may create the pair type).
    for (auto& te : S.m_tev) {
      auto& v = te.wall_onset;
      v.erase(std::remove_if(v.begin(), v.end(),
                             [&](const std::pair<int, int>& wi) {
                               const Wall& W = S.m_walls[static_cast<std::size_t>(wi.first)];
                               const double delta = S.m_r[wi.second] - (S.m_x[wi.second] - W.point(S.m_t)).dot(W.normal);
                               return delta < S.m_onset[S.wall_pair_type(wi.second, wi.first)];
                             }),
              v.end());
    }
    S.m_bsum_valid = true;
  }
};

using GenericSet = ModelSet<NormalModel, DampingModel, TangentialModel, TangentialModel, TangentialModel>;
using JkrWadaSet = ModelSet<NormalJkr, DampingNone, RollingWada, SlidingWada, TwistingWada>;
using JkrPd08WadaSet = ModelSet<NormalJkr, DampingPd08, RollingWada, SlidingWada, TwistingWada>;
using Lammps2021Set = ModelSet<NormalJkrLammps, DampingPd08, RollingSds, SlidingLinearHistory, TwistingSds>;

namespace {
template <class Set>
bool matches(const ContactModel& m) {
  return dynamic_cast<const typename Set::Normal*>(&m.normal()) && dynamic_cast<const typename Set::Damping*>(&m.damping()) &&
         dynamic_cast<const typename Set::Rolling*>(&m.rolling()) &&
         dynamic_cast<const typename Set::Sliding*>(&m.sliding()) &&
         dynamic_cast<const typename Set::Twisting*>(&m.twisting());
}
}  // namespace

void System::select_kernel() {
  m_kernel = m_opt.generic_kernel ? ForceKernel::generic : nbody::force_kernel(m_model.config());
  auto use = [&](auto set) {
    using Set = decltype(set);
    if (!matches<Set>(m_model)) return false;
    m_pass_fn = &ContactKernel<Set>::run;
    m_eval_fn = &ContactKernel<Set>::eval_one;
    return true;
  };
  bool ok = false;
  switch (m_kernel) {
    case ForceKernel::jkr_wada: ok = use(JkrWadaSet{}); break;
    case ForceKernel::jkr_pd08_wada: ok = use(JkrPd08WadaSet{}); break;
    case ForceKernel::lammps_2021: ok = use(Lammps2021Set{}); break;
    case ForceKernel::generic: break;
  }
  if (!ok) {  // the generic path (also if a registry row and the kernel table ever disagreed)
    m_kernel = ForceKernel::generic;
    m_pass_fn = &ContactKernel<GenericSet>::run;
    m_eval_fn = &ContactKernel<GenericSet>::eval_one;
  }
}

void System::contact_pass(double dt_weight) { m_pass_fn(*this, dt_weight); }

}  // namespace dustcake::nbody
