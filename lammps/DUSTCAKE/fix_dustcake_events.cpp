/* ----------------------------------------------------------------------
   DUSTCAKE_EVENTS, the companion fix of pair_style dustcake (see fix_dustcake_events.h).
------------------------------------------------------------------------- */

#include "fix_dustcake_events.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_dustcake.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
enum { COMM_VSYNC, COMM_VW, COMM_DVW, COMM_ACC };
}

FixDustcakeEvents::FixDustcakeEvents(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), vsync(nullptr), dvw(nullptr), pair(nullptr), acc(nullptr), cnt(nullptr),
    commflag(COMM_VSYNC), nmax_dvw(0),
    restart_tallies(nullptr), restart_ntallies(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix DUSTCAKE_EVENTS command (created by pair_style dustcake)");
  restart_global = 1;
  create_attribute = 1;
  comm_forward = 6;
  comm_reverse = 6;
  maxexchange = 6;
  peratom_flag = 1;
  size_peratom_cols = 3;
  peratom_freq = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      vsync[i][k] = v[i][k];
      cnt[i][k] = 0.0;
    }
}

FixDustcakeEvents::~FixDustcakeEvents()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(vsync);
  memory->destroy(dvw);
  memory->destroy(acc);
  memory->destroy(cnt);
  delete[] restart_tallies;
}

int FixDustcakeEvents::setmask() { return END_OF_STEP; }

void FixDustcakeEvents::init()
{
  if (pair == nullptr) error->all(FLERR, "Fix DUSTCAKE_EVENTS is created by pair_style dustcake, not by a fix command");
  if (restart_tallies) {    // tallies of a restart file, handed over once the pair exists
    const int n = restart_ntallies < PairDustcake::tally_count() ? restart_ntallies : PairDustcake::tally_count();
    for (int k = 0; k < n; k++) pair->set_tally(k, comm->me == 0 ? restart_tallies[k] : 0.0);
    delete[] restart_tallies;
    restart_tallies = nullptr;
  }
}

void FixDustcakeEvents::setup(int)
{
  zero_increments();
  record_vsync();
}

void FixDustcakeEvents::end_of_step()
{
  pair->end_of_step_events();
  record_vsync();
}

void FixDustcakeEvents::record_vsync()
{
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) vsync[i][k] = v[i][k];
}

void FixDustcakeEvents::forward_vsync()
{
  commflag = COMM_VSYNC;
  comm->forward_comm_fix(this, 3);
}

void FixDustcakeEvents::zero_increments()
{
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < 6; k++) dvw[i][k] = 0.0;
}

void FixDustcakeEvents::finish_counts()
{
  if (force->newton_pair) {
    commflag = COMM_ACC;
    comm->reverse_comm_fix(this, 3);
  }
  for (int i = 0; i < atom->nlocal; i++) {
    cnt[i][0] = acc[i][0];
    cnt[i][1] += acc[i][1];
    cnt[i][2] += acc[i][2];
  }
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) acc[i][0] = acc[i][1] = acc[i][2] = 0.0;
}

void FixDustcakeEvents::apply_increments(bool any_local, bool forward)
{
  int flag = any_local ? 1 : 0, all = 0;
  MPI_Allreduce(&flag, &all, 1, MPI_INT, MPI_MAX, world);
  if (!all) return;
  if (force->newton_pair) {
    commflag = COMM_DVW;
    comm->reverse_comm_fix(this, 6);
  }
  double **v = atom->v, **omega = atom->omega;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      v[i][k] += dvw[i][k];
      omega[i][k] += dvw[i][3 + k];
    }
  zero_increments();
  if (forward) {
    commflag = COMM_VW;
    comm->forward_comm_fix(this, 6);
  }
}

/* ---------------------------------------------------------------------- */

void FixDustcakeEvents::grow_arrays(int nmax)
{
  memory->grow(vsync, nmax, 3, "dustcake_events:vsync");
  memory->grow(dvw, nmax, 6, "dustcake_events:dvw");
  memory->grow(acc, nmax, 3, "dustcake_events:acc");
  memory->grow(cnt, nmax, 3, "dustcake_events:cnt");
  for (int i = nmax_dvw; i < nmax; i++)
    for (int k = 0; k < 6; k++) {
      dvw[i][k] = 0.0;
      if (k < 3) acc[i][k] = 0.0;
    }
  nmax_dvw = nmax;
  array_atom = cnt;
}

void FixDustcakeEvents::copy_arrays(int i, int j, int)
{
  for (int k = 0; k < 3; k++) {
    vsync[j][k] = vsync[i][k];
    cnt[j][k] = cnt[i][k];
  }
}

void FixDustcakeEvents::set_arrays(int i)
{
  for (int k = 0; k < 3; k++) {
    vsync[i][k] = atom->v[i][k];
    cnt[i][k] = 0.0;
  }
}

int FixDustcakeEvents::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < 3; k++) {
    buf[k] = vsync[i][k];
    buf[3 + k] = cnt[i][k];
  }
  return 6;
}

int FixDustcakeEvents::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < 3; k++) {
    vsync[nlocal][k] = buf[k];
    cnt[nlocal][k] = buf[3 + k];
  }
  return 6;
}

int FixDustcakeEvents::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  if (commflag == COMM_VSYNC) {
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 3; k++) buf[m++] = vsync[list[i]][k];
  } else {
    double **v = atom->v, **omega = atom->omega;
    for (int i = 0; i < n; i++) {
      for (int k = 0; k < 3; k++) buf[m++] = v[list[i]][k];
      for (int k = 0; k < 3; k++) buf[m++] = omega[list[i]][k];
    }
  }
  return m;
}

void FixDustcakeEvents::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  if (commflag == COMM_VSYNC) {
    for (int i = first; i < last; i++)
      for (int k = 0; k < 3; k++) vsync[i][k] = buf[m++];
  } else {
    double **v = atom->v, **omega = atom->omega;
    for (int i = first; i < last; i++) {
      for (int k = 0; k < 3; k++) v[i][k] = buf[m++];
      for (int k = 0; k < 3; k++) omega[i][k] = buf[m++];
    }
  }
}

int FixDustcakeEvents::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  double **a = commflag == COMM_ACC ? acc : dvw;
  const int w = commflag == COMM_ACC ? 3 : 6;
  for (int i = first; i < last; i++)
    for (int k = 0; k < w; k++) buf[m++] = a[i][k];
  return m;
}

void FixDustcakeEvents::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  double **a = commflag == COMM_ACC ? acc : dvw;
  const int w = commflag == COMM_ACC ? 3 : 6;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < w; k++) a[list[i]][k] += buf[m++];
}

/* ---------------------------------------------------------------------- */

void FixDustcakeEvents::write_restart(FILE *fp)
{
  // the pair style's tallies, summed over the ranks; restored on rank 0
  const int n = PairDustcake::tally_count();
  double *one = new double[n], *sum = new double[n];
  for (int k = 0; k < n; k++) one[k] = pair ? pair->tally(k) : 0.0;
  MPI_Allreduce(one, sum, n, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    int size = (n + 1) * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    double count = n;
    fwrite(&count, sizeof(double), 1, fp);
    fwrite(sum, sizeof(double), n, fp);
  }
  delete[] one;
  delete[] sum;
}

void FixDustcakeEvents::restart(char *buf)
{
  double *list = (double *) buf;
  restart_ntallies = static_cast<int>(list[0]);
  delete[] restart_tallies;
  restart_tallies = new double[restart_ntallies];
  for (int k = 0; k < restart_ntallies; k++) restart_tallies[k] = list[1 + k];
}

double FixDustcakeEvents::memory_usage()
{
  return static_cast<double>(atom->nmax) * 15 * sizeof(double);
}
