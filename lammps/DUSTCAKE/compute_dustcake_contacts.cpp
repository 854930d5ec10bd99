/* ----------------------------------------------------------------------
   compute dustcake/contacts (see compute_dustcake_contacts.h).
------------------------------------------------------------------------- */

#include "compute_dustcake_contacts.h"

#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_dustcake.h"
#include "update.h"

#include <vector>

using namespace LAMMPS_NS;

ComputeDustcakeContacts::ComputeDustcakeContacts(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), nmax(0)
{
  if (narg != 3) error->all(FLERR, "Illegal compute dustcake/contacts command: no arguments");
  local_flag = 1;
  size_local_cols = 2;
  size_local_rows = 0;
  array_local = nullptr;
}

ComputeDustcakeContacts::~ComputeDustcakeContacts() { memory->destroy(array_local); }

void ComputeDustcakeContacts::init()
{
  pair = dynamic_cast<PairDustcake *>(force->pair_match("dustcake", 1));
  if (!pair) error->all(FLERR, "Compute dustcake/contacts needs pair_style dustcake");
}

void ComputeDustcakeContacts::compute_local()
{
  invoked_local = update->ntimestep;
  std::vector<tagint> tags;
  pair->contact_tags(groupbit, tags);
  const int n = static_cast<int>(tags.size() / 2);
  if (n > nmax) {
    memory->destroy(array_local);
    nmax = n;
    memory->create(array_local, nmax, 2, "dustcake/contacts:array_local");
  }
  for (int k = 0; k < n; k++) {
    array_local[k][0] = static_cast<double>(tags[2 * k]);
    array_local[k][1] = static_cast<double>(tags[2 * k + 1]);
  }
  size_local_rows = n;
}

double ComputeDustcakeContacts::memory_usage() { return 2.0 * nmax * sizeof(double); }
