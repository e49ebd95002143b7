/* ----------------------------------------------------------------------
   concrete-dem: the virtual Hopkinson bar of fix platen (doc/fix_platen.md, hopkinson.h)
------------------------------------------------------------------------- */

#include "fix_platen_bar.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_concrete_links.h"
#include "force.h"
#include "hopkinson.h"
#include "pair_concrete.h"
#include "update.h"

#include <cmath>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

using namespace LAMMPS_NS;
using ConcreteDEM::BarEnd;
using ConcreteDEM::BarMaterial;
using ConcreteDEM::IncidentPulse;
using ConcreteDEM::Outside;
using ConcreteDEM::ParameterError;
using ConcreteDEM::VelocityTable;
using ConcreteDEM::VirtualBar;

/* ---------------------------------------------------------------------- */

void LAMMPS_NS::stop_on_root_message(LAMMPS *lmp, std::string message, const std::string &prefix)
{
  int length = static_cast<int>(message.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, lmp->world);
  if (length == 0) return;
  message.resize(length);
  MPI_Bcast(&message[0], length, MPI_CHAR, 0, lmp->world);
  lmp->error->all(FLERR, "{}: {}", prefix, message);
}

/* ---------------------------------------------------------------------- */

VelocityTable LAMMPS_NS::read_table_everywhere(LAMMPS *lmp, const std::string &file, int column,
                                               double scale, Outside outside,
                                               const std::string &quantity)
{
  std::vector<double> t, v;
  std::string message;
  MPI_Comm world = lmp->world;
  if (lmp->comm->me == 0) {
    try {
      const auto rows = ConcreteDEM::read_velocity_table(file, column, scale, outside, quantity);
      t = rows.times();
      v = rows.velocities();
    } catch (ParameterError &e) {
      message = e.what();
    }
  }
  stop_on_root_message(lmp, message, "Fix platen");
  int rows = static_cast<int>(t.size());
  MPI_Bcast(&rows, 1, MPI_INT, 0, world);
  t.resize(rows);
  v.resize(rows);
  MPI_Bcast(t.data(), rows, MPI_DOUBLE, 0, world);
  MPI_Bcast(v.data(), rows, MPI_DOUBLE, 0, world);
  return VelocityTable(t, v, outside, file, {}, quantity);
}

/* ---------------------------------------------------------------------- */

PlatenBar::PlatenBar(LAMMPS *lmp, const std::string &fix_id) :
    Pointers(lmp), id(fix_id), E(BarMaterial().E), rho(BarMaterial().rho),
    diameter(BarMaterial().diameter), gauge(0.0), delay(0.0), rise(-1.0), rise_given(false),
    direction(1), face_force(0.0), velocity(0.0), sigma_i(0.0), eps_i(0.0), eps_r(0.0), eps_t(0.0),
    side_checked(false)
{
}

PlatenBar::~PlatenBar() = default;

/* ----------------------------------------------------------------------
   bar input striker V0 LP | trapezoid S0 TR TP TF | table FILE, bar output,
   bar_E, bar_rho, bar_diameter, gauge, delay, direction, rise
------------------------------------------------------------------------- */

int PlatenBar::parse(int iarg, int narg, char **arg)
{
  const std::string key = arg[iarg];
  static const char *const numbers[] = {"bar_E", "bar_rho", "bar_diameter",
                                        "gauge", "delay",   "rise"};
  const bool number = std::find_if(std::begin(numbers), std::end(numbers), [&](const char *k) {
                        return key == k;
                      }) != std::end(numbers);
  if (key != "bar" && key != "direction" && !number) return iarg;
  if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "fix platen " + key, error);
  const std::string value = arg[iarg + 1];
  if (key != "bar" && first_key.empty()) first_key = key;

  if (key == "bar") {
    if (!end_word.empty()) error->all(FLERR, "Fix platen: keyword 'bar' given twice");
    end_word = value;
    if (value == "output") return iarg + 2;
    if (value != "input")
      error->all(FLERR, "Fix platen: bar '{}' must be 'input PULSE' or 'output'", value);
    if (iarg + 2 >= narg) utils::missing_cmd_args(FLERR, "fix platen bar input", error);
    shape = arg[iarg + 2];
    int count = 0;
    if (shape == "striker")
      count = 2;
    else if (shape == "trapezoid")
      count = 4;
    else if (shape == "table")
      count = 1;
    else
      error->all(FLERR,
                 "Fix platen: bar input '{}' must be 'striker V0 LP', 'trapezoid S0 TR TP TF' "
                 "or 'table FILE'",
                 shape);
    if (iarg + 2 + count >= narg)
      utils::missing_cmd_args(FLERR, "fix platen bar input " + shape, error);
    if (shape == "table") {
      table_file = arg[iarg + 3];
    } else {
      for (int k = 0; k < count; k++)
        shape_values.push_back(utils::numeric(FLERR, arg[iarg + 3 + k], false, lmp));
    }
    return iarg + 3 + count;
  }
  if (key == "direction") {
    if (value == "+")
      direction = 1;
    else if (value == "-")
      direction = -1;
    else
      error->all(FLERR, "Fix platen: direction '{}' must be + or -", value);
    return iarg + 2;
  }
  const double x = utils::numeric(FLERR, value, false, lmp);
  if (key == "bar_E")
    E = x;
  else if (key == "bar_rho")
    rho = x;
  else if (key == "bar_diameter")
    diameter = x;
  else if (key == "gauge")
    gauge = x;
  else if (key == "delay")
    delay = x;
  else if (key == "rise") {
    rise = x;
    rise_given = true;
  }
  return iarg + 2;
}

/* ---------------------------------------------------------------------- */

void PlatenBar::create(int column, double scale, Outside outside, bool outside_given,
                       const std::vector<std::string> &table_options)
{
  const BarEnd end = end_word == "input" ? BarEnd::input : BarEnd::output;
  BarMaterial material;
  material.E = E;
  material.rho = rho;
  material.diameter = diameter;
  if (rise_given && shape != "striker")
    error->all(FLERR, "Fix platen: keyword 'rise' applies to 'bar input striker' only");
  if (!table_options.empty() && shape != "table")
    error->all(FLERR,
               "Fix platen: keyword '{}' applies to 'velocity table' and 'bar input table' only",
               table_options.front());
  if (end == BarEnd::output && delay != 0.0)
    error->all(FLERR, "Fix platen: keyword 'delay' applies to 'bar input' only");
  try {
    ConcreteDEM::check_bar(material, "Fix platen");
    std::vector<IncidentPulse> pulse;
    if (shape == "striker") {
      // default rise: a tenth of the pulse's duration (doc/fix_platen.md)
      const double duration = 2.0 * shape_values[1] / material.wave_speed();
      const double r = rise_given ? rise : 0.1 * duration;
      pulse.push_back(IncidentPulse::striker(material, shape_values[0], shape_values[1], r,
                                             "Fix platen: bar input striker"));
    } else if (shape == "trapezoid") {
      pulse.push_back(IncidentPulse::trapezoid(shape_values[0], shape_values[1], shape_values[2],
                                               shape_values[3], "Fix platen: bar input trapezoid"));
    } else if (shape == "table") {
      pulse.push_back(IncidentPulse::tabulated(
          read_table_everywhere(lmp, table_file, column, scale,
                                outside_given ? outside : Outside::zero, "incident stress")));
    } else {
      // an output bar carries no pulse of its own
      pulse.push_back(IncidentPulse::trapezoid(0.0, 0.0, 1.0, 0.0));
    }
    bar = std::make_unique<VirtualBar>(material, end, pulse.front(), gauge, delay, "Fix platen");
  } catch (ParameterError &e) {
    error->all(FLERR, "{}", e.what());
  }

  if (comm->me == 0) {
    std::string what = "output";
    const auto &p = bar->pulse();
    if (end == BarEnd::input) {
      if (shape == "table")
        what = fmt::format("input, incident stress table {} ({} rows, t = {} to {} s)", table_file,
                           p.table()->rows(), p.table()->first_time(), p.table()->last_time());
      else
        what = fmt::format("input, {} pulse: {:.6g} Pa, rise {:.6g} s, plateau {:.6g} s, fall "
                           "{:.6g} s",
                           shape, p.amplitude(), p.rise(), p.plateau(), p.fall());
      what += fmt::format(", at the face {:.6g} s after the fix is defined", delay);
    }
    utils::logmesg(lmp,
                   "Fix platen {}: bar {}; E {:.6g} Pa, rho {:.6g} kg/m^3, diameter {:.6g} m: "
                   "c_b {:.6g} m/s, Z {:.6g} kg/s; gauge {:.6g} m ({:.6g} s); loading along "
                   "{}axis\n",
                   id, what, E, rho, diameter, material.wave_speed(), material.impedance(), gauge,
                   bar->travel_time(), direction > 0 ? "+" : "-");
  }
}

/* ----------------------------------------------------------------------
   signs (hopkinson.h): the specimen pushes an input platen against the loading direction
   and an output platen along it; F is positive in compression
------------------------------------------------------------------------- */

double PlatenBar::input_sign() const
{
  return bar->end() == BarEnd::input ? -direction : direction;
}

void PlatenBar::face(double t, double f_platen)
{
  face_force = input_sign() * f_platen + 0.0;    // + 0.0: no -0 in the output
  velocity = bar->update(t, face_force);
  sigma_i = bar->incident_stress(t);
  const auto g = bar->gauge(t);
  eps_i = g.incident;
  eps_r = g.reflected;
  eps_t = g.transmitted;
}

double PlatenBar::axial_velocity(double t) const
{
  return direction * bar->face_velocity(t, face_force);
}

double PlatenBar::axial_step(double t0, double t1) const
{
  try {
    return direction * bar->advance(t0, t1, face_force);
  } catch (ParameterError &e) {
    error->all(FLERR, "Fix platen {}: {}", id, e.what());
  }
  return 0.0;
}

double PlatenBar::output(int n) const
{
  switch (n) {
    case EPS_I:
      return eps_i;
    case EPS_R:
      return eps_r;
    case EPS_T:
      return eps_t;
    case SIGMA_I:
      return sigma_i;
    case FACE_FORCE:
      return face_force;
    case FACE_VELOCITY:
      return velocity;
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   the axial stiffness k behind the face: for pair concrete, the springs of the links and
   contacts that join an element of the platen to an element outside it, Kn n_a^2 +
   Ks (1 - n_a^2) each (n_a: the axial component of the link's direction). With the elements
   behind held, the explicit coupling is stable for k dt / Z < 2 (hopkinson.h).
------------------------------------------------------------------------- */

double PlatenBar::stiffness_behind(int groupbit, int axis, bool &known)
{
  auto *pair = dynamic_cast<PairConcrete *>(force->pair);
  known = pair && pair->link_store();
  if (!known) return 0.0;
  auto *links = pair->link_store();
  double **x = atom->x;
  const int *mask = atom->mask;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < links->npartner[i]; k++) {
      PairConcrete::LinkView view;
      pair->link_view(i, k, view);
      if (view.far || view.Kn <= 0.0) continue;
      int j = atom->map(view.tag_b);
      if (j < 0) continue;
      j = domain->closest_image(i, j);
      if (((mask[i] & groupbit) != 0) == ((mask[j] & groupbit) != 0)) continue;
      const double na = (x[j][axis] - x[i][axis]) / view.D;
      local += view.Kn * na * na + view.Ks * (1.0 - na * na);
    }
  }
  double all = 0.0;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

/* ----------------------------------------------------------------------
   an input bar pushing along +axis sits on the -axis side of the specimen, an output bar on
   the +axis side: compare the mean axial coordinate of the platen with that of the others
------------------------------------------------------------------------- */

void PlatenBar::check_side(int groupbit, int axis)
{
  double **x = atom->x;
  const int *mask = atom->mask;
  double local[4] = {0.0, 0.0, 0.0, 0.0}, all[4];
  for (int i = 0; i < atom->nlocal; i++) {
    const int in = (mask[i] & groupbit) ? 0 : 2;
    local[in] += x[i][axis];
    local[in + 1] += 1.0;
  }
  MPI_Allreduce(local, all, 4, MPI_DOUBLE, MPI_SUM, world);
  if (all[1] == 0.0 || all[3] == 0.0) return;
  const double platen = all[0] / all[1], others = all[2] / all[3];
  // the side where the bar should be, relative to the specimen: -direction for an input bar
  const double expected = bar->end() == BarEnd::input ? -direction : direction;
  if ((platen - others) * expected < 0.0 && comm->me == 0) {
    const char *axes = "xyz";
    error->warning(FLERR,
                   "Fix platen {}: bar {} with the loading along {}{}: the platen should lie on "
                   "the {}{} side of the other elements, it lies on the other side (mean {} "
                   "{:.6g} against {:.6g}); use direction {}",
                   id, ConcreteDEM::bar_end_name(bar->end()), direction > 0 ? "+" : "-", axes[axis],
                   expected > 0 ? "+" : "-", axes[axis], axes[axis], platen, others,
                   direction > 0 ? "-" : "+");
  }
}

int PlatenBar::side() const
{
  return bar->end() == BarEnd::input ? -direction : direction;
}

// a bar narrower than this fraction of the face it loads is warned about
static constexpr double FACE_TOLERANCE = 0.99;

// a bar narrower than the specimen's face it loads (the elements of the group: their largest
// distance from the group's axis plus their radius) is a mistake of units or of bar_diameter
void PlatenBar::check_face_size(int groupbit, int axis)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  double local[3] = {0.0, 0.0, 0.0}, all[3];
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      local[0] += x[i][a];
      local[1] += x[i][b];
      local[2] += 1.0;
    }
  MPI_Allreduce(local, all, 3, MPI_DOUBLE, MPI_SUM, world);
  if (all[2] == 0.0) return;
  const double ca = all[0] / all[2], cb = all[1] / all[2];
  double reach = 0.0, reach_all;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit)
      reach =
          MAX(reach,
              sqrt((x[i][a] - ca) * (x[i][a] - ca) + (x[i][b] - cb) * (x[i][b] - cb)) + radius[i]);
  MPI_Allreduce(&reach, &reach_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double face = 2.0 * reach_all, bar_d = bar->material().diameter;
  if (bar_d < FACE_TOLERANCE * face && comm->me == 0)
    error->warning(FLERR,
                   "Fix platen {}: bar {} diameter {:.6g} m is smaller than the face it loads, "
                   "{:.6g} m across (the elements of the group); the bar carries its force over "
                   "its own area: a bar_diameter in other units, or meant {:.6g} m or more?",
                   id, ConcreteDEM::bar_end_name(bar->end()), bar_d, face, face);
}

void PlatenBar::check(int groupbit, int axis, const char *group_name, double wall_k)
{
  const bool wall = wall_k >= 0.0;
  if (!side_checked) {
    if (!wall) check_side(groupbit, axis);
    check_face_size(groupbit, axis);
    side_checked = true;
  }
  bool known = wall;
  const double k = wall ? wall_k : stiffness_behind(groupbit, axis, known);
  if (comm->me != 0) return;
  const double Z = bar->material().impedance();
  if (!known) {
    utils::logmesg(lmp,
                   "Fix platen {}: bar coupling: no pair concrete links to estimate the "
                   "stiffness k behind the face; stable for k dt / Z < 2, Z = {:.6g} kg/s, "
                   "dt = {:.6g} s: k < {:.6g} N/m\n",
                   id, Z, update->dt, ConcreteDEM::COUPLING_LIMIT * Z / update->dt);
    return;
  }
  // the springs behind the face: the wall's contacts, or the links of the layer
  const std::string springs = wall
      ? fmt::format("contact springs of the face wall to the elements of group {} within "
                    "one radius of it",
                    group_name)
      : fmt::format("links from group {} to the other elements", group_name);
  const double a = ConcreteDEM::coupling_number(bar->material(), k, update->dt);
  utils::logmesg(
      lmp, "Fix platen {}: bar coupling: {} k = {:.6g} N/m, k dt / Z = {:.6g} (stable below 2)\n",
      id, springs, k, a);
  // "may be" for a wall: its k counts every element within one radius of the face, touching
  // it or not
  if (a >= ConcreteDEM::COUPLING_LIMIT)
    error->warning(FLERR,
                   "Fix platen {}: the bar coupling {} unstable: k dt / Z = {:.6g} >= 2 (k = "
                   "{:.6g} N/m, dt = {:.6g} s, Z = {:.6g} kg/s); reduce the time step below "
                   "{:.6g} s",
                   id, wall ? "may be" : "is", a, k, update->dt, Z,
                   ConcreteDEM::COUPLING_LIMIT * Z / k);
}

/* ----------------------------------------------------------------------
   restart: the delay line (its start is the bar's time origin); the keywords come from the
   new definition
------------------------------------------------------------------------- */

std::vector<double> PlatenBar::state() const
{
  auto s = bar->state();
  s.insert(s.begin(), bar->end() == BarEnd::input ? 0.0 : 1.0);
  return s;
}

void PlatenBar::restore(const double *list)
{
  const BarEnd written = list[0] == 0.0 ? BarEnd::input : BarEnd::output;
  if (written != bar->end())
    error->all(FLERR,
               "Fix platen {}: the restart file holds the state of a bar {}, the fix is now "
               "defined with bar {}",
               id, ConcreteDEM::bar_end_name(written), ConcreteDEM::bar_end_name(bar->end()));
  try {
    bar->restore(list + 1, std::numeric_limits<std::size_t>::max());
  } catch (ParameterError &e) {
    error->all(FLERR, "Fix platen {}: {}", id, e.what());
  }
}
