/* -*- c++ -*- ------------------------------------------------------------
   pair_style dustcake: dustcake's contact model (JKR with rupture at -delta_c, Wada et al. 2007 rolling,
   sliding and twisting with contact pointers, PD08 asperities and weak damping) as a LAMMPS pair style.
   Part of the dustcake LAMMPS package (lammps/DUSTCAKE/README.md). The physics is dustcake's own library
   (dustcake::nbody::ContactModel and its sub-models, dustcake::contact), linked in; this file is the adapter.

   This header is included by LAMMPS's generated style_pair.h and therefore compiled as part of LAMMPS
   (C++11): it names no dustcake type. Everything dustcake lives behind the Impl pointer (pair_dustcake.cpp,
   C++20).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(dustcake,PairDustcake);
// clang-format on
#else

#ifndef LMP_PAIR_DUSTCAKE_H
#define LMP_PAIR_DUSTCAKE_H

#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

class PairDustcake : public Pair {
 public:
  PairDustcake(class LAMMPS *);
  ~PairDustcake() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void transfer_history(double *, double *) override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // Called by the companion fix DUSTCAKE_EVENTS (fix_dustcake_events.h).
  void end_of_step_events();           // event corrections after the second half kick
  int history_size() const;            // doubles per contact in NEIGH_HISTORY
  double tally(int k) const;           // cumulative tallies (see pvector in the README)
  void set_tally(int k, double value);
  static int tally_count();
  // The JKR contacts held now (compute dustcake/contacts): (lower tag, higher tag) pairs appended to `tags` for
  // every touching entry of the neighbour list whose atom i is in the group `groupbit` (i local).
  void contact_tags(int groupbit, std::vector<tagint> &tags) const;
  // Set by fix dustcake/resume for the first set-up after read_restart: that set-up's evaluation leaves the
  // per-contact history as the restart holds it and forms no contact (cleared after it).
  bool resume_setup = false;

  struct Impl;

 private:
  Impl *impl;
  class FixNeighHistory *fix_history;
  class FixDustcakeEvents *fix_events;
  void allocate();
  void apply_settings();
};

}    // namespace LAMMPS_NS

#endif
#endif
