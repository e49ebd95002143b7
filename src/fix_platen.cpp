/* ----------------------------------------------------------------------
   concrete-dem: fix platen (doc/fix_platen.md)
------------------------------------------------------------------------- */

#include "fix_platen.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_platen_bar.h"
#include "fix_platen_wall.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "loading.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cstring>
#include <limits>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using ConcreteDEM::Lateral;
using ConcreteDEM::Outside;
using ConcreteDEM::ParameterError;
using ConcreteDEM::VelocityTable;

// 1: time origin, displacement (lateral held); 2: and the lateral mode (0 held, 1 free);
// 3: and 1 with a bar, followed by the bar's state (PlatenBar::state), or 0;
// 4: after the lateral mode, 1 for face wall followed by its state (PlatenWall::state), or 0,
//    then the bar's flag and state
static constexpr double RESTART_FORMAT = 4.0;

/* ---------------------------------------------------------------------- */

FixPlaten::FixPlaten(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), axis(-1), lateral(Lateral::held), dtv(0.0), dtf(0.0), ivar(-1), shift(0.0),
    time_origin(0.0), time_now(0.0), velocity_now(0.0), displacement(0.0), force_local(0.0),
    force_all(0.0), force_reduced(false)
{
  std::string file;
  int column = 1;
  double scale = 1.0;
  Outside outside = Outside::hold;
  bool outside_given = false;
  std::vector<std::string> table_options;    // given table-only keywords, for messages
  bool shift_given = false;
  bool lateral_given = false;
  bar = std::make_unique<PlatenBar>(lmp, id);
  wall = std::make_unique<PlatenWall>(lmp, id);

  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "fix platen " + key, error);
    const std::string value = arg[iarg + 1];
    if (key == "axis") {
      if (value == "x")
        axis = 0;
      else if (value == "y")
        axis = 1;
      else if (value == "z")
        axis = 2;
      else
        error->all(FLERR, "Fix platen: axis '{}' must be x, y or z", value);
      iarg += 2;
    } else if (key == "velocity") {
      if (!file.empty() || !varname.empty())
        error->all(FLERR, "Fix platen: keyword 'velocity' given twice");
      if (value == "table") {
        if (iarg + 2 >= narg) utils::missing_cmd_args(FLERR, "fix platen velocity table", error);
        file = arg[iarg + 2];
        iarg += 3;
      } else if (utils::strmatch(value, "^v_.")) {
        varname = value.substr(2);
        iarg += 2;
      } else {
        error->all(FLERR, "Fix platen: velocity '{}' must be 'table FILE' or 'v_name'", value);
      }
    } else if (key == "lateral") {
      try {
        lateral = ConcreteDEM::parse_lateral(value, "Fix platen");
      } catch (ParameterError &e) {
        error->all(FLERR, "{}", e.what());
      }
      lateral_given = true;
      iarg += 2;
    } else if (key == "column") {
      column = utils::inumeric(FLERR, value, false, lmp);
      if (column < 1) error->all(FLERR, "Fix platen: column {} must be >= 1", column);
      table_options.push_back(key);
      iarg += 2;
    } else if (key == "scale") {
      scale = utils::numeric(FLERR, value, false, lmp);
      table_options.push_back(key);
      iarg += 2;
    } else if (key == "shift") {
      shift = utils::numeric(FLERR, value, false, lmp);
      table_options.push_back(key);
      shift_given = true;
      iarg += 2;
    } else if (key == "outside") {
      try {
        outside = ConcreteDEM::parse_outside(value, "Fix platen");
      } catch (ParameterError &e) {
        error->all(FLERR, "{}", e.what());
      }
      table_options.push_back(key);
      outside_given = true;
      iarg += 2;
    } else {
      int next = wall->parse(iarg, narg, arg);
      if (next == iarg) next = bar->parse(iarg, narg, arg);
      if (next == iarg) error->all(FLERR, "Fix platen: unknown keyword '{}'", key);
      iarg = next;
    }
  }
  if (axis < 0) error->all(FLERR, "Fix platen: missing keyword 'axis x|y|z'");
  const bool with_bar = bar->requested();
  if (with_bar && !(file.empty() && varname.empty()))
    error->all(FLERR, "Fix platen: keywords 'velocity' and 'bar' exclude each other");
  if (file.empty() && varname.empty() && !with_bar)
    error->all(FLERR,
               "Fix platen: missing keyword 'velocity table FILE' or 'velocity v_name' (or 'bar "
               "input PULSE|output')");
  if (!with_bar && !bar->first_keyword().empty())
    error->all(FLERR, "Fix platen: keyword '{}' applies to 'bar' only", bar->first_keyword());
  if (!varname.empty() && !table_options.empty())
    error->all(FLERR, "Fix platen: keyword '{}' applies to 'velocity table' only",
               table_options.front());
  if (with_bar && shift_given)
    error->all(FLERR, "Fix platen: keyword 'shift' applies to 'velocity table' only (bars: delay)");

  if (with_bar) {
    std::vector<std::string> bar_table_options = table_options;
    bar->create(column, scale, outside, outside_given, bar_table_options);
  } else {
    bar.reset();
  }
  if (!file.empty()) {
    // read by rank 0; its rows, or the reader's message, go to every rank
    table = std::make_unique<VelocityTable>(
        read_table_everywhere(lmp, file, column, scale, outside, "velocity"));
    if (comm->me == 0)
      utils::logmesg(lmp, "Fix platen {}: velocity table {} column {}, {} rows, t = {} to {}\n", id,
                     file, column, table->rows(), table->first_time(), table->last_time());
  }

  // face wall: held and free are the limits of friction, infinite and none
  wall->create(groupbit, axis,
               lateral == Lateral::held ? std::numeric_limits<double>::infinity() : 0.0,
               lateral_given, bar ? bar->side() : 0);
  if (!wall->is_wall()) wall.reset();

  time_origin = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  time_now = shift;

  vector_flag = 1;
  size_vector = bar ? static_cast<int>(PlatenBar::SIZE) : 4;
  global_freq = 1;
  extvector = -1;
  // the forces are extensive
  extlist = new int[size_vector];
  for (int k = 0; k < size_vector; k++) extlist[k] = (k == 0 || k == PlatenBar::FACE_FORCE);
  time_integrate = wall ? 0 : 1;    // a face wall moves no element
  time_depend = 1;
  restart_global = 1;
  if (wall) {
    restart_peratom = 1;
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
  }
}

/* ---------------------------------------------------------------------- */

FixPlaten::~FixPlaten()
{
  if (wall) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  delete[] extlist;
}

/* ---------------------------------------------------------------------- */

int FixPlaten::setmask()
{
  int mask = INITIAL_INTEGRATE | POST_FORCE | MIN_POST_FORCE;
  if (lateral == Lateral::free && !wall) mask |= FINAL_INTEGRATE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixPlaten::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix platen does not support run_style respa");
  if (!varname.empty()) {
    ivar = input->variable->find(varname.c_str());
    if (ivar < 0)
      error->all(FLERR, "Fix platen: variable '{}' of 'velocity v_{}' does not exist", varname,
                 varname);
    if (!input->variable->equalstyle(ivar))
      error->all(FLERR, "Fix platen: variable '{}' of 'velocity v_{}' must be equal-style", varname,
                 varname);
  }
  if (!wall) check_other_fixes();
  reset_dt();
}

/* ----------------------------------------------------------------------
   lateral free: the lateral components follow velocity Verlet, as fix nve does
------------------------------------------------------------------------- */

void FixPlaten::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

/* ----------------------------------------------------------------------
   the platen moves its elements itself: a second integrator on them would move them twice.
   Fixes before this one in post_force change the forces the platen sums: a warning.
------------------------------------------------------------------------- */

void FixPlaten::check_other_fixes()
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  bool before = true;
  for (auto *other : modify->get_fix_list()) {
    if (other == this) {
      before = false;
      continue;
    }
    const bool integrates = other->time_integrate;
    const bool forces_first = before && (modify->get_fix_mask(other) & POST_FORCE);
    if (!integrates && !forces_first) continue;
    bigint shared_local = 0, shared = 0;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && (mask[i] & other->groupbit)) shared_local++;
    MPI_Allreduce(&shared_local, &shared, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (shared == 0) continue;
    if (integrates)
      error->all(FLERR,
                 "Fix platen {}: {} of its elements are also integrated by fix {} ({}); the "
                 "platen moves its elements itself: apply the integrator to the other elements "
                 "only (e.g. group inner subtract all {})",
                 id, shared, other->id, other->style, group->names[igroup]);
    else if (comm->me == 0)
      error->warning(FLERR,
                     "Fix platen {}: fix {} ({}) is defined before it and changes the forces on "
                     "{} of its elements: the platen force includes that change. Define it after "
                     "fix platen, or on the other elements, to report interaction forces only",
                     id, other->id, other->style, shared);
  }
}

/* ----------------------------------------------------------------------
   the platen's time t: simulation time since the fix was defined, plus shift. From
   update->atime, so that it stays right when the time step changes between runs.
------------------------------------------------------------------------- */

double FixPlaten::platen_time() const
{
  const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  return now - time_origin + shift;
}

/* ---------------------------------------------------------------------- */

double FixPlaten::velocity_at(double t)
{
  if (table) {
    try {
      return table->velocity(t);
    } catch (ParameterError &e) {
      error->all(FLERR, "Fix platen {}: {}", id, e.what());
    }
  }
  modify->clearstep_compute();
  const double v = input->variable->compute_equal(ivar);
  modify->addstep_compute(update->ntimestep + 1);
  return v;
}

/* ----------------------------------------------------------------------
   axial velocity velocity_now, no spin; lateral velocity zero (held) or the element's own
   (free): along the axis a translating rigid body
------------------------------------------------------------------------- */

void FixPlaten::set_velocities()
{
  double **v = atom->v;
  double **omega = atom->omega_flag ? atom->omega : nullptr;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool held = lateral == Lateral::held;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (held) v[i][0] = v[i][1] = v[i][2] = 0.0;
    v[i][axis] = velocity_now;
    if (omega) omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
  }
}

/* ----------------------------------------------------------------------
   lateral free: half a step of the lateral velocities with the forces, v += dt/2 f/m
------------------------------------------------------------------------- */

void FixPlaten::lateral_kick()
{
  double **v = atom->v;
  double **f = atom->f;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    for (int d = 0; d < 3; d++)
      if (d != axis) v[i][d] += dtfm * f[i][d];
  }
}

void FixPlaten::final_integrate()
{
  if (lateral == Lateral::free && !wall) lateral_kick();
}

/* ---------------------------------------------------------------------- */

void FixPlaten::setup(int vflag)
{
  time_now = platen_time();
  if (bar) {
    bar->check(groupbit, axis, group->names[igroup],
               wall ? wall->stiffness_near(groupbit, displacement) : -1.0);
    post_force(vflag);    // the face velocity follows from the force
  } else {
    velocity_now = velocity_at(time_now);
    if (!wall) set_velocities();
    post_force(vflag);
  }
  if (wall) {
    const bigint n = wall->touching();
    if (comm->me == 0)
      utils::logmesg(lmp, "Fix platen {}: face wall at {:.9g}, {} elements touch it\n", id,
                     wall->plane0() + displacement, n);
  }
}

/* ----------------------------------------------------------------------
   called after update->ntimestep was advanced: move from time_now to the new step's time.
   Table: the exact integral of the interpolated velocity. Variable: trapezoid of its values at
   the two steps (exact for a variable linear in time between steps). Bar: the incident part
   integrated exactly, the force of the last step held (explicit, hopkinson.h); the velocity
   during the force computation is the bar's with that force, post_force() sets the new one.
------------------------------------------------------------------------- */

void FixPlaten::initial_integrate(int /*vflag*/)
{
  const double t = platen_time();
  double v = 0.0, step = 0.0;
  if (bar) {
    v = bar->axial_velocity(t);
    step = bar->axial_step(time_now, t);
  } else if (table) {
    v = velocity_at(t);
    try {
      step = table->displacement(time_now, t);
    } catch (ParameterError &e) {
      error->all(FLERR, "Fix platen {}: {}", id, e.what());
    }
  } else {
    v = velocity_at(t);
    step = 0.5 * (velocity_now + v) * (t - time_now);
  }
  time_now = t;
  velocity_now = v;
  displacement += step;
  if (wall) return;    // the plane moves; the elements move by their own integrator

  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  if (lateral == Lateral::free) {
    lateral_kick();
    double **vel = atom->v;
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit)
        for (int d = 0; d < 3; d++)
          if (d != axis) x[i][d] += dtv * vel[i][d];
  }
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) x[i][axis] += step;
  set_velocities();
}

/* ----------------------------------------------------------------------
   the force of the specimen on the platen along +axis (loading.h): the sum of the forces on
   the platen's elements, complete after reverse communication. The forces are not changed.
------------------------------------------------------------------------- */

void FixPlaten::measure_force()
{
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  force_local = 0.0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) force_local += f[i][axis];
  force_reduced = false;
}

double FixPlaten::reduced_force()
{
  if (!force_reduced) {
    MPI_Allreduce(&force_local, &force_all, 1, MPI_DOUBLE, MPI_SUM, world);
    force_reduced = true;
  }
  return force_all;
}

/* ----------------------------------------------------------------------
   with a bar, the face of this step: its force gives its velocity (and the gauges)
------------------------------------------------------------------------- */

void FixPlaten::post_force(int /*vflag*/)
{
  if (wall) {
    force_local = wall->apply(groupbit, displacement, update->dt, !update->setupflag);
    force_reduced = false;
  } else {
    measure_force();
  }
  if (!bar) return;
  bar->face(time_now, reduced_force());
  velocity_now = bar->axial_velocity(time_now);
  if (!wall) set_velocities();
}

/* ----------------------------------------------------------------------
   energy minimization: the platen stands still along its axis. Its force is measured, then
   the forces on its elements are zeroed so that the minimizer does not move them (as fix
   setforce 0 0 0 does): all components when held, the axial one when free (its elements
   relax across the axis).
------------------------------------------------------------------------- */

void FixPlaten::min_setup(int vflag)
{
  min_post_force(vflag);
}

void FixPlaten::min_post_force(int /*vflag*/)
{
  if (wall) {
    // the plane stands still; its contact forces act, the shear history does not advance
    force_local = wall->apply(groupbit, displacement, 0.0, false);
    force_reduced = false;
    return;
  }
  measure_force();
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool held = lateral == Lateral::held;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (held)
      f[i][0] = f[i][1] = f[i][2] = 0.0;
    else
      f[i][axis] = 0.0;
  }
}

/* ---------------------------------------------------------------------- */

double FixPlaten::compute_vector(int n)
{
  if (n == 0) return reduced_force();
  if (n == 1) return velocity_now;
  if (n == 2) return displacement;
  if (n == 3) return time_now;
  return bar ? bar->output(n) : 0.0;
}

/* ----------------------------------------------------------------------
   global state: the time origin, the displacement reached and the lateral mode (the mode of
   the new definition applies; a different one is warned about), and a bar's state
------------------------------------------------------------------------- */

void FixPlaten::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    std::vector<double> list = {RESTART_FORMAT, time_origin, displacement,
                                lateral == Lateral::free ? 1.0 : 0.0, wall ? 1.0 : 0.0};
    if (wall) {
      const auto state = wall->state();
      list.insert(list.end(), state.begin(), state.end());
    }
    list.push_back(bar ? 1.0 : 0.0);
    if (bar) {
      const auto state = bar->state();
      list.insert(list.end(), state.begin(), state.end());
    }
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixPlaten::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  if (list[0] != 1.0 && list[0] != 2.0 && list[0] != 3.0 && list[0] != RESTART_FORMAT)
    error->all(FLERR, "Fix platen {}: restart data of an unknown format ({})", id, list[0]);
  time_origin = list[1];
  displacement = list[2];
  const Lateral written = (list[0] >= 2.0 && list[3] == 1.0) ? Lateral::free : Lateral::held;
  if (written != lateral && comm->me == 0)
    error->warning(FLERR,
                   "Fix platen {}: the restart file was written with lateral {}, the fix is now "
                   "defined with lateral {}: lateral {} applies",
                   id, ConcreteDEM::lateral_name(written), ConcreteDEM::lateral_name(lateral),
                   ConcreteDEM::lateral_name(lateral));
  // format 4: the face, then the bar
  int next = 4;
  const bool written_wall = list[0] >= 4.0 && list[4] == 1.0;
  if (list[0] >= 4.0) next = 5;
  if (written_wall != static_cast<bool>(wall))
    error->all(FLERR,
               "Fix platen {}: the restart file was written with face {}, the fix is now "
               "defined with face {}",
               id, written_wall ? "wall" : "layer", wall ? "wall" : "layer");
  if (wall) {
    wall->restore(list + next);
    next += 2;
  }
  const bool written_bar = list[0] >= 3.0 && list[next] == 1.0;
  if (written_bar && bar) {
    bar->restore(list + next + 1);
  } else if (written_bar != static_cast<bool>(bar) && comm->me == 0) {
    error->warning(FLERR,
                   "Fix platen {}: the restart file was written {} a bar, the fix is now defined "
                   "{} one: {}",
                   id, written_bar ? "with" : "without", bar ? "with" : "without",
                   bar ? "the bar starts at rest, its gauges record from now on"
                       : "the bar's state is ignored");
  }
}

/* ----------------------------------------------------------------------
   face wall: the per-element shear history (fix_platen_wall.cpp)
------------------------------------------------------------------------- */

void FixPlaten::grow_arrays(int nmax)
{
  if (wall) wall->grow_arrays(nmax);
}

void FixPlaten::copy_arrays(int i, int j, int /*delflag*/)
{
  if (wall) wall->copy_arrays(i, j);
}

void FixPlaten::set_arrays(int i)
{
  if (wall) wall->set_arrays(i);
}

int FixPlaten::pack_exchange(int i, double *buf)
{
  return wall ? wall->pack_exchange(i, buf) : 0;
}

int FixPlaten::unpack_exchange(int nlocal, double *buf)
{
  return wall ? wall->unpack_exchange(nlocal, buf) : 0;
}

int FixPlaten::pack_restart(int i, double *buf)
{
  return wall ? wall->pack_restart(i, buf) : 0;
}

void FixPlaten::unpack_restart(int nlocal, int nth)
{
  if (wall) wall->unpack_restart(nlocal, nth);
}

int FixPlaten::size_restart(int /*nlocal*/)
{
  return wall ? PlatenWall::HISTORY + 1 : 0;
}

int FixPlaten::maxsize_restart()
{
  return wall ? PlatenWall::HISTORY + 1 : 0;
}
