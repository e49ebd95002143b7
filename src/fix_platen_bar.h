/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: the virtual Hopkinson bar of fix platen (bar input|output, doc/fix_platen.md),
   the LAMMPS side of hopkinson.h: its keywords, the MPI-reduced face force turned into the
   platen's axial velocity and step, the gauge output, the restart state, and the checks of
   the coupling (k dt / Z) and of the side of the specimen the bar is on. The relations
   themselves are in hopkinson.h.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_PLATEN_BAR_H
#define LMP_FIX_PLATEN_BAR_H

#include "pointers.h"

#include <memory>
#include <string>
#include <vector>

namespace ConcreteDEM {
class VelocityTable;
class VirtualBar;
enum class Outside;
}    // namespace ConcreteDEM

namespace LAMMPS_NS {

// stops every rank with "prefix: message" when the message of rank 0 is not empty: an input
// that rank 0 read and found wrong (collective)
void stop_on_root_message(LAMMPS *lmp, std::string message, const std::string &prefix);

// the velocity (or stress) table of a file, read by rank 0, its rows or its error broadcast;
// quantity names the column in messages
ConcreteDEM::VelocityTable read_table_everywhere(LAMMPS *lmp, const std::string &file, int column,
                                                 double scale, ConcreteDEM::Outside outside,
                                                 const std::string &quantity);

class PlatenBar : protected Pointers {
 public:
  // entries of fix platen's global vector that a bar adds (0-based, after the four of every
  // platen)
  enum { EPS_I = 4, EPS_R, EPS_T, SIGMA_I, FACE_FORCE, FACE_VELOCITY, SIZE };

  PlatenBar(LAMMPS *, const std::string &fix_id);
  ~PlatenBar() override;

  // consumes the bar keyword at arg[iarg] and its values; returns the next index, or iarg if
  // arg[iarg] is not a bar keyword
  int parse(int iarg, int narg, char **arg);
  bool requested() const { return !end_word.empty(); }
  // the first bar-only keyword given ('' if none): an error without 'bar'
  const std::string &first_keyword() const { return first_key; }
  // after all keywords: builds the bar; table_options names the table keywords given (column,
  // scale, outside), which apply to 'bar input table' only
  void create(int column, double scale, ConcreteDEM::Outside outside, bool outside_given,
              const std::vector<std::string> &table_options);

  // the face at bar time t carries the platen force f_platen (fix platen's sign: the force of
  // the specimen on the platen along +axis)
  void face(double t, double f_platen);
  // the platen's axial velocity at time t with the force of the last face(), along +axis
  double axial_velocity(double t) const;
  // its axial displacement from t0 to t1 with that force held (explicit coupling)
  double axial_step(double t0, double t1) const;
  // the value of entry n (EPS_I ... FACE_VELOCITY) after the last face()
  double output(int n) const;

  // the setup checks: the stiffness behind the face (pair concrete's links that join the
  // platen's group to other elements, or wall_k >= 0 for a face wall: its contact springs)
  // against the bar's impedance, and (once) the side
  void check(int groupbit, int axis, const char *group_name, double wall_k = -1.0);
  // the side of the specimen the bar's face is on along the axis: -1 below, +1 above
  int side() const;

  std::vector<double> state() const;
  // restores a state(); the restart buffer's size is not known, the state holds its length
  void restore(const double *list);

 private:
  std::string id;
  // keywords
  std::string end_word;    // input | output
  std::string shape;       // striker | trapezoid | table (input)
  std::vector<double> shape_values;
  std::string table_file;
  double E, rho, diameter, gauge, delay, rise;
  bool rise_given;
  int direction;    // +1: the loading (input bar -> output bar) points along +axis
  std::string first_key;

  std::unique_ptr<ConcreteDEM::VirtualBar> bar;
  double face_force;    // compressive face force F of the last face()
  double velocity;      // face velocity along the loading direction
  double sigma_i, eps_i, eps_r, eps_t;
  bool side_checked;

  double input_sign() const;    // F = input_sign() * f_platen
  double stiffness_behind(int groupbit, int axis, bool &known);
  void check_side(int groupbit, int axis);
  void check_face_size(int groupbit, int axis);
};

}    // namespace LAMMPS_NS

#endif
