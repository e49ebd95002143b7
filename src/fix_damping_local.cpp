/* ----------------------------------------------------------------------
   concrete-dem: fix damping/local (doc/fix_damping_local.md)
------------------------------------------------------------------------- */

#include "fix_damping_local.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "loading.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixDampingLocal::FixDampingLocal(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), lambda(0.0), torque(1), work_local(0.0)
{
  if (narg != 4 && narg != 6)
    error->all(FLERR,
               "Fix damping/local expects the damping coefficient and optionally 'torque yes|no': "
               "fix ID group damping/local lambda [torque yes|no]");
  lambda = utils::numeric(FLERR, arg[3], false, lmp);
  if (narg == 6) {
    if (strcmp(arg[4], "torque") != 0)
      error->all(FLERR, "Fix damping/local: unknown keyword '{}' (expected 'torque')", arg[4]);
    torque = utils::logical(FLERR, arg[5], false, lmp);
  }
  try {
    ConcreteDEM::check_damping_coefficient(lambda, "Fix damping/local");
  } catch (ConcreteDEM::ParameterError &e) {
    error->all(FLERR, "{}", e.what());
  }
  dynamic_group_allow = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 0;
  restart_global = 1;
}

/* ---------------------------------------------------------------------- */

int FixDampingLocal::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixDampingLocal::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix damping/local does not support run_style respa");
}

/* ---------------------------------------------------------------------- */

void FixDampingLocal::setup(int vflag)
{
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   each force component against the velocity at the force evaluation (the half-step velocity
   of velocity Verlet); the work the damping forces do over the step, (f_damped - f) . v dt,
   is added up (it is negative: energy leaves the system)
------------------------------------------------------------------------- */

void FixDampingLocal::post_force(int /*vflag*/)
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  // each component of a generalised force against its velocity; returns the power removed
  auto damp = [&](double **f, double **v) {
    double power = 0.0;
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      for (int d = 0; d < 3; d++) {
        const double damped = ConcreteDEM::local_damping(f[i][d], v[i][d], lambda);
        power += (damped - f[i][d]) * v[i][d];
        f[i][d] = damped;
      }
    }
    return power;
  };
  double power = damp(atom->f, atom->v);
  // the torques against the spins, likewise: quasi-static runs with rotations ring otherwise
  if (torque && atom->torque_flag && atom->omega_flag) power += damp(atom->torque, atom->omega);
  // setup repeats the forces of the last step: no work is done then
  if (!update->setupflag) work_local += power * update->dt;
}

/* ----------------------------------------------------------------------
   the energy the damping took out of the system since the fix was defined (>= 0)
------------------------------------------------------------------------- */

double FixDampingLocal::compute_scalar()
{
  double all;
  MPI_Allreduce(&work_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return -all;
}

/* ---------------------------------------------------------------------- */

void FixDampingLocal::write_restart(FILE *fp)
{
  double all;
  MPI_Allreduce(&work_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    int size = sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&all, sizeof(double), 1, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixDampingLocal::restart(char *buf)
{
  double all;
  memcpy(&all, buf, sizeof(double));
  work_local = comm->me == 0 ? all : 0.0;
}
