/* ----------------------------------------------------------------------
   compute dustcake/box (see compute_dustcake_box.h).
------------------------------------------------------------------------- */

#include "compute_dustcake_box.h"

#include "domain.h"
#include "error.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;

ComputeDustcakeBox::ComputeDustcakeBox(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pk(nullptr), pv(nullptr), L3(0.0)
{
  if (narg != 12)
    error->all(FLERR, "Illegal compute dustcake/box command: expected PK PV Lx0 Ly0 Lz0 erx ery erz L3");
  id_pk = arg[3];
  id_pv = arg[4];
  for (int k = 0; k < 3; k++) {
    L0[k] = utils::numeric(FLERR, arg[5 + k], false, lmp);
    erate[k] = utils::numeric(FLERR, arg[8 + k], false, lmp);
    if (!(L0[k] > 0.0)) error->all(FLERR, "Compute dustcake/box: box edges must be > 0");
  }
  L3 = utils::numeric(FLERR, arg[11], false, lmp);
  if (!(L3 > 0.0)) error->all(FLERR, "Compute dustcake/box: L3 must be > 0");
  vector_flag = 1;
  size_vector = 8;
  extvector = 0;
  vector = new double[8];
  for (int k = 0; k < 8; k++) vector[k] = 0.0;
}

ComputeDustcakeBox::~ComputeDustcakeBox() { delete[] vector; }

void ComputeDustcakeBox::init()
{
  const int ipk = modify->find_compute(id_pk), ipv = modify->find_compute(id_pv);
  if (ipk < 0 || ipv < 0) error->all(FLERR, "Compute dustcake/box: pressure compute ID does not exist");
  pk = modify->compute[ipk];
  pv = modify->compute[ipv];
  if (!pk->vector_flag || !pv->vector_flag || pk->size_vector < 3 || pv->size_vector < 3)
    error->all(FLERR, "Compute dustcake/box: PK and PV must be compute pressure");
}

void ComputeDustcakeBox::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (update->whichflag == 0) error->all(FLERR, "Compute dustcake/box cannot be used between runs");
  // PK[k], PV[k] as an equal-style variable reads c_ID[k] (Variable::evaluate: invoked once per step)
  for (Compute *c : {pk, pv})
    if (!(c->invoked_flag & Compute::INVOKED_VECTOR)) {
      c->compute_vector();
      c->invoked_flag |= Compute::INVOKED_VECTOR;
    }
  // The variables, term by term: elaplong (Thermo::compute_elapsed_long) as a double; f_k =
  // (elaplong==0)+(elaplong>0)*l_k/(Lk0*(1+er_k*(elaplong-1)*dt)); p_kk = c_pk[k]+v_fk*c_pv[k];
  // ptot = (v_pxx+v_pyy+v_pzz)/3; e = (lx+ly+lz)/L3-1; e_k = l_k/Lk0-1.
  const double n = static_cast<double>(update->ntimestep - update->beginstep);
  const double dt = update->dt;
  const double l[3] = {domain->xprd, domain->yprd, domain->zprd};
  double p[3];
  for (int k = 0; k < 3; k++) {
    const double f = static_cast<double>(n == 0.0) + (static_cast<double>(n > 0.0) * l[k]) /
        (L0[k] * (1.0 + erate[k] * (n - 1.0) * dt));
    p[k] = pk->vector[k] + f * pv->vector[k];
  }
  vector[0] = (p[0] + p[1] + p[2]) / 3.0;
  for (int k = 0; k < 3; k++) vector[1 + k] = p[k];
  vector[4] = (l[0] + l[1] + l[2]) / L3 - 1.0;
  for (int k = 0; k < 3; k++) vector[5 + k] = l[k] / L0[k] - 1.0;
}
