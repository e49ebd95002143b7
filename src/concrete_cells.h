/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: a cell list for the occasional pair searches of pair_style concrete.

   Plain C++17 without LAMMPS types. The pair style needs pairs within a distance only at
   link creation (gamma (Ra + Rb)) and after a reneighboring (contact candidates within
   Ra + Rb + skin); it bins the owned and ghost atoms here and frees the bins right after, so
   no neighbor list stays allocated between the searches.
------------------------------------------------------------------------- */

#ifndef CONCRETE_DEM_CONCRETE_CELLS_H
#define CONCRETE_DEM_CONCRETE_CELLS_H

#include <algorithm>
#include <cmath>
#include <vector>

namespace ConcreteDEM {

class CellList {
 public:
  // bins points x[0..n-1] into cubic cells of edge at least `cell` (> 0)
  void build(const double *const *x, int n, double cell)
  {
    double hi[3];
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = n > 0 ? x[0][d] : 0.0;
    for (int i = 1; i < n; i++)
      for (int d = 0; d < 3; d++) {
        lo[d] = std::min(lo[d], x[i][d]);
        hi[d] = std::max(hi[d], x[i][d]);
      }
    // no more cells than about 8 per point: sparse sets get larger cells
    edge = cell;
    for (;;) {
      double total = 1.0;
      for (int d = 0; d < 3; d++) {
        ncell[d] = static_cast<int>((hi[d] - lo[d]) / edge) + 1;
        total *= ncell[d];
      }
      if (total <= 8.0 * n + 64.0) break;
      edge *= 1.5;
    }
    head.assign(static_cast<size_t>(ncell[0]) * ncell[1] * ncell[2], -1);
    next.assign(n, -1);
    for (int i = n - 1; i >= 0; i--) {
      const int c = index(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2));
      next[i] = head[c];
      head[c] = i;
    }
  }

  // calls f(j) for every point j != i in the 27 cells around point i (a superset of the
  // points within `cell` of x[i])
  template <class F> void for_neighbors(const double *const *x, int i, F f) const
  {
    const int c0 = cell_of(x[i], 0), c1 = cell_of(x[i], 1), c2 = cell_of(x[i], 2);
    for (int a = std::max(c0 - 1, 0); a <= std::min(c0 + 1, ncell[0] - 1); a++)
      for (int b = std::max(c1 - 1, 0); b <= std::min(c1 + 1, ncell[1] - 1); b++)
        for (int c = std::max(c2 - 1, 0); c <= std::min(c2 + 1, ncell[2] - 1); c++)
          for (int j = head[index(a, b, c)]; j >= 0; j = next[j])
            if (j != i) f(j);
  }

 private:
  double lo[3] = {0.0, 0.0, 0.0};
  double edge = 1.0;
  int ncell[3] = {1, 1, 1};
  std::vector<int> head, next;

  int cell_of(const double *p, int d) const
  {
    const int c = static_cast<int>((p[d] - lo[d]) / edge);
    return std::min(std::max(c, 0), ncell[d] - 1);
  }
  int index(int a, int b, int c) const { return (a * ncell[1] + b) * ncell[2] + c; }
};

}    // namespace ConcreteDEM

#endif
