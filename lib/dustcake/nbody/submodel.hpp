#pragma once
// Contact sub-models of the N-body engine. One sub-model per kind (normal, damping, rolling, sliding,
// twisting, asperity) is chosen at run time from the registry (registry.cpp) by keyword.
//
// Lifecycle (after LAMMPS GRANULAR's gran_sub_mod): construct from the registry -> precompute(pt, pair) for
// every pair type pt (validates and derives the constants from contact::PairProperties, so no formula of
// lib/dustcake/contact is written twice) -> compute(...) per contact and step. Each sub-model declares how
// many doubles of per-contact history it needs (history_size()); the ContactModel assigns the offsets and
// the engine stores the values blindly in Contact::hist.
//
// Conventions: n is the unit vector from grain i to its partner j; the overlap delta > 0 in compression; a
// normal force Fn > 0 is repulsive (the force on j is +Fn n, on i -Fn n). SI units throughout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dustcake/contact/pair.hpp"

namespace dustcake::nbody {

enum class Kind { normal, damping, rolling, sliding, twisting, asperity };
std::string_view to_string(Kind);

/// Most per-contact history doubles all sub-models of one configuration may declare together.
inline constexpr int kMaxHistory = 8;

/// Per-contact state. The contact pointers n1, n2 (Wada et al. 2007) are unit vectors attached to grain i
/// and to the partner j; they are kept in the lab frame and rotated with each grain's angular velocity every
/// step (as in Seizinger's code). Set to +n and -n when the contact forms.
struct ContactState {
  Eigen::Vector3d n1 = Eigen::Vector3d::UnitX();  ///< pointer of grain i [1]
  Eigen::Vector3d n2 = -Eigen::Vector3d::UnitX(); ///< pointer of partner j [1]
  /// Flat walls only: the wall's material point where the sliding spring is anchored, relative to the
  /// wall's reference point (the wall translates, it does not rotate) [m].
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  std::array<double, kMaxHistory> hist{};          ///< sub-model history (offsets from ContactModel)
};

/// Geometry of one contact at the current positions, as seen by the tangential sub-models.
struct ContactGeometry {
  Eigen::Vector3d n;          ///< unit normal from i to j [1]
  double d = 0;               ///< centre distance (flat wall: centre-to-plane distance + 0) [m]
  double r1 = 0, r2 = 0;      ///< radii; r2 = +inf for a flat wall [m]
  bool flat = false;          ///< partner is a flat wall
  Eigen::Vector3d x1;         ///< centre of grain i [m]
  Eigen::Vector3d wall_point; ///< flat wall: current reference point of the wall [m]
  Eigen::Vector3d w1, w2;     ///< angular velocities (partner: 0 for walls) [rad/s]
  Eigen::Vector3d v1 = Eigen::Vector3d::Zero(), v2 = Eigen::Vector3d::Zero();  ///< velocities (wall: its own) [m/s]
  /// Elastic normal force of the contact [N] (> 0 repulsive), set before the plastic updates and forces of
  /// compute_forces (load-dependent caps, jkr/lammps-2021 family); 0 elsewhere.
  double fn = 0;
};

/// Forces and torques from one tangential sub-model (force on j is -F1).
struct TangentialResult {
  Eigen::Vector3d F1 = Eigen::Vector3d::Zero();  ///< force on i [N]
  Eigen::Vector3d M1 = Eigen::Vector3d::Zero();  ///< torque on i [N m]
  Eigen::Vector3d M2 = Eigen::Vector3d::Zero();  ///< torque on j [N m]
};

class SubModel {
 public:
  virtual ~SubModel() = default;
  virtual Kind kind() const = 0;
  virtual std::string_view keyword() const = 0;
  /// Doubles of per-contact history this sub-model needs.
  virtual int history_size() const { return 0; }
  /// Offset of this sub-model's history in ContactState::hist (set by ContactModel).
  void set_history_offset(int off) { m_offset = off; }
  int history_offset() const { return m_offset; }
  /// Validate and precompute the constants of pair type `pt` (called for pt = 0, 1, 2, ... in order).
  virtual void precompute(int pt, const contact::PairProperties& pair) = 0;
  /// Initialise the history of a newly formed contact.
  virtual void init_contact(ContactState&) const {}

 protected:
  int m_offset = 0;
};

/// Normal elastic force with hysteresis: the contact forms at delta >= onset_overlap() and breaks at
/// delta < rupture_overlap().
class NormalModel : public SubModel {
 public:
  Kind kind() const override { return Kind::normal; }
  virtual double onset_overlap(int pt) const = 0;
  virtual double rupture_overlap(int pt) const = 0;
  /// Contact radius a(delta) [m] and force Fn(delta) [N] on the stable branch (delta >= rupture_overlap).
  virtual void evaluate(int pt, double delta, double& a, double& Fn) const = 0;
  /// evaluate() for the contact with state `s`: a model may keep a warm start for its solver in its history
  /// (history_size() doubles at history_offset(); zeros = none yet) and update it. The same a and Fn as
  /// evaluate() to round-off. Default: evaluate().
  virtual void evaluate_contact(int pt, double delta, double& a, double& Fn, ContactState& s) const {
    (void)s;
    evaluate(pt, delta, a, Fn);
  }
  /// Whether last_evaluation() gives a and Fn of the contact's last evaluate_contact() bitwise from its state
  /// alone (the history the model keeps); then the engine does not store them every step. Default: no.
  virtual bool evaluation_in_history() const { return false; }
  /// a and Fn of the last evaluate_contact() of a contact of pair type pt with state s (only where
  /// evaluation_in_history()).
  virtual void last_evaluation(int pt, const ContactState& s, double& a, double& Fn) const {
    (void)pt;
    (void)s;
    a = Fn = 0.0;
  }
  /// Elastic energy U(delta) [J] (zero for a = 0), so that dU/d delta = Fn.
  virtual double energy(int pt, double delta) const = 0;
  /// Equilibrium overlap (Fn = 0) [m], and the stiffness there [N/m] (for the time step).
  virtual double equilibrium_overlap(int pt) const = 0;
  virtual double stiffness(int pt) const = 0;
};

/// Normal dissipative force Fn_d(delta, d delta/dt, a) [N]; dissipated power Fn_d * d delta/dt >= 0.
class DampingModel : public SubModel {
 public:
  Kind kind() const override { return Kind::damping; }
  virtual double force(int pt, double ddelta_dt, double a) const = 0;
  virtual bool active() const { return true; }
};

/// Rolling, sliding or twisting spring with an inelastic (pointer-update) limit.
/// Velocities (g.v1, g.v2, and g.w1, g.w2) may enter only through advance(): plastic_update() and compute()
/// see the pointers, the history and the geometry at the current positions. (The engine relies on it: a rupture
/// in the step changes the velocities of its grains after their other contacts were evaluated, and only the
/// damping force of those contacts is re-evaluated.)
class TangentialModel : public SubModel {
 public:
  /// Inelastic update beyond the critical displacement (modifies the state); returns the energy
  /// dissipated [J]: k x_crit (|x| - x_crit), the work of the capped spring force over the slip.
  virtual double plastic_update(int pt, const ContactGeometry& g, ContactState& s) const = 0;
  /// Forces and torques at the current state, added into `out`.
  virtual void compute(int pt, const ContactGeometry& g, const ContactState& s, TangentialResult& out) const = 0;
  /// Spring energy [J].
  virtual double energy(int pt, const ContactGeometry& g, const ContactState& s) const = 0;
  /// Whether energy() reads only the pair type and the state, never the geometry: the engine then forms the
  /// energy of the last evaluation when it is read instead of storing it every step. Default: no.
  virtual bool energy_of_state() const { return false; }
  /// Advance history that integrates rates (twisting angle) by dt; default: nothing.
  virtual void advance(const ContactGeometry&, ContactState&, double /*dt*/) const {}
  /// Effective stiffness and mass factor for the time step: returns k [N/m] of the fastest mode (0: none).
  virtual double stiffness(int /*pt*/) const { return 0.0; }
  virtual bool active() const { return true; }
  /// The rotation angle the sub-model stores for a contact (Wada twisting: the twisting angle, written into
  /// aggregate snapshots as contact_twist) [rad]; 0 for sub-models that keep none.
  virtual double angle(const ContactState&) const { return 0.0; }
};

/// Energy removed at contact formation from the pair's relative normal kinetic energy.
class AsperityModel : public SubModel {
 public:
  Kind kind() const override { return Kind::asperity; }
  /// Energy to remove for an impact with relative normal kinetic energy E_kin [J] (the caller caps it).
  virtual double energy(int pt, double E_kin) const = 0;
  virtual bool active() const { return true; }
};

}  // namespace dustcake::nbody
