/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: fix platen, a layer of elements at a specimen face driven as one rigid body
   along an axis (SPEC Section 6) with a prescribed velocity, from a table (src/loading.h) or
   an equal-style variable, or with the velocity of the face of a virtual Hopkinson bar
   (bar input|output: src/hopkinson.h, the LAMMPS side in fix_platen_bar.{h,cpp}). Across the
   axis its elements are held (lateral velocity zero) or free (integrated with their forces: a
   lubricated face). Its global vector: the axial force the specimen exerts on the platen (sign
   convention in src/loading.h), the velocity, the displacement and the platen's time; with a
   bar also the gauge strains, the incident stress, the face force and velocity.
   With face wall (fix_platen_wall.{h,cpp}, wall_contact.h) the platen is instead a rigid
   plane that touches the group's elements by contact only (push-only, Coulomb friction); the
   same drivers move the plane, and the elements are integrated by another fix.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(platen,FixPlaten);
// clang-format on
#else

#ifndef LMP_FIX_PLATEN_H
#define LMP_FIX_PLATEN_H

#include "fix.h"

#include <memory>
#include <string>

namespace ConcreteDEM {
class VelocityTable;
enum class Lateral;
}    // namespace ConcreteDEM

namespace LAMMPS_NS {

class PlatenBar;
class PlatenWall;

class FixPlaten : public Fix {
 public:
  FixPlaten(class LAMMPS *, int, char **);
  ~FixPlaten() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;
  void min_setup(int) override;
  void min_post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  // face wall: the per-element shear history
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

 private:
  int axis;                                             // 0, 1, 2 for x, y, z
  ConcreteDEM::Lateral lateral;                         // lateral held | free
  double dtv, dtf;                                      // free: velocity-Verlet step sizes
  std::unique_ptr<ConcreteDEM::VelocityTable> table;    // velocity table FILE
  std::string varname;                                  // or velocity v_name
  int ivar;
  std::unique_ptr<PlatenBar> bar;      // or bar input|output
  std::unique_ptr<PlatenWall> wall;    // face wall (nullptr: face layer)
  double shift;                        // table time at the fix's time origin
  double time_origin;                  // simulation time when the fix was defined
  double time_now;                     // the platen's time t of the last step (or setup)
  double velocity_now;
  double displacement;    // along +axis since the time origin
  double force_local;     // this rank's part of the axial force
  double force_all;
  bool force_reduced;

  double platen_time() const;
  double velocity_at(double t);
  void set_velocities();
  void measure_force();
  double reduced_force();
  void lateral_kick();
  void check_other_fixes();
};

}    // namespace LAMMPS_NS

#endif
#endif
