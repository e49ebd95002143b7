/* ----------------------------------------------------------------------
   concrete-dem: the store of cohesive links of pair_style concrete
------------------------------------------------------------------------- */

#include "fix_concrete_links.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "pair_concrete.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int INITIAL_SLOTS = 8;

/* ---------------------------------------------------------------------- */

FixConcreteLinks::FixConcreteLinks(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), npartner(nullptr), partner(nullptr), values(nullptr), maxlink(0),
    links_created(0), pair(nullptr), nmax(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix CONCRETE_LINKS command");
  restart_global = 1;
  restart_peratom = 1;
  maxexchange_dynamic = 1;
  create_attribute = 1;

  maxlink = INITIAL_SLOTS;
  FixConcreteLinks::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) npartner[i] = 0;
  maxexchange = 1 + maxlink * (1 + NVALUE);
}

/* ---------------------------------------------------------------------- */

FixConcreteLinks::~FixConcreteLinks()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(values);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::setmask()
{
  // POST_NEIGHBOR only to be called in setup_post_neighbor(); post_neighbor() does nothing
  return POST_NEIGHBOR;
}

/* ----------------------------------------------------------------------
   links are created once, after the setup neighbor build of the first run that asks for them
------------------------------------------------------------------------- */

void FixConcreteLinks::setup_post_neighbor()
{
  if (pair) pair->create_links_if_requested();
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::grow_arrays(int newnmax)
{
  memory->grow(npartner, newnmax, "concrete/links:npartner");
  memory->grow(partner, newnmax, maxlink, "concrete/links:partner");
  memory->grow(values, newnmax, maxlink * NVALUE, "concrete/links:values");
  for (int i = nmax; i < newnmax; i++) npartner[i] = 0;
  nmax = newnmax;
}

/* ----------------------------------------------------------------------
   more slots per atom: reallocate and copy, the row layout changes
------------------------------------------------------------------------- */

void FixConcreteLinks::grow_links(int newmax)
{
  if (newmax <= maxlink) return;
  tagint **newpartner = nullptr;
  double **newvalues = nullptr;
  memory->create(newpartner, nmax, newmax, "concrete/links:partner");
  memory->create(newvalues, nmax, newmax * NVALUE, "concrete/links:values");
  for (int i = 0; i < nmax; i++) {
    if (npartner[i] <= 0) continue;
    memcpy(newpartner[i], partner[i], sizeof(tagint) * npartner[i]);
    memcpy(newvalues[i], values[i], sizeof(double) * NVALUE * npartner[i]);
  }
  memory->destroy(partner);
  memory->destroy(values);
  partner = newpartner;
  values = newvalues;
  maxlink = newmax;
  maxexchange = 1 + maxlink * (1 + NVALUE);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::add_link(int i, tagint tag, double d0)
{
  if (npartner[i] == maxlink) grow_links(2 * maxlink);
  const int k = npartner[i]++;
  partner[i][k] = tag;
  double *v = &values[i][k * NVALUE];
  for (int m = 0; m < NVALUE; m++) v[m] = 0.0;
  v[D0] = d0;
  v[STATE] = INTACT;
  return k;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::sort_links(int i)
{
  // insertion sort: a few dozen links per atom, done once
  double tmp[NVALUE];
  for (int k = 1; k < npartner[i]; k++) {
    const tagint t = partner[i][k];
    memcpy(tmp, &values[i][k * NVALUE], sizeof(tmp));
    int m = k - 1;
    for (; m >= 0 && partner[i][m] > t; m--) {
      partner[i][m + 1] = partner[i][m];
      memcpy(&values[i][(m + 1) * NVALUE], &values[i][m * NVALUE], sizeof(tmp));
    }
    partner[i][m + 1] = t;
    memcpy(&values[i][(m + 1) * NVALUE], tmp, sizeof(tmp));
  }
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::clear()
{
  for (int i = 0; i < atom->nlocal; i++) npartner[i] = 0;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::copy_arrays(int i, int j, int /*delflag*/)
{
  npartner[j] = npartner[i];
  memcpy(partner[j], partner[i], sizeof(tagint) * npartner[i]);
  memcpy(values[j], values[i], sizeof(double) * NVALUE * npartner[i]);
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::set_arrays(int i)
{
  npartner[i] = 0;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = npartner[i];
  for (int k = 0; k < npartner[i]; k++) {
    buf[m++] = ubuf(partner[i][k]).d;
    memcpy(&buf[m], &values[i][k * NVALUE], sizeof(double) * NVALUE);
    m += NVALUE;
  }
  return m;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  if (n > maxlink) grow_links(n);
  npartner[nlocal] = n;
  for (int k = 0; k < n; k++) {
    partner[nlocal][k] = static_cast<tagint>(ubuf(buf[m++]).i);
    memcpy(&values[nlocal][k * NVALUE], &buf[m], sizeof(double) * NVALUE);
    m += NVALUE;
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    int size = sizeof(double);
    double flag = links_created;
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&flag, sizeof(double), 1, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::restart(char *buf)
{
  double flag;
  memcpy(&flag, buf, sizeof(double));
  links_created = static_cast<int>(flag);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::pack_restart(int i, double *buf)
{
  // pack_exchange's layout preceded by the count of values (LAMMPS convention)
  const int m = pack_exchange(i, &buf[1]);
  buf[0] = m + 1;
  return m + 1;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::size_restart(int i)
{
  return 2 + npartner[i] * (1 + NVALUE);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::maxsize_restart()
{
  int localmax = 0;
  for (int i = 0; i < atom->nlocal; i++) localmax = MAX(localmax, npartner[i]);
  return 2 + localmax * (1 + NVALUE);
}

/* ---------------------------------------------------------------------- */

double FixConcreteLinks::memory_usage()
{
  return (double) nmax * (sizeof(int) + maxlink * (sizeof(tagint) + NVALUE * sizeof(double)));
}
