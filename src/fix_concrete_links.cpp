/* ----------------------------------------------------------------------
   concrete-dem: the store of cohesive links of pair_style concrete
------------------------------------------------------------------------- */

#include "fix_concrete_links.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "pair_concrete.h"
#include "update.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixConcreteLinks::FixConcreteLinks(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), natoms_now(0), natoms_lost(0), step_lost(-1), npartner(nullptr),
    nlinks0(nullptr), nbroken(nullptr), energy_damage(nullptr), energy_friction(nullptr),
    links_created(0), gamma_links(0.0), pair(nullptr), slot_extra(0), nmax(0), capacity(nullptr),
    offset(nullptr), pending(nullptr), pending_initial(false), maxpartner(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix CONCRETE_LINKS command");
  restart_global = 1;
  restart_peratom = 1;
  maxexchange_dynamic = 1;
  create_attribute = 1;
  comm_reverse = 1;

  FixConcreteLinks::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  note_count(0);
}

/* ---------------------------------------------------------------------- */

FixConcreteLinks::~FixConcreteLinks()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(nlinks0);
  memory->destroy(nbroken);
  memory->destroy(energy_damage);
  memory->destroy(energy_friction);
  memory->destroy(capacity);
  memory->destroy(offset);
  memory->destroy(pending);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::setmask()
{
  return PRE_EXCHANGE | POST_NEIGHBOR | POST_RUN;
}

/* ----------------------------------------------------------------------
   pending counts live on ghost atoms: they reach their owners before the ghosts are rebuilt
   (init: write_restart and run setup migrate atoms; pre_exchange: a reneighboring; post_run)
------------------------------------------------------------------------- */

void FixConcreteLinks::init()
{
  flush_pending();
}

void FixConcreteLinks::setup_pre_exchange()
{
  flush_pending();
}

void FixConcreteLinks::pre_exchange()
{
  flush_pending();
}

void FixConcreteLinks::post_run()
{
  flush_pending();
}

/* ----------------------------------------------------------------------
   links are created once, after the setup neighbor build of the first run that asks for them
------------------------------------------------------------------------- */

void FixConcreteLinks::setup_post_neighbor()
{
  if (pair) pair->create_links_if_requested();
  bigint nlocal = atom->nlocal;
  MPI_Allreduce(&nlocal, &natoms_now, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  compact();
}

/* ----------------------------------------------------------------------
   after a reneighboring atoms may have left or moved: reclaim their holes when they
   outweigh the live slots
------------------------------------------------------------------------- */

void FixConcreteLinks::post_neighbor()
{
  // elements lost through a non-periodic 'f' boundary: remembered so that a link whose
  // partner is missing names the cause
  bigint nlocal = atom->nlocal, nall;
  MPI_Allreduce(&nlocal, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (links_created && nall < natoms_now) {
    natoms_lost += natoms_now - nall;
    step_lost = update->ntimestep;
  }
  natoms_now = nall;

  bigint live = 0;
  for (int i = 0; i < atom->nlocal; i++) live += capacity[i];
  if ((bigint) pool.size() > 2 * live + 1024) compact();
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::compact()
{
  const int nlocal = atom->nlocal;
  bigint live = 0;
  for (int i = 0; i < nlocal; i++) live += npartner[i];
  std::vector<Link> fresh;
  std::vector<double> xfresh;
  fresh.reserve(live);
  xfresh.reserve(live * slot_extra);
  for (int i = 0; i < nlocal; i++) {
    const Link *block = links_of(i);
    const int start = fresh.size();
    fresh.insert(fresh.end(), block, block + npartner[i]);
    if (slot_extra) {
      const double *xb = extras_of(i);
      xfresh.insert(xfresh.end(), xb, xb + (bigint) npartner[i] * slot_extra);
    }
    offset[i] = start;
    capacity[i] = npartner[i];
  }
  pool.swap(fresh);
  xpool.swap(xfresh);
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::note_count(int n)
{
  if (n > maxpartner) maxpartner = n;
  maxexchange = NATOM + maxpartner * (NPACK + slot_extra);
}

/* ----------------------------------------------------------------------
   the extra state per slot that the options of the law need; a new layout starts from zero
------------------------------------------------------------------------- */

void FixConcreteLinks::set_slot_extra(int n)
{
  if (n == slot_extra) return;
  slot_extra = n;
  xpool.assign(pool.size() * n, 0.0);
  note_count(0);
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::move_slot(int i, int from, int to)
{
  Link *block = links_of(i);
  block[to] = block[from];
  if (slot_extra) {
    double *xb = extras_of(i);
    std::copy(xb + (bigint) from * slot_extra, xb + (bigint) (from + 1) * slot_extra,
              xb + (bigint) to * slot_extra);
  }
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::zero_extras(int i, int first, int count)
{
  if (slot_extra)
    std::fill_n(extras_of(i) + (bigint) first * slot_extra, (bigint) count * slot_extra, 0.0);
}

/* ----------------------------------------------------------------------
   room for n slots: grow in place at the end of the pool, or move the block to the end
------------------------------------------------------------------------- */

FixConcreteLinks::Link *FixConcreteLinks::reserve(int i, int n)
{
  if (n > capacity[i]) {
    const int newcap = std::max(n, std::max(4, 2 * capacity[i]));
    const bigint start = pool.size();
    if (start + newcap > MAXSMALLINT)
      error->one(FLERR, "Concrete link store: more than {} link slots on one rank", MAXSMALLINT);
    if (offset[i] + capacity[i] == start && capacity[i] > 0) {
      pool.resize(offset[i] + newcap);    // the block is last: extend it
      xpool.resize(pool.size() * slot_extra);
    } else {
      pool.resize(start + newcap);
      xpool.resize(pool.size() * slot_extra);
      if (npartner[i] > 0) {
        std::copy(pool.begin() + offset[i], pool.begin() + offset[i] + npartner[i],
                  pool.begin() + start);
        std::copy(xpool.begin() + (bigint) offset[i] * slot_extra,
                  xpool.begin() + (bigint) (offset[i] + npartner[i]) * slot_extra,
                  xpool.begin() + start * slot_extra);
      }
      offset[i] = start;
    }
    capacity[i] = newcap;
  }
  note_count(n);
  return links_of(i);
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::grow_arrays(int newnmax)
{
  memory->grow(npartner, newnmax, "concrete/links:npartner");
  memory->grow(nlinks0, newnmax, "concrete/links:nlinks0");
  memory->grow(nbroken, newnmax, "concrete/links:nbroken");
  memory->grow(energy_damage, newnmax, "concrete/links:energy_damage");
  memory->grow(energy_friction, newnmax, "concrete/links:energy_friction");
  memory->grow(capacity, newnmax, "concrete/links:capacity");
  memory->grow(offset, newnmax, "concrete/links:offset");
  memory->grow(pending, newnmax, "concrete/links:pending");
  for (int i = nmax; i < newnmax; i++) {
    npartner[i] = capacity[i] = 0;
    offset[i] = 0;
    nlinks0[i] = nbroken[i] = 0;
    energy_damage[i] = energy_friction[i] = 0.0;
    pending[i] = 0;
  }
  nmax = newnmax;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::add_link(int i, tagint partner, double d0)
{
  Link *block = reserve(i, npartner[i] + 1);
  zero_extras(i, npartner[i], 1);
  Link &l = block[npartner[i]++];
  l = Link();
  l.partner = partner;
  l.state = INTACT;
  l.d0 = d0;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::find(int i, tagint partner)
{
  const Link *block = links_of(i);
  int lo = 0, hi = npartner[i];
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (block[mid].partner < partner)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < npartner[i] && block[lo].partner == partner ? lo : -1;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::insert_contact(int i, tagint partner)
{
  Link *block = reserve(i, npartner[i] + 1);
  int k = npartner[i];
  while (k > 0 && block[k - 1].partner > partner) {
    move_slot(i, k - 1, k);
    k--;
  }
  zero_extras(i, k, 1);
  block[k] = Link();
  block[k].partner = partner;
  block[k].state = CONTACT;
  npartner[i]++;
  return k;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::sort_links(int i)
{
  Link *block = links_of(i);
  std::sort(block, block + npartner[i], [](const Link &a, const Link &b) {
    return a.partner < b.partner || (a.partner == b.partner && a.d0 < b.d0);
  });
  // periodic images of one partner: keep the closest
  Link *end = std::unique(block, block + npartner[i], [](const Link &a, const Link &b) {
    return a.partner == b.partner;
  });
  npartner[i] = end - block;
  // links are sorted once, as they are created: their extra state is zero
  zero_extras(i, 0, npartner[i]);
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::clear()
{
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < atom->nlocal; i++) {
    npartner[i] = nlinks0[i] = nbroken[i] = 0;
    energy_damage[i] = energy_friction[i] = 0.0;
  }
  for (int i = 0; i < nall; i++) pending[i] = 0;
  pending_initial = true;    // on every rank: the next flush brings initial counts
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::count_link(int i, int j)
{
  nlinks0[i]++;
  if (j < atom->nlocal)
    nlinks0[j]++;
  else
    pending[j]++;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::count_break(int i, int j)
{
  nbroken[i]++;
  if (j < atom->nlocal)
    nbroken[j]++;
  else
    pending[j]++;
}

/* ----------------------------------------------------------------------
   ghost atoms (periodic images of owned atoms too) return their pending counts to the
   owners; a rank without pending counts still takes part
------------------------------------------------------------------------- */

void FixConcreteLinks::flush_pending()
{
  if (!links_created) return;
  // only when a rank holds pending counts: the ghost atoms of a configuration that no run
  // has set up yet (after read_restart, balance or delete_atoms) are not those of the
  // communication pattern, and nothing is pending there
  const int nall = atom->nlocal + atom->nghost;
  int mine = 0, any = 0;
  for (int i = atom->nlocal; i < nall && !mine; i++) mine = pending[i] != 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) {
    pending_initial = false;
    return;
  }
  comm->reverse_comm(this);
  for (int i = atom->nlocal; i < nall; i++) pending[i] = 0;
  pending_initial = false;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) buf[m++] = pending[i];
  return m;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int j = list[ii];
    // a ghost can receive from another ghost image of the same atom: keep it pending
    int *counts = j >= atom->nlocal ? pending : (pending_initial ? nlinks0 : nbroken);
    counts[j] += static_cast<int>(buf[m++]);
  }
}

/* ----------------------------------------------------------------------
   atom i moves to slot j: j takes over i's block (i is overwritten or discarded next)
------------------------------------------------------------------------- */

void FixConcreteLinks::copy_arrays(int i, int j, int /*delflag*/)
{
  npartner[j] = npartner[i];
  capacity[j] = capacity[i];
  offset[j] = offset[i];
  nlinks0[j] = nlinks0[i];
  nbroken[j] = nbroken[i];
  energy_damage[j] = energy_damage[i];
  energy_friction[j] = energy_friction[i];
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::set_arrays(int i)
{
  npartner[i] = capacity[i] = 0;
  offset[i] = 0;
  nlinks0[i] = nbroken[i] = 0;
  energy_damage[i] = energy_friction[i] = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = npartner[i];
  buf[m++] = nlinks0[i];
  buf[m++] = nbroken[i];
  buf[m++] = energy_damage[i];
  buf[m++] = energy_friction[i];
  buf[m++] = slot_extra;
  const Link *block = links_of(i);
  const double *xb = extras_of(i);
  for (int k = 0; k < npartner[i]; k++) {
    const Link &l = block[k];
    buf[m++] = ubuf(l.partner).d;
    buf[m++] = l.state;
    buf[m++] = l.d0;
    buf[m++] = l.fs[0];
    buf[m++] = l.fs[1];
    buf[m++] = l.fs[2];
    buf[m++] = l.umax;    // or edot: the two share the slot
    buf[m++] = l.strength;
    for (int e = 0; e < slot_extra; e++) buf[m++] = xb[(bigint) k * slot_extra + e];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  nlinks0[nlocal] = static_cast<int>(buf[m++]);
  nbroken[nlocal] = static_cast<int>(buf[m++]);
  energy_damage[nlocal] = buf[m++];
  energy_friction[nlocal] = buf[m++];
  // extra state written with a layout that this store does not have yet (a restart read
  // before the pair style's settings apply) is adopted
  const int nx = static_cast<int>(buf[m++]);
  if (nx > slot_extra) set_slot_extra(nx);
  npartner[nlocal] = capacity[nlocal] = 0;    // the slot's previous owner left its block
  Link *block = reserve(nlocal, n);
  double *xb = extras_of(nlocal);
  npartner[nlocal] = n;
  for (int k = 0; k < n; k++) {
    Link &l = block[k];
    l.partner = static_cast<tagint>(ubuf(buf[m++]).i);
    l.state = static_cast<int>(buf[m++]);
    l.d0 = buf[m++];
    l.fs[0] = buf[m++];
    l.fs[1] = buf[m++];
    l.fs[2] = buf[m++];
    l.umax = buf[m++];
    l.strength = buf[m++];
    for (int e = 0; e < nx; e++) {
      const double value = buf[m++];
      if (e < slot_extra) xb[(bigint) k * slot_extra + e] = value;
    }
    for (int e = nx; e < slot_extra; e++) xb[(bigint) k * slot_extra + e] = 0.0;
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::write_restart(FILE *fp)
{
  flush_pending();    // called on every rank, before the atoms are packed
  if (comm->me == 0) {
    int size = 2 * sizeof(double);
    double values[2] = {static_cast<double>(links_created), gamma_links};
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(values, sizeof(double), 2, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixConcreteLinks::restart(char *buf)
{
  double values[2];
  memcpy(values, buf, 2 * sizeof(double));
  links_created = static_cast<int>(values[0]);
  gamma_links = values[1];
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
  return 1 + NATOM + npartner[i] * (NPACK + slot_extra);
}

/* ---------------------------------------------------------------------- */

int FixConcreteLinks::maxsize_restart()
{
  int localmax = 0;
  for (int i = 0; i < atom->nlocal; i++) localmax = MAX(localmax, npartner[i]);
  return 1 + NATOM + localmax * (NPACK + slot_extra);
}

/* ---------------------------------------------------------------------- */

double FixConcreteLinks::memory_usage()
{
  return (double) nmax * (6 * sizeof(int) + 2 * sizeof(double)) +
      (double) pool.capacity() * sizeof(Link) + (double) xpool.capacity() * sizeof(double);
}
