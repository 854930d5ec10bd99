/* ----------------------------------------------------------------------
   fix wall/dustcake (see fix_wall_dustcake.h): storage and geometry of one flat wall; the contact physics
   is pair dustcake's (PairDustcake::compute).
------------------------------------------------------------------------- */

#include "fix_wall_dustcake.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_dustcake.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixWallDustcake::FixWallDustcake(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), time(0.0), dnum(0), state(nullptr), nmax_state(0)
{
  bool have_point = false, have_normal = false;
  for (int k = 0; k < 3; k++) point0[k] = normal[k] = velocity[k] = wall_force[k] = 0.0;
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if ((key == "point" || key == "normal" || key == "velocity") && iarg + 3 < narg) {
      double *dst = key == "point" ? point0 : key == "normal" ? normal : velocity;
      for (int k = 0; k < 3; k++) dst[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      if (key == "point") have_point = true;
      if (key == "normal") have_normal = true;
      iarg += 4;
    } else if (key == "material" && iarg + 1 < narg) {
      material = arg[iarg + 1];
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Illegal fix wall/dustcake command at '{}': fix ID group wall/dustcake point px py pz normal nx ny "
                 "nz material MATERIAL [velocity vx vy vz]",
                 key);
    }
  }
  if (!have_point || !have_normal || material.empty())
    error->all(FLERR, "fix wall/dustcake needs point, normal and material");
  const double nn = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  if (!(nn > 0.0) || !std::isfinite(nn)) error->all(FLERR, "fix wall/dustcake: normal must be a non-zero vector");
  for (int k = 0; k < 3; k++) normal[k] /= nn;
  if (strcmp(update->unit_style, "si") != 0) error->all(FLERR, "fix wall/dustcake requires units si");
  auto *pair = dynamic_cast<PairDustcake *>(force->pair_match("dustcake", 1));
  if (!pair) error->all(FLERR, "fix wall/dustcake requires pair_style dustcake, defined before it");
  dnum = 4 + pair->history_size();

  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = dnum;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixWallDustcake::~FixWallDustcake()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state);
}

int FixWallDustcake::setmask() { return POST_INTEGRATE; }

void FixWallDustcake::init()
{
  auto *pair = dynamic_cast<PairDustcake *>(force->pair_match("dustcake", 1));
  if (!pair) error->all(FLERR, "fix wall/dustcake requires pair_style dustcake");
  if (4 + pair->history_size() != dnum)
    error->all(FLERR, "fix wall/dustcake {}: pair_style dustcake was changed after the fix (re-create the fix)", id);
}

void FixWallDustcake::post_integrate() { time += update->dt; }

void FixWallDustcake::point(double *p) const
{
  for (int k = 0; k < 3; k++) p[k] = point0[k] + velocity[k] * time;
}

double FixWallDustcake::compute_vector(int n)
{
  double all[3];
  MPI_Allreduce(wall_force, all, 3, MPI_DOUBLE, MPI_SUM, world);
  return all[n];
}

void FixWallDustcake::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    int size = sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&time, sizeof(double), 1, fp);
  }
}

void FixWallDustcake::restart(char *buf) { time = ((double *) buf)[0]; }

/* ---------------------------------------------------------------------- */

void FixWallDustcake::grow_arrays(int nmax)
{
  memory->grow(state, nmax, dnum, "wall/dustcake:state");
  nmax_state = nmax;
}

void FixWallDustcake::copy_arrays(int i, int j, int)
{
  for (int k = 0; k < dnum; k++) state[j][k] = state[i][k];
}

void FixWallDustcake::set_arrays(int i)
{
  for (int k = 0; k < dnum; k++) state[i][k] = 0.0;
}

int FixWallDustcake::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < dnum; k++) buf[k] = state[i][k];
  return dnum;
}

int FixWallDustcake::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < dnum; k++) state[nlocal][k] = buf[k];
  return dnum;
}

int FixWallDustcake::pack_restart(int i, double *buf)
{
  buf[0] = dnum + 1;
  for (int k = 0; k < dnum; k++) buf[1 + k] = state[i][k];
  return dnum + 1;
}

void FixWallDustcake::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < dnum; k++) state[nlocal][k] = extra[nlocal][m++];
}

int FixWallDustcake::size_restart(int) { return dnum + 1; }
int FixWallDustcake::maxsize_restart() { return dnum + 1; }

double FixWallDustcake::memory_usage() { return static_cast<double>(nmax_state) * dnum * sizeof(double); }
