/* -*- c++ -*- ------------------------------------------------------------
   fix dustcake/resume: a run read from a restart continues as the run that wrote it, for pair_style dustcake.

     fix ID all dustcake/resume

   A restart carries positions, velocities, spins, the pair's per-contact history (NEIGH_HISTORY) and tallies,
   but not the forces: every run recomputes them at its set-up, at the positions of the restart, which after a
   `fix deform ... remap x` step are the remapped ones (the step's forces were computed before the remap), and
   the set-up evaluation rewrites the per-contact history (the plastic updates, the cached forces the events use)
   and forms the touching pairs without an event. Defined with the same ID in the run that writes the restart and
   after `read_restart` in the run that reads it, this fix stores every atom's force and torque in the restart
   (per-atom restart data) and, in the first run after read_restart, (1) has pair dustcake's set-up evaluation
   leave the contact history as the restart holds it and form no contact (they form at the first step, with
   their events, as in the run that wrote the restart), and (2) puts the stored forces and torques back at the
   start of the first step (initial_integrate; define the fix before the integrator, checked), after the set-up
   and its fixes' forces: the first step's half kick then uses the forces of the step the restart was written
   at, as the uninterrupted run (and dustcake's engine after restore_state) does. The set-up's own output (step
   0 of the resumed run) shows the set-up evaluation's forces. Without restart data (a fresh run) it does nothing.
   Between two runs of one input it does the same: at the end of a run (post_run) it keeps every atom's force and
   torque, and the next run's set-up resumes as after read_restart (a second run continues the first as one
   uninterrupted run would, e.g. the hold after the ramp of dustcake's ramp-and-hold decks, whose `fix deform
   ... remap x` moved the positions after the last step's forces).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(dustcake/resume,FixDustcakeResume);
// clang-format on
#else

#ifndef LMP_FIX_DUSTCAKE_RESUME_H
#define LMP_FIX_DUSTCAKE_RESUME_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDustcakeResume : public Fix {
 public:
  FixDustcakeResume(class LAMMPS *, int, char **);
  ~FixDustcakeResume() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void post_run() override;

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

 private:
  static constexpr int kValues = 6;   // force, torque
  double **saved;                     // per atom: the force and torque of the restart
  int nmax_saved;
  int restored;                       // this rank holds forces to put back: restart data, or the end of the last
                                      // run (cleared after the first step)
  bool resume;                        // all ranks: the next set-up is the resumed one
};

}    // namespace LAMMPS_NS

#endif
#endif
