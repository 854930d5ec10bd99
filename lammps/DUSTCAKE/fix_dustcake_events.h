/* -*- c++ -*- ------------------------------------------------------------
   DUSTCAKE_EVENTS: the companion fix of pair_style dustcake, created by the pair style itself (like
   NEIGH_HISTORY for pair granular; not meant to be given in an input script). It holds what the event
   resolution of dustcake's engine needs between the force computation and the next step:
     * per atom, the velocity at the start of the step (v_sync, migrated with the atom);
     * per atom (owned + ghost), velocity and spin increments accumulated by the pair style (rupture
       take-backs, event impulses), summed onto the owners by a reverse communication;
   and at end_of_step (after the second half kick of fix nve/sphere) it lets the pair style apply the event
   impulses, then records v_sync for the next step. Global restart: the pair style's cumulative tallies.
   Per-atom output (f_DUSTCAKE_EVENTS[k], every step): 1 = JKR contacts of the atom now (its coordination
   number, stretched contacts included), 2 = contacts it formed, 3 = contacts of it that broke (both counted
   since the fix was created; not in restarts).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(DUSTCAKE_EVENTS,FixDustcakeEvents);
// clang-format on
#else

#ifndef LMP_FIX_DUSTCAKE_EVENTS_H
#define LMP_FIX_DUSTCAKE_EVENTS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDustcakeEvents : public Fix {
 public:
  FixDustcakeEvents(class LAMMPS *, int, char **);
  ~FixDustcakeEvents() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // for the pair style
  double **vsync;    // velocity at the start of the step (owned; ghosts after forward_vsync())
  double **dvw;      // accumulated increments: dv (0..2), domega (3..5), owned + ghost
  void forward_vsync();
  void zero_increments();
  // Sums ghost increments onto their owners (newton on), adds them to v and omega of the owned atoms,
  // zeroes the accumulators; with `forward`, sends the new v and omega to the ghosts. Collective.
  void apply_increments(bool any_local, bool forward);
  void record_vsync();
  double **acc;      // this step's counts: contacts (0), formed (1), broken (2), owned + ghost
  // Sums the ghost counts onto their owners (newton on) and updates the per-atom output. Collective.
  void finish_counts();

  class PairDustcake *pair;

 private:
  double **cnt;      // per-atom output (array_atom)
  int commflag;
  int nmax_dvw;
  double *restart_tallies;
  int restart_ntallies;
};

}    // namespace LAMMPS_NS

#endif
#endif
