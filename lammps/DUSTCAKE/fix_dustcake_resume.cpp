/* ----------------------------------------------------------------------
   fix dustcake/resume (see fix_dustcake_resume.h).
------------------------------------------------------------------------- */

#include "fix_dustcake_resume.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair_dustcake.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixDustcakeResume::FixDustcakeResume(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), saved(nullptr), nmax_saved(0), restored(0), resume(false)
{
  if (narg != 3) error->all(FLERR, "Illegal fix dustcake/resume command: fix ID group dustcake/resume");
  if (igroup != 0) error->all(FLERR, "fix dustcake/resume must be defined for group all");
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = kValues;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixDustcakeResume::~FixDustcakeResume()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(saved);
}

int FixDustcakeResume::setmask() { return INITIAL_INTEGRATE; }

void FixDustcakeResume::init()
{
  // Only the init of a run decides (an init outside one, e.g. write_restart's after a run, leaves the forces kept
  // for the next run as they are).
  if (update->whichflag == 0) return;
  int any = 0;
  MPI_Allreduce(&restored, &any, 1, MPI_INT, MPI_MAX, world);
  resume = any != 0;
  if (!resume) return;
  // The forces go back at the start of the first step, before the integrator's half kick uses them (after the
  // set-up, whose fixes add their forces to the set-up evaluation): this fix must come before the integrator.
  const int me = modify->find_fix(id);
  for (int k = 0; k < me; k++)
    if (modify->fmask[k] & INITIAL_INTEGRATE)
      error->all(FLERR, "fix dustcake/resume must be defined before fix {} ({}), which integrates with the forces it puts back",
                 modify->fix[k]->id, modify->fix[k]->style);
  auto *pair = dynamic_cast<PairDustcake *>(force->pair_match("dustcake", 1));
  if (!pair) error->all(FLERR, "fix dustcake/resume: the restart continues pair_style dustcake, which is not defined");
  pair->resume_setup = true;    // the set-up evaluation leaves the history as the restart holds it
}

void FixDustcakeResume::initial_integrate(int)
{
  if (!resume) return;
  double **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      f[i][k] = saved[i][k];
      torque[i][k] = saved[i][3 + k];
    }
  resume = false;
  restored = 0;
}

// The end of a run: the forces and torques of its last step, put back at the next run's first step (its set-up
// then resumes as after read_restart: the next run continues this one as an uninterrupted run would).
void FixDustcakeResume::post_run()
{
  double **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      saved[i][k] = f[i][k];
      saved[i][3 + k] = torque[i][k];
    }
  restored = 1;
}

/* ---------------------------------------------------------------------- */

void FixDustcakeResume::grow_arrays(int nmax)
{
  memory->grow(saved, nmax, kValues, "dustcake/resume:saved");
  nmax_saved = nmax;
}

void FixDustcakeResume::copy_arrays(int i, int j, int)
{
  for (int k = 0; k < kValues; k++) saved[j][k] = saved[i][k];
}

void FixDustcakeResume::set_arrays(int i)
{
  for (int k = 0; k < kValues; k++) saved[i][k] = 0.0;
}

int FixDustcakeResume::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < kValues; k++) buf[k] = saved[i][k];
  return kValues;
}

int FixDustcakeResume::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < kValues; k++) saved[nlocal][k] = buf[k];
  return kValues;
}

// Written into a restart: the atom's force and torque now (at the end of the step the restart is written at).
int FixDustcakeResume::pack_restart(int i, double *buf)
{
  double **f = atom->f, **torque = atom->torque;
  buf[0] = kValues + 1;
  for (int k = 0; k < 3; k++) {
    buf[1 + k] = f[i][k];
    buf[4 + k] = torque[i][k];
  }
  return kValues + 1;
}

void FixDustcakeResume::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < kValues; k++) saved[nlocal][k] = extra[nlocal][m++];
  restored = 1;
}

int FixDustcakeResume::size_restart(int) { return kValues + 1; }
int FixDustcakeResume::maxsize_restart() { return kValues + 1; }

double FixDustcakeResume::memory_usage() { return static_cast<double>(nmax_saved) * kValues * sizeof(double); }
