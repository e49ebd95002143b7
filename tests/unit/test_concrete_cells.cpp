// The cell list of the occasional pair searches finds every pair a brute-force search finds,
// within reaches shorter and longer than its cells, and keeps its cells when a few points lie
// far from the others.

#include "concrete_cells.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <utility>
#include <vector>

using ConcreteDEM::CellList;

namespace {

// a small deterministic generator (the test must not depend on the library's distributions)
double uniform(uint64_t &state)
{
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
}

std::set<std::pair<int, int>> brute_force(const std::vector<double *> &x, double cut)
{
  std::set<std::pair<int, int>> pairs;
  const int n = x.size();
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double r2 = 0.0;
      for (int d = 0; d < 3; d++) r2 += (x[i][d] - x[j][d]) * (x[i][d] - x[j][d]);
      if (r2 < cut * cut) pairs.insert({i, j});
    }
  return pairs;
}

// the pairs the cell list finds within a reach; it passes no pair farther than the reach by
// more than a round-off
std::set<std::pair<int, int>> found_within(const CellList &cells, const std::vector<double *> &x,
                                           double reach)
{
  std::set<std::pair<int, int>> found;
  const int n = x.size();
  for (int i = 0; i < n; i++)
    cells.for_neighbors(i, reach, [&](int j) {
      EXPECT_NE(i, j);
      double r2 = 0.0;
      for (int d = 0; d < 3; d++) r2 += (x[i][d] - x[j][d]) * (x[i][d] - x[j][d]);
      EXPECT_LT(r2, reach * reach * (1.0 + 1e-8));
      if (r2 < reach * reach) found.insert({std::min(i, j), std::max(i, j)});
    });
  return found;
}

}    // namespace

TEST(CellList, FindsTheBruteForcePairsOfDenseAndSparseSets)
{
  for (double spread : {1.0, 50.0}) {    // dense; sparse (the cells are enlarged)
    uint64_t state = 4711;
    const int n = 600;
    std::vector<double> coords(3 * n);
    std::vector<double *> x(n);
    // every second point near the previous one, so the sparse set has close pairs too
    for (int i = 0; i < n; i++) {
      for (int d = 0; d < 3; d++)
        coords[3 * i + d] = i % 2 ? coords[3 * (i - 1) + d] + 0.1 * uniform(state)
                                  : spread * uniform(state);
      x[i] = &coords[3 * i];
    }
    const double cut = 0.12;
    const auto expected = brute_force(x, cut);
    ASSERT_GT(expected.size(), spread == 1.0 ? 1000u : 100u);

    CellList cells;
    cells.build(x.data(), n, cut);
    EXPECT_EQ(found_within(cells, x, cut), expected);
    // a reach shorter than the cells: the pairs within it, from the same cells
    const auto expected_half = brute_force(x, 0.5 * cut);
    ASSERT_GT(expected_half.size(), 20u);
    EXPECT_EQ(found_within(cells, x, 0.5 * cut), expected_half);
    // a reach longer than the cells (2.5 edges): the cells it spans, every pair within it
    const auto expected_far = brute_force(x, 2.5 * cut);
    ASSERT_GT(expected_far.size(), expected.size());
    EXPECT_EQ(found_within(cells, x, 2.5 * cut), expected_far);
  }
}

TEST(CellList, KeepsItsCellsWhenAFewPointsAreFarAway)
{
  // a dense cloud, as a slab, and a few elements thrown far off it, in pairs that touch: the
  // grid spans the cloud, the far points are in its boundary cells, and every pair is found
  uint64_t state = 1234;
  const int dense = 2000, far = 6;
  const int n = dense + 2 * far;
  std::vector<double> coords(3 * n);
  std::vector<double *> x(n);
  for (int i = 0; i < n; i++) x[i] = &coords[3 * i];
  for (int i = 0; i < dense; i++)
    for (int d = 0; d < 3; d++) coords[3 * i + d] = uniform(state);
  // far points 1,000 to 3,000 cloud widths off, on every side, each with a partner close by
  for (int k = 0; k < far; k++) {
    double *p = x[dense + 2 * k], *q = x[dense + 2 * k + 1];
    for (int d = 0; d < 3; d++) p[d] = uniform(state);
    p[k % 3] = (k < 3 ? 1.0 : -1.0) * (1000.0 + 2000.0 * uniform(state));
    for (int d = 0; d < 3; d++) q[d] = p[d] + 0.05 * uniform(state);
  }
  const double cut = 0.12;
  const auto expected = brute_force(x, cut);
  ASSERT_GT(expected.size(), 1000u);

  CellList cells;
  cells.build(x.data(), n, cut);
  // the edge asked for: a grid over the far points' box would have needed cells of about
  // 40 (8 cells per point over 4000 x 4000 x 4000)
  EXPECT_EQ(cells.cell_edge(), cut);
  const auto found = found_within(cells, x, cut);
  EXPECT_EQ(found, expected);
  for (int k = 0; k < far; k++) EXPECT_EQ(found.count({dense + 2 * k, dense + 2 * k + 1}), 1u);
}
