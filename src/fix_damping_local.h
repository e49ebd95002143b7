/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: fix damping/local, Cundall's non-viscous local damping for quasi-static runs
   (SPEC Section 6): f_i <- f_i - lambda |f_i| sign(v_i) per component (src/loading.h).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(damping/local,FixDampingLocal);
// clang-format on
#else

#ifndef LMP_FIX_DAMPING_LOCAL_H
#define LMP_FIX_DAMPING_LOCAL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDampingLocal : public Fix {
 public:
  FixDampingLocal(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  double lambda;        // damping coefficient, 0 <= lambda < 1
  int torque;           // 1: the torques are damped against the spins too
  double work_local;    // work of the damping forces on this rank's atoms since the fix began
};

}    // namespace LAMMPS_NS

#endif
#endif
