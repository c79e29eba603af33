#include "safevln/grid/astar.h"

#include <algorithm>

namespace safevln {
namespace {

Path TracePath(const OccupancyGrid& grid, const GridSearchState& state, int goal) {
  Path path;
  path.length = state.G(goal);
  for (int i = goal; i >= 0; i = state.Parent(i)) path.cells.push_back(grid.CellOf(i));
  std::reverse(path.cells.begin(), path.cells.end());
  return path;
}

}  // namespace

std::optional<Path> AStarPlanner::Plan(const OccupancyGrid& grid, Cell start, Cell goal) {
  expanded_ = 0;
  if (!grid.Passable(start) || !grid.Passable(goal)) return std::nullopt;
  state_.Begin(grid.padded_size());
  const uint8_t* blocked = grid.padded_data();
  const int stride = grid.stride();
  const int goal_index = grid.Index(goal.x, goal.y);
  state_.Relax(grid.Index(start.x, start.y), 0.0, OctileDistance(start, goal), -1);
  constexpr int kDx[4] = {1, -1, 0, 0};
  constexpr int kDy[4] = {0, 0, 1, -1};
  constexpr int kDiagX[4] = {1, 1, -1, -1};
  constexpr int kDiagY[4] = {1, -1, 1, -1};
  for (int i = state_.PopBest(); i >= 0; i = state_.PopBest()) {
    if (i == goal_index) return TracePath(grid, state_, i);
    ++expanded_;
    const Cell c = grid.CellOf(i);
    const double g = state_.G(i);
    for (int k = 0; k < 4; ++k) {
      const int n = i + kDx[k] + kDy[k] * stride;
      if (blocked[n] != 0) continue;
      const Cell nc{c.x + kDx[k], c.y + kDy[k]};
      state_.Relax(n, g + 1.0, OctileDistance(nc, goal), i);
    }
    for (int k = 0; k < 4; ++k) {
      // No corner cutting: both orthogonal cells beside the diagonal step must be free.
      const int side_x = i + kDiagX[k];
      const int side_y = i + kDiagY[k] * stride;
      const int n = side_x + kDiagY[k] * stride;
      if ((blocked[n] | blocked[side_x] | blocked[side_y]) != 0) continue;
      const Cell nc{c.x + kDiagX[k], c.y + kDiagY[k]};
      state_.Relax(n, g + kSqrt2, OctileDistance(nc, goal), i);
    }
  }
  return std::nullopt;
}

}  // namespace safevln
