/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: the store of cohesive links of pair_style concrete.

   Each atom keeps the global IDs of its link partners and the state of each link (reference
   distance, shear force, softening state). Both atoms of a link hold a copy; the pair style
   updates both copies with the same arithmetic (pair ordered by atom ID), so they agree
   on every rank. The arrays migrate with their atoms and go into restart files, together with
   the global "links created" flag.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(CONCRETE_LINKS,FixConcreteLinks);
// clang-format on
#else

#ifndef LMP_FIX_CONCRETE_LINKS_H
#define LMP_FIX_CONCRETE_LINKS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixConcreteLinks : public Fix {
 public:
  // per-link values
  enum { D0, FSX, FSY, FSZ, UMAX, STRENGTH, STATE, NVALUE };
  // states stored in STATE: a cohesive link (intact, softening, broken for good) or a contact
  // between elements that were never linked, kept only while they touch
  enum { INTACT = 0, SOFTENING = 1, BROKEN = 2, CONTACT = 3 };

  FixConcreteLinks(class LAMMPS *, int, char **);
  ~FixConcreteLinks() override;
  int setmask() override;
  void setup_post_neighbor() override;
  void post_neighbor() override {}

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // adds a link of atom i to partner with reference distance d0; returns the slot
  int add_link(int i, tagint partner, double d0);
  // orders the links of atom i by partner ID
  void sort_links(int i);
  // removes all links of all local atoms
  void clear();

  int *npartner;          // # of links of each atom (intact and broken)
  tagint **partner;       // global IDs of the partners
  double **values;        // NVALUE values per link, slot k at values[i][k*NVALUE]
  int maxlink;            // allocated slots per atom
  int links_created;      // 1 once the pair style created the links (kept in restarts)
  class PairConcrete *pair;

 private:
  int nmax;
  void grow_links(int newmax);
};

}    // namespace LAMMPS_NS

#endif
#endif
