/* -*- c++ -*- ------------------------------------------------------------
   fix wall/dustcake: a flat wall of dustcake's engine (nbody::Wall) for pair_style dustcake.

     fix ID group wall/dustcake point px py pz normal nx ny nz material MATERIAL [velocity vx vy vz]

   The half-space behind the plane through point(t) = point + velocity t with the unit normal pointing into
   the domain; sphere-flat JKR (dustcake's pair constants with r2 = infinity), the same Wada springs (the
   sliding spring anchored at a material point of the wall, which translates and does not rotate), the same
   in-step events as grain-grain contacts. MATERIAL: a dustcake built-in name or a .toml file. Needs
   pair_style dustcake (defined before this fix), which computes the wall contacts together with its own.

   Storage: per atom, the contact state with this wall (migrates with the atom, in restarts). The wall time
   t is accumulated step by step (t += dt after the drift, as the engine does). Output: global vector of 3,
   the force of the grains on the wall at the last step [N].
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/dustcake,FixWallDustcake);
// clang-format on
#else

#ifndef LMP_FIX_WALL_DUSTCAKE_H
#define LMP_FIX_WALL_DUSTCAKE_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixWallDustcake : public Fix {
 public:
  FixWallDustcake(class LAMMPS *, int, char **);
  ~FixWallDustcake() override;
  int setmask() override;
  void init() override;
  void post_integrate() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  // for pair dustcake
  double point0[3], normal[3], velocity[3];
  double time;            // wall time, accumulated (engine: m_t += dt)
  std::string material;   // dustcake material of the wall
  int dnum;               // doubles per atom: [0] touch flag, then the contact history
  double **state;         // per atom
  double wall_force[3];   // force of this rank's grains on the wall, last step
  void point(double *p) const;    // point(time)

 private:
  int nmax_state;
};

}    // namespace LAMMPS_NS

#endif
#endif
