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
  // bins points x[0..n-1] into cubic cells of edge at least `cell` (> 0), keeping a copy of
  // their coordinates sorted by cell, so that a search reads each cell as one block
  void build(const double *const *x, int n, double cell)
  {
    // the grid spans the bulk of the points: a few far from it (elements thrown off an
    // impacted slab, metres away) are binned in its boundary cells, which a search of any
    // point near them reads, instead of stretching the grid and its cells over the empty
    // space between them
    double hi[3];
    bounds(x, n, hi);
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
    // a counting sort by cell: start[c] .. start[c + 1] are the sorted slots of cell c
    start.assign(static_cast<size_t>(ncell[0]) * ncell[1] * ncell[2] + 1, 0);
    slot.resize(n);
    for (int i = 0; i < n; i++) {
      const int c = index(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2));
      slot[i] = c;
      start[c + 1]++;
    }
    for (size_t c = 1; c < start.size(); c++) start[c] += start[c - 1];
    std::vector<int> fill(start.begin(), start.end() - 1);
    order.resize(n);
    pos.resize(3 * static_cast<size_t>(n));
    for (int i = 0; i < n; i++) {
      const int k = fill[slot[i]]++;
      slot[i] = k;
      order[k] = i;
      for (int d = 0; d < 3; d++) pos[3 * static_cast<size_t>(k) + d] = x[i][d];
    }
  }

  // calls f(j) for every point j != i within `reach` of point i, and perhaps for a few beyond
  // it by a round-off: the caller applies its own exact test. A reach up to the cell edge reads
  // the 27 cells around i; a longer one the cells it spans. A point outside the grid is in the
  // boundary cell nearest it, and every point within reach of it is in the cells read: the
  // search stays exact
  template <class F> void for_neighbors(int i, double reach, F f) const
  {
    const double *xi = &pos[3 * static_cast<size_t>(slot[i])];
    const double r2max = reach * reach * (1.0 + 1e-9);
    const int span = reach > edge ? static_cast<int>(std::ceil(reach / edge)) : 1;
    const int c0 = cell_of(xi, 0), c1 = cell_of(xi, 1), c2 = cell_of(xi, 2);
    const int c2lo = std::max(c2 - span, 0), c2hi = std::min(c2 + span, ncell[2] - 1);
    for (int a = std::max(c0 - span, 0); a <= std::min(c0 + span, ncell[0] - 1); a++)
      for (int b = std::max(c1 - span, 0); b <= std::min(c1 + span, ncell[1] - 1); b++) {
        // the cells c2 - span .. c2 + span of a row are one block of slots
        const int end = start[index(a, b, c2hi) + 1];
        for (int k = start[index(a, b, c2lo)]; k < end; k++) {
          const double *p = &pos[3 * static_cast<size_t>(k)];
          const double dx = p[0] - xi[0], dy = p[1] - xi[1], dz = p[2] - xi[2];
          if (dx * dx + dy * dy + dz * dz > r2max) continue;
          const int j = order[k];
          if (j != i) f(j);
        }
      }
  }

  // the edge of the cells, at least the one asked for
  double cell_edge() const { return edge; }

 private:
  double lo[3] = {0.0, 0.0, 0.0};
  double edge = 1.0;
  int ncell[3] = {1, 1, 1};
  std::vector<int> start, slot, order;    // slot[i]: where point i is in order and pos
  std::vector<double> pos;                // the coordinates in the sorted order

  // the grid's corners lo and hi: in each direction the smallest and largest coordinate once
  // the n / 256 points farthest on each side are set aside
  void bounds(const double *const *x, int n, double *hi)
  {
    const int skip = n / 256;
    std::vector<double> c(n);
    for (int d = 0; d < 3; d++) {
      lo[d] = hi[d] = 0.0;
      if (n == 0) continue;
      for (int i = 0; i < n; i++) c[i] = x[i][d];
      std::nth_element(c.begin(), c.begin() + skip, c.end());
      lo[d] = c[skip];
      // the first skip + 1 values are now the smallest: the largest are among the others
      std::nth_element(c.begin() + skip, c.end() - 1 - skip, c.end());
      hi[d] = c[n - 1 - skip];
    }
  }

  int cell_of(const double *p, int d) const
  {
    // clamped before the conversion: a point far outside stays in range of an int
    const double c = (p[d] - lo[d]) / edge;
    if (!(c > 0.0)) return 0;
    return c < ncell[d] - 1 ? static_cast<int>(c) : ncell[d] - 1;
  }
  int index(int a, int b, int c) const { return (a * ncell[1] + b) * ncell[2] + c; }
};

}    // namespace ConcreteDEM

#endif
