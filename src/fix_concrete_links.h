/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: the store of cohesive links (and contacts) of pair_style concrete.

   Each link is stored once, on the atom with the lower ID, as a slot holding the partner's
   ID and the link's state (reference distance, shear force, softening state). The pair
   style computes it once, on the rank that owns that atom, and the force on the partner
   reaches its owner by reverse communication. Contacts between elements that were never
   linked are slots of state CONTACT, kept only while the elements touch.

   Slots live in one pool; each atom owns a block of it (offset, capacity). Atoms that move,
   migrate or gain a contact leave holes behind; the pool is compacted after a reneighboring
   when the holes outweigh the live slots, so memory stays close to the slots in use. The
   blocks migrate with their atoms and go into restart files, together with the global
   "links created" flag.

   Each element also carries its own counts (initial and broken links, counted on both atoms
   of a link) and the energy dissipated by the links it stores, so damage and the energy
   balance never need a partner that may be far away: fragments fly apart farther than any
   cutoff. A link that breaks on the rank of its first atom counts at once on that atom and,
   for a partner that is a ghost atom there, in a pending count that reverse communication
   brings to the partner's owner before atoms migrate, before restart files are written, at
   the end of a run and when damage is computed (flush_pending).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(CONCRETE_LINKS,FixConcreteLinks);
// clang-format on
#else

#ifndef LMP_FIX_CONCRETE_LINKS_H
#define LMP_FIX_CONCRETE_LINKS_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixConcreteLinks : public Fix {
 public:
  // states of a slot: a cohesive link (intact, softening, broken for good) or a contact
  // between elements that were never linked
  enum { INTACT = 0, SOFTENING = 1, BROKEN = 2, CONTACT = 3 };

  struct Link {
    tagint partner;    // ID of the other atom (higher than the owner's)
    int state;         // INTACT, SOFTENING, BROKEN or CONTACT
    double d0;         // reference distance at creation (0 for a contact)
    double fs[3];      // shear force on the partner
    // never needed at once, so they share the slot: until rupture onset (INTACT) the filtered
    // strain rate seen by the rate law, from onset on the largest extension reached
    union {
      double edot;
      double umax;
    };
    double strength;    // T S fixed at rupture onset (0 before)
  };
  // doubles per slot in exchange and restart buffers (and the slot's extra state after them)
  static constexpr int NPACK = 8;
  // doubles per atom before its slots: # of slots, initial links, broken links, dissipated
  // energies (damage, friction), extra doubles per slot
  static constexpr int NATOM = 6;
  // the extra state of a slot, when an option of the law needs it (set_slot_extra): the
  // rolling moment (3), the twisting moment, the plastic slip, the crushing compaction
  enum { X_ROLL = 0, X_TWIST = 3, X_SLIP = 4, X_CRUSH = 5, NX = 6 };

  FixConcreteLinks(class LAMMPS *, int, char **);
  ~FixConcreteLinks() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void post_run() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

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

  // the slots of local atom i: links_of(i)[0 .. npartner[i]-1], ordered by partner ID;
  // valid until the next add_link() or insert_contact()
  Link *links_of(int i) { return pool.data() + offset[i]; }
  // the extra state of atom i's slots, slot_extra doubles each in the same order (nullptr
  // when slot_extra is 0); valid as long as links_of(i)
  double *extras_of(int i)
  {
    return slot_extra ? xpool.data() + (bigint) offset[i] * slot_extra : nullptr;
  }
  // the number of extra doubles per slot; a change resets the extra state of all slots
  void set_slot_extra(int n);
  int slot_extra;
  // moves slot `from` of atom i to slot `to` (with its extra state)
  void move_slot(int i, int from, int to);
  // appends a link of atom i (order restored by sort_links)
  void add_link(int i, tagint partner, double d0);
  // the slot of partner in atom i's block, or -1
  int find(int i, tagint partner);
  // inserts a contact slot for partner at its place in the ID order; returns the slot
  int insert_contact(int i, tagint partner);
  // orders the links of atom i by partner ID, one per partner (the closest periodic image)
  void sort_links(int i);
  // removes all slots of all local atoms and their counts and energies
  void clear();
  // a link of local atom i with the atom of local or ghost index j was created or broke:
  // counted on both (on j through its pending count when j is a ghost atom)
  void count_link(int i, int j);
  void count_break(int i, int j);
  // brings the pending counts of ghost atoms to their owners (collective)
  void flush_pending();
  // the global number of atoms at the last reneighboring, how many were lost since links were
  // created and the step of the last loss (elements that left a non-periodic "f" boundary)
  bigint natoms_now, natoms_lost, step_lost;
  // rewrites the pool with the blocks of the local atoms only
  void compact();

  int *npartner;              // # of slots of each atom
  int *nlinks0;               // # of links created with each atom (both atoms of a link count it)
  int *nbroken;               // # of those that broke
  double *energy_damage;      // energy dissipated by softening and rupture of the links
  double *energy_friction;    // and by friction of links and contacts, on their first atom
  int links_created;          // 1 once the pair style created the links (kept in restarts)
  double gamma_links;         // the interaction range they were created with (kept in restarts)
  class PairConcrete *pair;

 private:
  int nmax;
  int *capacity;           // slots reserved for each atom
  int *offset;             // start of each atom's block in the pool (slots)
  int *pending;            // counts of ghost atoms for their owners: of broken links, or of
  bool pending_initial;    // initial links while links are being created
  std::vector<Link> pool;
  std::vector<double> xpool;    // slot_extra doubles per slot of pool
  int maxpartner;               // largest npartner seen, for the exchange buffer size

  Link *reserve(int i, int n);    // room for n slots in atom i's block, keeping its slots
  void zero_extras(int i, int first, int count);    // the extra state of count slots of atom i
  void note_count(int n);
};

}    // namespace LAMMPS_NS

#endif
#endif
