/* ----------------------------------------------------------------------
   concrete-dem: fix damping/local (doc/fix_damping_local.md)
------------------------------------------------------------------------- */

#include "fix_damping_local.h"

#include "atom.h"
#include "error.h"
#include "loading.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixDampingLocal::FixDampingLocal(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), lambda(0.0)
{
  if (narg != 4)
    error->all(FLERR,
               "Fix damping/local expects one argument, the damping coefficient: fix ID group "
               "damping/local lambda");
  lambda = utils::numeric(FLERR, arg[3], false, lmp);
  try {
    ConcreteDEM::check_damping_coefficient(lambda, "Fix damping/local");
  } catch (ConcreteDEM::ParameterError &e) {
    error->all(FLERR, "{}", e.what());
  }
  dynamic_group_allow = 1;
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
   of velocity Verlet)
------------------------------------------------------------------------- */

void FixDampingLocal::post_force(int /*vflag*/)
{
  double **f = atom->f;
  double **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; d++) f[i][d] = ConcreteDEM::local_damping(f[i][d], v[i][d], lambda);
  }
}
