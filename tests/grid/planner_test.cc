#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <queue>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/grid/astar.h"
#include "safevln/grid/grid_bench.h"
#include "safevln/grid/jps.h"
#include "safevln/grid/path.h"

namespace safevln {
namespace {

// Plain Dijkstra over the legal-move relation of path.h, independent of the planners' code.
std::optional<double> ReferenceDistance(const OccupancyGrid& g, Cell s, Cell t) {
  if (!g.Passable(s) || !g.Passable(t)) return std::nullopt;
  std::vector<double> dist(static_cast<size_t>(g.width()) * g.height(), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[s.y * g.width() + s.x] = 0;
  open.push({0.0, s.y * g.width() + s.x});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const Cell c{i % g.width(), i / g.width()};
    if (c == t) return d;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (!IsLegalMove(g, c, n)) continue;
        const double nd = d + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        const int ni = n.y * g.width() + n.x;
        if (nd < dist[ni]) {
          dist[ni] = nd;
          open.push({nd, ni});
        }
      }
    }
  }
  return std::nullopt;
}

void ExpectWellFormed(const OccupancyGrid& g, const Path& p, Cell s, Cell t) {
  ASSERT_FALSE(p.cells.empty());
  EXPECT_EQ(p.cells.front(), s);
  EXPECT_EQ(p.cells.back(), t);
  std::string why;
  EXPECT_TRUE(IsValidPath(g, p.cells, &why)) << why;
  EXPECT_NEAR(SummedLength(p.cells), p.length, 1e-9);
}

// Both planners on one query; checks the path, returns the common length.
std::optional<double> PlanBoth(const OccupancyGrid& g, Cell s, Cell t) {
  AStarPlanner astar;
  JpsPlanner jps;
  const auto a = astar.Plan(g, s, t);
  const auto j = jps.Plan(g, s, t);
  EXPECT_EQ(a.has_value(), j.has_value());
  if (!a || !j) return std::nullopt;
  ExpectWellFormed(g, *a, s, t);
  ExpectWellFormed(g, *j, s, t);
  EXPECT_NEAR(a->length, j->length, 1e-9);
  return a->length;
}

TEST(GridPlanners, OpenGridCornerToCornerIsNineDiagonals) {
  const OccupancyGrid g(10, 10);
  const auto len = PlanBoth(g, {0, 0}, {9, 9});
  ASSERT_TRUE(len.has_value());
  EXPECT_NEAR(*len, 9 * std::sqrt(2.0), 1e-12);
  const auto mixed = PlanBoth(g, {0, 9}, {9, 5});
  ASSERT_TRUE(mixed.has_value());
  EXPECT_NEAR(*mixed, 5 + 4 * std::sqrt(2.0), 1e-12);
}

TEST(GridPlanners, WallWithGapForcesKnownDetour) {
  // Wall at x = 5 for y = 0..8, gap at (5, 9). Corner cutting is forbidden, so the gap is
  // entered from (4, 9) and left to (6, 9): octile(0,0 -> 4,9) + 2 + octile(6,9 -> 9,0).
  OccupancyGrid g(10, 10);
  for (int y = 0; y <= 8; ++y) g.SetBlocked(5, y);
  const auto len = PlanBoth(g, {0, 0}, {9, 0});
  ASSERT_TRUE(len.has_value());
  EXPECT_NEAR(*len, (5 + 4 * std::sqrt(2.0)) + 2 + (6 + 3 * std::sqrt(2.0)), 1e-12);
}

TEST(GridPlanners, DiagonalGapBetweenBlockedCellsIsNotPassable) {
  OccupancyGrid g(2, 2);
  g.SetBlocked(1, 0);
  g.SetBlocked(0, 1);
  EXPECT_FALSE(PlanBoth(g, {0, 0}, {1, 1}).has_value());
  EXPECT_FALSE(IsLegalMove(g, {0, 0}, {1, 1}));
  // A diagonal wall of single cells is a closed wall.
  OccupancyGrid d(8, 8);
  for (int i = 0; i < 8; ++i) d.SetBlocked(i, 7 - i);
  EXPECT_FALSE(PlanBoth(d, {0, 0}, {7, 7}).has_value());
  // One blocked corner cell already forbids the diagonal step: length 2, not sqrt(2).
  OccupancyGrid one(3, 3);
  one.SetBlocked(1, 0);
  const auto len = PlanBoth(one, {0, 0}, {1, 1});
  ASSERT_TRUE(len.has_value());
  EXPECT_NEAR(*len, 2.0, 1e-12);
}

TEST(GridPlanners, TrivialAndInvalidQueries) {
  OccupancyGrid g(5, 1);
  const auto corridor = PlanBoth(g, {0, 0}, {4, 0});
  ASSERT_TRUE(corridor.has_value());
  EXPECT_DOUBLE_EQ(*corridor, 4.0);
  const auto same = PlanBoth(g, {2, 0}, {2, 0});
  ASSERT_TRUE(same.has_value());
  EXPECT_DOUBLE_EQ(*same, 0.0);
  g.SetBlocked(2, 0);
  EXPECT_FALSE(PlanBoth(g, {0, 0}, {4, 0}).has_value());   // wall across: no path
  EXPECT_FALSE(PlanBoth(g, {2, 0}, {4, 0}).has_value());   // start blocked
  EXPECT_FALSE(PlanBoth(g, {0, 0}, {5, 0}).has_value());   // goal outside
  EXPECT_FALSE(PlanBoth(g, {-1, 0}, {1, 0}).has_value());  // start outside
}

// JPS must equal A*, and both the independent Dijkstra, on random grids; one planner object per
// algorithm serves all queries so memory reuse across grids and queries is exercised too.
TEST(GridPlanners, JpsEqualsAStarOnRandomGrids) {
  Rng rng(20240611);
  AStarPlanner astar;
  JpsPlanner jps;
  size_t unreachable = 0, reachable = 0;
  const int sizes[][2] = {{50, 50}, {33, 17}, {8, 40}, {64, 64}};
  for (const double density : {0.2, 0.3, 0.4}) {
    for (const auto& size : sizes) {
      const OccupancyGrid g = RandomGrid(size[0], size[1], density, rng);
      for (const GridScenario& q : RandomQueries(g, 150, rng)) {
        const auto a = astar.Plan(g, q.start, q.goal);
        const auto j = jps.Plan(g, q.start, q.goal);
        const auto ref = ReferenceDistance(g, q.start, q.goal);
        ASSERT_EQ(a.has_value(), ref.has_value());
        ASSERT_EQ(j.has_value(), ref.has_value())
            << "density " << density << " start " << q.start.x << "," << q.start.y << " goal "
            << q.goal.x << "," << q.goal.y;
        if (!ref) {
          ++unreachable;
          continue;
        }
        ++reachable;
        ASSERT_NEAR(a->length, *ref, 1e-9);
        ASSERT_NEAR(j->length, *ref, 1e-9) << "density " << density << " start " << q.start.x << ","
                                           << q.start.y << " goal " << q.goal.x << "," << q.goal.y;
        ExpectWellFormed(g, *a, q.start, q.goal);
        ExpectWellFormed(g, *j, q.start, q.goal);
      }
    }
  }
  EXPECT_GT(unreachable, 100u);
  EXPECT_GT(reachable, 500u);
}

TEST(GridPlanners, JpsExpandsFewerNodesThanAStarOnOpenGrid) {
  const OccupancyGrid g(50, 50);
  AStarPlanner astar;
  JpsPlanner jps;
  ASSERT_TRUE(astar.Plan(g, {0, 10}, {49, 20}).has_value());
  ASSERT_TRUE(jps.Plan(g, {0, 10}, {49, 20}).has_value());
  EXPECT_LT(jps.last_expanded() * 5, astar.last_expanded());
}

}  // namespace
}  // namespace safevln
