/* ----------------------------------------------------------------------
   `lmp` with the DUSTCAKE package on Debian's LAMMPS library (liblammps.so.0, 29 Sep 2021 - Update 2).

   The package's styles are compiled against the source tree of exactly that version (Debian's `lammps`
   source package) and registered at start-up in the style maps of the LAMMPS instance (Force::pair_map,
   Modify::fix_map), the same mechanism the PLUGIN package of this version uses for `plugin load`; Debian's
   build has no PLUGIN package, so the registration is done here, before the input is read. The binary
   refuses to run when the library's version differs from the headers' (the class layouts would differ).
   Otherwise this is LAMMPS's own main(): MPI, one LAMMPS instance on MPI_COMM_WORLD, read the input.
------------------------------------------------------------------------- */

#include "compute_dustcake_box.h"
#include "compute_dustcake_contacts.h"
#include "fix_dustcake_events.h"
#include "fix_dustcake_resume.h"
#include "fix_wall_dustcake.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lmppython.h"
#include "modify.h"
#include "pair_dustcake.h"
#include "version.h"

#include <cstdio>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

namespace {
template <class T> Pair *make_pair(LAMMPS *lmp) { return new T(lmp); }
template <class T> Fix *make_fix(LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
template <class T> Compute *make_compute(LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  // `lmp -h` (LAMMPS prints its help and exits inside the constructor): say first that the package's styles
  // are here, since the help's style lists are the library's own (dustcake finds the package this way).
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "-h") == 0 || std::strcmp(argv[k], "-help") == 0) {
      int me = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &me);
      if (me == 0)
        std::printf("DUSTCAKE package registered at start-up: pair_style dustcake, fix wall/dustcake, fix dustcake/resume, "
                    "compute dustcake/box, compute dustcake/contacts (not in the style lists below)\n\n");
      break;
    }
  LAMMPS *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  if (std::strcmp(lmp->version, LAMMPS_VERSION) != 0) {
    int me = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    if (me == 0)
      std::fprintf(stderr,
                   "ERROR: this lmp was built against the headers of LAMMPS %s but the shared library is "
                   "LAMMPS %s; rebuild it (scripts/build-lammps.sh)\n",
                   LAMMPS_VERSION, lmp->version);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  (*lmp->force->pair_map)["dustcake"] = &make_pair<PairDustcake>;
  (*lmp->modify->fix_map)["DUSTCAKE_EVENTS"] = &make_fix<FixDustcakeEvents>;
  (*lmp->modify->fix_map)["wall/dustcake"] = &make_fix<FixWallDustcake>;
  (*lmp->modify->fix_map)["dustcake/resume"] = &make_fix<FixDustcakeResume>;
  (*lmp->modify->compute_map)["dustcake/box"] = &make_compute<ComputeDustcakeBox>;
  (*lmp->modify->compute_map)["dustcake/contacts"] = &make_compute<ComputeDustcakeContacts>;
  lmp->input->file();
  delete lmp;
  Python::finalize();
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
