/* -*- c++ -*- ------------------------------------------------------------
   compute dustcake/contacts: the JKR contacts pair_style dustcake holds now (stretched ones included, the
   engine's contact list), as a local array of (lower atom ID, higher atom ID), for `dump local` (dustcake's
   probe snapshots of a periodic compression on LAMMPS, docs/lammps.md).

     compute ID group dustcake/contacts

   Local array, 2 columns, one row per contact of the pair style's neighbour list with an atom of the group
   owned here. With newton off a pair whose atoms are on two ranks (or a local atom and a periodic image of
   another) is listed by both sides: readers remove the duplicates (dustcake does).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(dustcake/contacts,ComputeDustcakeContacts);
// clang-format on
#else

#ifndef LMP_COMPUTE_DUSTCAKE_CONTACTS_H
#define LMP_COMPUTE_DUSTCAKE_CONTACTS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeDustcakeContacts : public Compute {
 public:
  ComputeDustcakeContacts(class LAMMPS *, int, char **);
  ~ComputeDustcakeContacts() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  class PairDustcake *pair;
  int nmax;
};

}    // namespace LAMMPS_NS

#endif
#endif
