/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: compute link/local, one row per cohesive link of pair_style concrete for
   dump local (optionally also rows for contacts between never-linked elements).

   Both atoms of a link store a copy of it; the row comes from the copy on the atom with the
   lower ID, so each link appears once over all ranks. Values are read through
   PairConcrete::link_view(), which uses the pair style's own law and changes no state.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(link/local,ComputeLinkLocal);
// clang-format on
#else

#ifndef LMP_COMPUTE_LINK_LOCAL_H
#define LMP_COMPUTE_LINK_LOCAL_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLinkLocal : public Compute {
 public:
  ComputeLinkLocal(class LAMMPS *, int, char **);
  ~ComputeLinkLocal() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  int nvalues;
  int *attribute;       // what each column holds
  int with_contacts;    // 1: also rows for CONTACT entries of the store

  int nmax;
  double *vlocal;
  double **alocal;

  class PairConcrete *pair;
  class FixConcreteLinks *store;

  int compute_links(int flag);
  void reallocate(int n);
};

}    // namespace LAMMPS_NS

#endif
#endif
