/* ----------------------------------------------------------------------
   concrete-dem: compute damage/atom
------------------------------------------------------------------------- */

#include "compute_damage_atom.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_concrete_links.h"
#include "force.h"
#include "memory.h"
#include "pair_concrete.h"
#include "update.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

ComputeDamageAtom::ComputeDamageAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), damage(nullptr), counts(nullptr), store(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "Compute damage/atom takes no arguments after the group: compute ID group "
               "damage/atom");

  peratom_flag = 1;
  size_peratom_cols = 0;
  comm_reverse = 2;
}

/* ---------------------------------------------------------------------- */

ComputeDamageAtom::~ComputeDamageAtom()
{
  memory->destroy(damage);
  memory->destroy(counts);
}

/* ----------------------------------------------------------------------
   the pair style creates its store in init_style(), which runs (force->init) before the
   computes are initialized (modify->init)
------------------------------------------------------------------------- */

void ComputeDamageAtom::init()
{
  auto pair = dynamic_cast<PairConcrete *>(force->pair_match("^concrete", 0));
  if (!pair) error->all(FLERR, "Compute damage/atom requires pair_style concrete");
  store = pair->link_store();
  if (!store)
    error->all(FLERR,
               "Compute damage/atom: pair_style concrete has no link store yet (it is "
               "created when the pair style is initialized)");
}

/* ---------------------------------------------------------------------- */

void ComputeDamageAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (!store) error->all(FLERR, "Compute damage/atom used before it was initialized by a run");

  if (atom->nmax > nmax) {
    memory->destroy(damage);
    memory->destroy(counts);
    nmax = atom->nmax;
    memory->create(damage, nmax, "damage/atom:damage");
    memory->create(counts, nmax, 2, "damage/atom:counts");
    vector_atom = damage;
  }

  // each link is stored once, on its atom with the lower ID: count it on both atoms, the
  // partner's share returns to its owner by reverse communication
  int *mask = atom->mask;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) counts[i][0] = counts[i][1] = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const FixConcreteLinks::Link *block = store->links_of(i);
    for (int k = 0; k < store->npartner[i]; k++) {
      if (block[k].state == FixConcreteLinks::CONTACT) continue;
      const int j = atom->map(block[k].partner);
      if (j < 0)
        error->one(FLERR,
                   "Compute damage/atom: partner {} of atom {} is not an owned or ghost atom on "
                   "this rank; increase the communication cutoff with 'comm_modify cutoff'",
                   block[k].partner, tag[i]);
      const double broken = block[k].state == FixConcreteLinks::BROKEN ? 1.0 : 0.0;
      counts[i][0] += 1.0;
      counts[i][1] += broken;
      counts[j][0] += 1.0;
      counts[j][1] += broken;
    }
  }
  comm->reverse_comm(this);

  for (int i = 0; i < nlocal; i++) {
    damage[i] = 0.0;
    if ((mask[i] & groupbit) && counts[i][0] > 0.0) damage[i] = counts[i][1] / counts[i][0];
  }
}

/* ---------------------------------------------------------------------- */

int ComputeDamageAtom::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = counts[i][0];
    buf[m++] = counts[i][1];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void ComputeDamageAtom::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    counts[list[ii]][0] += buf[m++];
    counts[list[ii]][1] += buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

double ComputeDamageAtom::memory_usage()
{
  return (double) nmax * 3 * sizeof(double);
}
