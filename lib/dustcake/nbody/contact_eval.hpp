#pragma once
// One contact of the engine's contact pass for a host that keeps its own contacts (the LAMMPS pair style,
// lammps/DUSTCAKE/pair_dustcake.cpp): the per-contact code of ContactKernel<Set> (kernels.cpp) — the history
// advance, and the normal force, damping, inelastic updates, spring forces and energies —, instantiated with
// the sub-model types of the registry's kernel table for the model (force_kernel()), or with the base classes
// (the generic path) for any other combination. The same code as the engine's pass, so the same numbers bit
// for bit; the host does the geometry, the pointer turns and the events itself.
#include <Eigen/Core>

#include "dustcake/nbody/kernels.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

/// What the evaluation of one contact gives (the fields ContactKernel<Set>::eval stores in the ContactStore).
struct ContactEval {
  Eigen::Vector3d F1;  ///< force on grain 1: -(fn + fd) n + the tangential force [N]
  TangentialResult t;  ///< tangential force on grain 1, torques on grains 1 and 2
  double a = 0, fn = 0, fd = 0, pd = 0;      ///< contact radius, elastic normal and damping force, damping power
  double d_roll = 0, d_slide = 0, d_twist = 0;  ///< energy dissipated by the inelastic updates [J]
  double u_roll = 0, u_slide = 0, u_twist = 0;  ///< spring energies after the step (0 for inactive springs) [J]
};

/// The per-contact functions for one ContactModel (which must outlive its use of them).
struct ContactFunctions {
  ForceKernel kernel = ForceKernel::generic;  ///< the specialised kernel the functions are, or generic
  /// Advances the sub-model histories of a contact (after its pointers were turned): rolling, sliding, twisting.
  void (*advance)(const ContactModel&, const ContactGeometry&, ContactState&, double dt) = nullptr;
  /// Evaluates a contact of pair type pt at overlap delta (rupture overlap rupt) with geometry g (g.fn is set)
  /// and state s (pointer updates applied).
  void (*evaluate)(const ContactModel&, int pt, double delta, double rupt, ContactGeometry& g, ContactState& s,
                   ContactEval& out) = nullptr;
};

/// The functions for `m`: its registry kernel when its sub-models are that kernel's classes, else the generic
/// path; `generic` forces the generic path (as EngineOptions::generic_kernel).
ContactFunctions contact_functions(const ContactModel& m, bool generic = false);

}  // namespace dustcake::nbody
