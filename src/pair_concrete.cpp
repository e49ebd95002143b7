/* ----------------------------------------------------------------------
   concrete-dem: pair_style concrete
   Hentz, Donze and Daudeville, Computers & Structures 82 (2004) 2509-2524.
------------------------------------------------------------------------- */

#include "pair_concrete.h"

#include "atom.h"
#include "comm.h"
#include "concrete_params.h"
#include "domain.h"
#include "error.h"
#include "fix_concrete_links.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace ConcreteDEM;

enum { RATE_NONE, RATE_CEB, RATE_MALVAR, RATE_HENTZ };
// entries of the global vector seen by "compute pair concrete"
enum { LINKS_CREATED, LINKS_INTACT, LINKS_BROKEN, LINKS_SOFTENING, CONTACTS, NCOUNTS };

static constexpr double DEG2RAD = PI / 180.0;

/* ---------------------------------------------------------------------- */

PairConcrete::PairConcrete(LAMMPS *lmp) :
    Pair(lmp), gamma(1.0), links_setup(1), rate_kind(RATE_NONE), coeffs(nullptr),
    kn_scale(nullptr), ratio(nullptr), tan_phi_i(nullptr), tan_phi_c(nullptr), maxrad(0.0),
    links(nullptr), list_create(nullptr)
{
  single_enable = 0;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;    // forces act on owned atoms only: tallied per link
  finitecutflag = 1;
  rate_args[0] = rate_args[1] = rate_args[2] = 0.0;

  nextra = NCOUNTS;
  pvector = new double[nextra];
  for (int m = 0; m < nextra; m++) pvector[m] = 0.0;

  // a placeholder keeps the link store's place in the fix list; init_style() replaces it
  // after a restart file has been read, so the store gets its restart data back
  links_id = "CONCRETE_LINKS_" + std::to_string(instance_me);
  dummy_id = links_id + "_DUMMY";
  modify->add_fix(dummy_id + " all DUMMY");
}

/* ---------------------------------------------------------------------- */

PairConcrete::~PairConcrete()
{
  delete[] pvector;
  if (modify->get_fix_by_id(links_id)) modify->delete_fix(links_id);
  if (modify->get_fix_by_id(dummy_id)) modify->delete_fix(dummy_id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(coeffs);
    memory->destroy(kn_scale);
    memory->destroy(ratio);
    memory->destroy(tan_phi_i);
    memory->destroy(tan_phi_c);
  }
}

/* ---------------------------------------------------------------------- */

void PairConcrete::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(coeffs, n, n, "pair:coeffs");
  memory->create(kn_scale, n, n, "pair:kn_scale");
  memory->create(ratio, n, n, "pair:ratio");
  memory->create(tan_phi_i, n, n, "pair:tan_phi_i");
  memory->create(tan_phi_c, n, n, "pair:tan_phi_c");
}

/* ----------------------------------------------------------------------
   pair_style concrete gamma G [rotation no|yes] [links setup|off] [rate ...]
------------------------------------------------------------------------- */

void PairConcrete::settings(int narg, char **arg)
{
  if (narg < 2 || strcmp(arg[0], "gamma") != 0)
    error->all(FLERR, "Pair style concrete: expected 'gamma G' first (pair_style concrete gamma 1.5)");
  gamma = utils::numeric(FLERR, arg[1], false, lmp);
  if (gamma < 1.0) error->all(FLERR, "Pair style concrete: gamma = {} must be >= 1", gamma);

  links_setup = 1;
  rate_kind = RATE_NONE;
  int iarg = 2;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "rotation") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style concrete rotation", error);
      const std::string val = arg[iarg + 1];
      if (val == "yes")
        error->all(FLERR, "Pair style concrete: 'rotation yes' is not available in this version");
      else if (val != "no")
        error->all(FLERR, "Pair style concrete: rotation '{}' must be 'no' or 'yes'", val);
      iarg += 2;
    } else if (key == "links") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style concrete links", error);
      const std::string val = arg[iarg + 1];
      if (val == "setup")
        links_setup = 1;
      else if (val == "off")
        links_setup = 0;
      else
        error->all(FLERR, "Pair style concrete: links '{}' must be 'setup' or 'off'", val);
      iarg += 2;
    } else if (key == "rate") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style concrete rate", error);
      const std::string kind = arg[iarg + 1];
      iarg += 2;
      if (kind == "none") {
        rate_kind = RATE_NONE;
      } else if (kind == "ceb" || kind == "malvar") {
        rate_kind = kind == "ceb" ? RATE_CEB : RATE_MALVAR;
        if (iarg + 2 > narg || strcmp(arg[iarg], "sigma_cs") != 0)
          error->all(FLERR, "Pair style concrete: rate {} needs 'sigma_cs VALUE'", kind);
        rate_args[0] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (rate_args[0] <= 0.0)
          error->all(FLERR, "Pair style concrete: sigma_cs = {} must be > 0", rate_args[0]);
        iarg += 2;
      } else if (kind == "hentz") {
        rate_kind = RATE_HENTZ;
        rate_args[0] = 1.0 / 38.0;
        rate_args[1] = 5.0e-6;
        rate_args[2] = 1.0;
        while (iarg + 1 < narg) {
          const std::string opt = arg[iarg];
          int m = -1;
          if (opt == "delta") m = 0;
          else if (opt == "edot_s") m = 1;
          else if (opt == "edot_t") m = 2;
          if (m < 0) break;
          rate_args[m] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
          if (rate_args[m] <= 0.0)
            error->all(FLERR, "Pair style concrete: rate hentz {} = {} must be > 0", opt, rate_args[m]);
          iarg += 2;
        }
        if (rate_args[2] <= rate_args[1])
          error->all(FLERR, "Pair style concrete: rate hentz edot_t = {} must exceed edot_s = {}",
                     rate_args[2], rate_args[1]);
      } else {
        error->all(FLERR, "Pair style concrete: unknown rate law '{}' (none, ceb, malvar, hentz)",
                   kind);
      }
    } else {
      error->all(FLERR, "Pair style concrete: unknown keyword '{}'", key);
    }
  }
  set_rate_law();
}

/* ---------------------------------------------------------------------- */

void PairConcrete::set_rate_law()
{
  switch (rate_kind) {
    case RATE_CEB:
      rate = RateLaw::ceb(rate_args[0]);
      break;
    case RATE_MALVAR:
      rate = RateLaw::malvar(rate_args[0]);
      break;
    case RATE_HENTZ:
      rate = RateLaw::hentz(rate_args[0], rate_args[1], rate_args[2]);
      break;
    default:
      rate = RateLaw();
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J keyword value ...   or   pair_coeff I J file.concrete
------------------------------------------------------------------------- */

void PairConcrete::coeff(int narg, char **arg)
{
  if (narg < 3) utils::missing_cmd_args(FLERR, "pair_coeff (pair style concrete)", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  MaterialParameters p;
  std::string where = "pair_coeff";
  try {
    if (narg == 3) {
      where = arg[2];
      p = read_parameter_file(arg[2]);
    } else {
      if ((narg - 2) % 2 != 0)
        error->all(FLERR, "Pair style concrete: pair_coeff expects 'keyword value' pairs");
      for (int iarg = 2; iarg < narg; iarg += 2) set_parameter(p, arg[iarg], arg[iarg + 1], where);
      require_all(p, where);
    }
  } catch (ParameterError &e) {
    error->all(FLERR, "Pair style concrete: {}", e.what());
  }

  Coeffs c;
  double *field[] = {&c.E, &c.nu, &c.alpha, &c.beta, &c.chi, &c.T, &c.c, &c.phi_i, &c.phi_c, &c.zeta};
  for (int k = 0; k < 10; k++) *field[k] = p.value[k];
  check_coeffs(c, where);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      coeffs[i][j] = c;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairConcrete::check_coeffs(const Coeffs &c, const std::string &where)
{
  if (c.E <= 0.0) error->all(FLERR, "Pair style concrete ({}): E = {} must be > 0", where, c.E);
  if (c.alpha <= 0.0 || c.beta <= 0.0 || c.chi < 0.0)
    error->all(FLERR, "Pair style concrete ({}): alpha = {}, beta = {} must be > 0, chi = {} >= 0",
               where, c.alpha, c.beta, c.chi);
  if (c.nu <= -1.0 || c.nu >= 1.0 / c.alpha)
    error->all(FLERR, "Pair style concrete ({}): nu = {} must lie in (-1, 1/alpha = {})", where,
               c.nu, 1.0 / c.alpha);
  if (c.T < 0.0) error->all(FLERR, "Pair style concrete ({}): T = {} must be >= 0", where, c.T);
  if (c.c < 0.0) error->all(FLERR, "Pair style concrete ({}): c = {} must be >= 0", where, c.c);
  if (c.zeta < 0.0)
    error->all(FLERR, "Pair style concrete ({}): zeta = {} must be >= 0", where, c.zeta);
  if (c.phi_i < 0.0 || c.phi_i >= 90.0)
    error->all(FLERR, "Pair style concrete ({}): phi_i = {} must lie in [0, 90) degrees", where,
               c.phi_i);
  if (c.phi_c < 0.0 || c.phi_c >= 90.0)
    error->all(FLERR, "Pair style concrete ({}): phi_c = {} must lie in [0, 90) degrees", where,
               c.phi_c);
}

/* ---------------------------------------------------------------------- */

void PairConcrete::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Pair style concrete requires atom attributes radius and rmass "
                      "(atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair style concrete requires 'comm_modify vel yes'");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Pair style concrete requires an atom map to find link partners: add "
                      "'atom_modify map array' (or hash) before the box is created");

  // largest radius now; links never reach beyond gamma * 2 * maxrad
  double onemax = 0.0;
  for (int i = 0; i < atom->nlocal; i++) onemax = MAX(onemax, atom->radius[i]);
  MPI_Allreduce(&onemax, &maxrad, 1, MPI_DOUBLE, MPI_MAX, world);

  // occasional full list out to the interaction range, for link creation
  auto req = neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL);
  req->set_id(1);

  if (!links) {
    links = dynamic_cast<FixConcreteLinks *>(
        modify->replace_fix(dummy_id, links_id + " all CONCRETE_LINKS", 1));
    if (!links) error->all(FLERR, "Pair style concrete: could not create its link store");
  }
  links->pair = this;
}

/* ---------------------------------------------------------------------- */

void PairConcrete::init_list(int id, NeighList *ptr)
{
  if (id == 1) list_create = ptr;
  else list = ptr;
}

/* ---------------------------------------------------------------------- */

double PairConcrete::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair style concrete: pair_coeff missing for atom types {} {}", i, j);
  const Coeffs &c = coeffs[i][j];
  const double r = stiffness_ratio(c.nu, {c.alpha, c.beta, c.chi});
  kn_scale[i][j] = kn_scale[j][i] = c.E * (c.alpha + r) / (c.beta + c.chi * r);
  ratio[i][j] = ratio[j][i] = r;
  tan_phi_i[i][j] = tan_phi_i[j][i] = tan(c.phi_i * DEG2RAD);
  tan_phi_c[i][j] = tan_phi_c[j][i] = tan(c.phi_c * DEG2RAD);
  coeffs[j][i] = c;

  // the communication cutoff must hold the longest link: its partner must be a ghost atom
  const double cut = gamma * 2.0 * maxrad;
  return cut > 0.0 ? cut : 1.0e-10;
}

/* ----------------------------------------------------------------------
   every pair with D <= gamma (Ra + Rb) becomes a link (Eq. 1), once
------------------------------------------------------------------------- */

void PairConcrete::create_links_if_requested()
{
  if (!links_setup || links->links_created) return;

  neighbor->build_one(list_create);
  links->clear();

  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  const int inum = list_create->inum;
  int *ilist = list_create->ilist;
  int *numneigh = list_create->numneigh;
  int **firstneigh = list_create->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      const double D = sqrt(dx * dx + dy * dy + dz * dz);
      if (D > gamma * (radius[i] + radius[j])) continue;
      bool seen = false;    // a periodic image of a partner already linked
      for (int k = 0; k < links->npartner[i]; k++) seen |= links->partner[i][k] == tag[j];
      if (!seen) links->add_link(i, tag[j], D);
    }
  }
  // partners in ID order: the sums over links do not depend on the neighbor list, so the
  // same assembly gives the same numbers on any number of ranks
  for (int i = 0; i < atom->nlocal; i++) links->sort_links(i);
  links->links_created = 1;

  double one[NCOUNTS], counts[NCOUNTS];
  count_links_local(one);
  MPI_Allreduce(one, counts, NCOUNTS, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "pair concrete: created {:.0f} links (gamma = {})\n",
                   counts[LINKS_CREATED], gamma);
}

/* ----------------------------------------------------------------------
   this rank's counts, each link counted on the atom with the lower ID
------------------------------------------------------------------------- */

void PairConcrete::count_links_local(double *one)
{
  constexpr int NV = FixConcreteLinks::NVALUE;
  tagint *tag = atom->tag;
  for (int m = 0; m < NCOUNTS; m++) one[m] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < links->npartner[i]; k++) {
      if (links->partner[i][k] < tag[i]) continue;
      const int state = static_cast<int>(links->values[i][k * NV + FixConcreteLinks::STATE]);
      one[LINKS_CREATED] += 1.0;
      if (state == FixConcreteLinks::BROKEN) one[LINKS_BROKEN] += 1.0;
      else one[LINKS_INTACT] += 1.0;
      if (state == FixConcreteLinks::SOFTENING) one[LINKS_SOFTENING] += 1.0;
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairConcrete::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  // history does not move during setup: the stored shear force already holds the increment
  // of the last step, so setup (of a run or after read_restart) reproduces the last forces
  const bool advance = !update->setupflag;
  const double dt_shear = advance ? dt : 0.0;
  constexpr int NV = FixConcreteLinks::NVALUE;

  double contacts = 0.0;

  for (int i = 0; i < nlocal; i++) {
    for (int k = 0; k < links->npartner[i]; k++) {
      const tagint jtag = links->partner[i][k];
      int j = atom->map(jtag);
      if (j < 0)
        error->one(FLERR,
                   "Pair style concrete: partner {} of atom {} is not an owned or ghost atom on "
                   "this rank: the communication cutoff is too short for the longest link; "
                   "increase it with 'comm_modify cutoff'",
                   jtag, tag[i]);
      j = domain->closest_image(i, j);

      // pair ordered by atom ID so both copies of the link see the same numbers
      const bool i_is_a = tag[i] < jtag;
      const int a = i_is_a ? i : j, b = i_is_a ? j : i;
      const Vec3 dx = {x[b][0] - x[a][0], x[b][1] - x[a][1], x[b][2] - x[a][2]};
      const Vec3 dv = {v[b][0] - v[a][0], v[b][1] - v[a][1], v[b][2] - v[a][2]};
      const double D = norm(dx);
      const Vec3 n = (1.0 / D) * dx;

      const int it = type[a], jt = type[b];
      const Coeffs &cf = coeffs[it][jt];
      const double S = interaction_surface(radius[a], radius[b]);

      double *lv = &links->values[i][k * NV];
      const double D0 = lv[FixConcreteLinks::D0];
      const int state0 = static_cast<int>(lv[FixConcreteLinks::STATE]);
      LinkNormalState st;
      st.u_max = lv[FixConcreteLinks::UMAX];
      st.strength = lv[FixConcreteLinks::STRENGTH];
      st.softening = state0 == FixConcreteLinks::SOFTENING;
      st.broken = state0 == FixConcreteLinks::BROKEN;
      Vec3 Fs = {lv[FixConcreteLinks::FSX], lv[FixConcreteLinks::FSY], lv[FixConcreteLinks::FSZ]};

      const Vec3 vt = dv - dot(dv, n) * n;    // no spin terms: rotations are inhibited
      double N = 0.0, energy = 0.0;
      if (!st.broken) {
        const double Kn = kn_scale[it][jt] * S / D0;
        const double Ks = ratio[it][jt] * Kn;
        const double u = D - D0;
        const double TS = cf.T * S * rate.dif(pair_strain_rate(dx, dv));
        N = link_normal_force(u, Kn, TS, cf.zeta, st);
        if (!st.broken) {
          Fs = update_shear(Fs, n, dt_shear * vt, Ks, link_shear_cap(cf.c, S, N, tan_phi_i[it][jt]));
          energy = 0.5 * N * u + (Ks > 0.0 ? 0.5 * dot(Fs, Fs) / Ks : 0.0);
        } else {
          Fs = {0.0, 0.0, 0.0};
        }
      }
      if (st.broken) {
        // a broken link acts as a contact with reference distance min(D0, Ra + Rb)
        const double Dref = contact_reference_distance(radius[a] + radius[b], true, D0);
        const double Kn = kn_scale[it][jt] * S / Dref;
        const double Ks = ratio[it][jt] * Kn;
        N = contact_normal_force(D, Dref, Kn);
        if (N == 0.0) {
          Fs = {0.0, 0.0, 0.0};
        } else {
          Fs = update_shear(Fs, n, dt_shear * vt, Ks, contact_shear_cap(N, tan_phi_c[it][jt]));
          energy = 0.5 * N * (D - Dref) + (Ks > 0.0 ? 0.5 * dot(Fs, Fs) / Ks : 0.0);
          if (i_is_a) contacts += 1.0;
        }
      }

      // force on b: -N n + Fs; on a the opposite
      const Vec3 fb = Fs - N * n;
      const Vec3 fi = i_is_a ? (-1.0) * fb : fb;
      f[i][0] += fi.x;
      f[i][1] += fi.y;
      f[i][2] += fi.z;
      if (evflag) {
        const double sgn = i_is_a ? -1.0 : 1.0;    // x_i - x_j
        ev_tally_xyz_full(i, energy, 0.0, fi.x, fi.y, fi.z, sgn * dx.x, sgn * dx.y, sgn * dx.z);
      }

      if (advance) {
        lv[FixConcreteLinks::FSX] = Fs.x;
        lv[FixConcreteLinks::FSY] = Fs.y;
        lv[FixConcreteLinks::FSZ] = Fs.z;
        lv[FixConcreteLinks::UMAX] = st.u_max;
        lv[FixConcreteLinks::STRENGTH] = st.strength;
        lv[FixConcreteLinks::STATE] = st.broken      ? FixConcreteLinks::BROKEN
            : st.softening                           ? FixConcreteLinks::SOFTENING
                                                     : FixConcreteLinks::INTACT;
      }
    }
  }

  // counts for "compute pair concrete" (summed over ranks by the compute)
  count_links_local(pvector);
  pvector[CONTACTS] = contacts;
}

/* ----------------------------------------------------------------------
   the current forces of one stored link or contact, from the same law as compute()
------------------------------------------------------------------------- */

void PairConcrete::link_view(int i, int k, LinkView &view)
{
  constexpr int NV = FixConcreteLinks::NVALUE;
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *type = atom->type;
  const tagint jtag = links->partner[i][k];
  int j = atom->map(jtag);
  if (j < 0)
    error->one(FLERR, "Pair style concrete: partner {} of atom {} is not an owned or ghost atom",
               jtag, tag[i]);
  j = domain->closest_image(i, j);
  const bool i_is_a = tag[i] < jtag;
  const int a = i_is_a ? i : j, b = i_is_a ? j : i;
  const Vec3 dx = {x[b][0] - x[a][0], x[b][1] - x[a][1], x[b][2] - x[a][2]};
  const double *lv = &links->values[i][k * NV];

  view.tag_a = tag[a];
  view.tag_b = tag[b];
  view.state = static_cast<int>(lv[FixConcreteLinks::STATE]);
  view.D0 = lv[FixConcreteLinks::D0];
  view.D = norm(dx);
  view.Fs = norm(Vec3{lv[FixConcreteLinks::FSX], lv[FixConcreteLinks::FSY], lv[FixConcreteLinks::FSZ]});
  view.u_max = lv[FixConcreteLinks::UMAX];
  view.strength = lv[FixConcreteLinks::STRENGTH];

  const int it = type[a], jt = type[b];
  const double S = interaction_surface(radius[a], radius[b]);
  const double rsum = radius[a] + radius[b];
  if (view.state == FixConcreteLinks::INTACT || view.state == FixConcreteLinks::SOFTENING) {
    const double Kn = kn_scale[it][jt] * S / view.D0;
    LinkNormalState st;    // a copy: the stored state does not change
    st.u_max = view.u_max;
    st.strength = view.strength;
    st.softening = view.state == FixConcreteLinks::SOFTENING;
    // an intact link after compute() is below its strength: elastic
    view.N = st.softening ? link_normal_force(view.D - view.D0, Kn, st.strength, coeffs[it][jt].zeta, st)
                          : Kn * (view.D - view.D0);
  } else {
    const bool was_linked = view.state == FixConcreteLinks::BROKEN;
    const double Dref = contact_reference_distance(rsum, was_linked, view.D0);
    view.N = contact_normal_force(view.D, Dref, kn_scale[it][jt] * S / Dref);
  }
}

/* ---------------------------------------------------------------------- */

void PairConcrete::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&coeffs[i][j], sizeof(Coeffs), 1, fp);
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairConcrete::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) utils::sfread(FLERR, &coeffs[i][j], sizeof(Coeffs), 1, fp, nullptr, error);
        MPI_Bcast(&coeffs[i][j], sizeof(Coeffs), MPI_BYTE, 0, world);
      }
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairConcrete::write_restart_settings(FILE *fp)
{
  fwrite(&gamma, sizeof(double), 1, fp);
  fwrite(&links_setup, sizeof(int), 1, fp);
  fwrite(&rate_kind, sizeof(int), 1, fp);
  fwrite(rate_args, sizeof(double), 3, fp);
}

/* ---------------------------------------------------------------------- */

void PairConcrete::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &gamma, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &links_setup, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &rate_kind, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, rate_args, sizeof(double), 3, fp, nullptr, error);
  }
  MPI_Bcast(&gamma, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&links_setup, 1, MPI_INT, 0, world);
  MPI_Bcast(&rate_kind, 1, MPI_INT, 0, world);
  MPI_Bcast(rate_args, 3, MPI_DOUBLE, 0, world);
  set_rate_law();
}

/* ---------------------------------------------------------------------- */

double PairConcrete::memory_usage()
{
  return Pair::memory_usage();
}
