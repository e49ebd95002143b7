/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: fix projectile, a rigid ogive-nosed projectile moving along an axis and
   pushing the elements it meets (doc/fix_projectile.md, src/projectile.h)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(projectile,FixProjectile);
// clang-format on
#else

#ifndef LMP_FIX_PROJECTILE_H
#define LMP_FIX_PROJECTILE_H

#include "fix.h"
#include "projectile.h"
#include "wall_contact.h"

#include <string>

namespace LAMMPS_NS {

class FixProjectile : public Fix {
 public:
  FixProjectile(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  int axis;           // 0, 1, 2: the axis the projectile moves along
  double sign;        // +1 or -1: the tip points and moves towards +axis or -axis
  double tip[3];      // the tip's position (the lateral coordinates stay)
  double start;       // the tip's axial coordinate when the fix was defined
  double velocity;    // along the direction of the tip (> 0: forwards)
  double mass;
  double mu, v_slip;    // friction coefficient and the slip speed of its regularisation
  std::string material_file;
  ConcreteDEM::OgiveProjectile body;
  ConcreteDEM::WallStiffness stiffness;
  double force[4];          // on the projectile: along its direction, then lateral x, y, z
  double contacts;          // elements touching it
  double friction_work;     // energy dissipated by friction at its surface since defined
  double contact_energy;    // elastic energy of its contacts now
  int restarted;            // the state came from a restart file: no overlap check

  void contact_forces(bool tally);
  void meridian(const double *xi, double *rel, double &along, double &rho) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
