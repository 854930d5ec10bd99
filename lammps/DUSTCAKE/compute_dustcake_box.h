/* -*- c++ -*- ------------------------------------------------------------
   compute dustcake/box: the per-step observables of dustcake's periodic-box compression (the embedded engine's
   System::virial_stress after scale_periodic_box, and the box strains), for `fix ave/time 1 S S c_ID[1] ...`.

     compute ID group dustcake/box PK PV Lx0 Ly0 Lz0 erx ery erz L3

   PK: a `compute pressure TEMP ke` and PV: a `compute pressure NULL virial` (both defined before, by ID);
   Lx0 Ly0 Lz0: the box edges at the start of the run; erx ery erz: the erate of `fix deform`; L3: 3 x the mean
   edge at the start. Global vector of 8 (intensive):
     [1] (pxx + pyy + pzz) / 3,  [2..4] p_kk = PK[k] + f_k PV[k],  [5] (lx + ly + lz) / L3 - 1,
     [6..8] l_k / Lk0 - 1,
   with f_k the edge ratio of the step, l_k(n) / l_k(n-1) = l_k / (Lk0 (1 + er_k (n - 1) dt)) (1 at n = 0;
   n = elaplong). The operations are those of the equal-style variables this replaces, in the same order
   (build_isotropic_deck), so the values are the same to the bit; it only spares LAMMPS the parsing of 17
   variable expressions every step (docs/lammps.md, "Speed of a table build").
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(dustcake/box,ComputeDustcakeBox);
// clang-format on
#else

#ifndef LMP_COMPUTE_DUSTCAKE_BOX_H
#define LMP_COMPUTE_DUSTCAKE_BOX_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeDustcakeBox : public Compute {
 public:
  ComputeDustcakeBox(class LAMMPS *, int, char **);
  ~ComputeDustcakeBox() override;
  void init() override;
  void compute_vector() override;

 private:
  std::string id_pk, id_pv;
  Compute *pk, *pv;
  double L0[3], erate[3], L3;
};

}    // namespace LAMMPS_NS

#endif
#endif
