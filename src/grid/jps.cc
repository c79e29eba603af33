#include "safevln/grid/jps.h"

#include <algorithm>

namespace safevln {
namespace {

int Sign(int v) { return (v > 0) - (v < 0); }

// Direction of arrival stored as the node tag; kNoDirection marks the start.
constexpr int kNoDirection = 4;
int EncodeDirection(int dx, int dy) { return (dx + 1) * 3 + (dy + 1); }

// Jump points are joined by straight or diagonal segments; fill in the cells between them.
Path TraceJumpPath(const OccupancyGrid& grid, const GridSearchState& state, int goal) {
  std::vector<Cell> jumps;
  for (int i = goal; i >= 0; i = state.Parent(i)) jumps.push_back(grid.CellOf(i));
  std::reverse(jumps.begin(), jumps.end());
  Path path;
  path.length = state.G(goal);
  path.cells.push_back(jumps.front());
  for (size_t k = 1; k < jumps.size(); ++k) {
    Cell c = jumps[k - 1];
    const int dx = Sign(jumps[k].x - c.x);
    const int dy = Sign(jumps[k].y - c.y);
    while (c != jumps[k]) {
      c = {c.x + dx, c.y + dy};
      path.cells.push_back(c);
    }
  }
  return path;
}

}  // namespace

// Scans from `index` in direction `step` (+-1 or +-stride); `side` is the perpendicular offset.
// Stops at the goal or at a cell x with a forced neighbour: x + s free while x - step + s is
// blocked, for s = +-side. Returns the number of steps to the jump point, 0 if the scan hits a
// blocked cell first (counting steps avoids dividing index differences by the stride).
int JpsPlanner::JumpStraight(int index, int step, int side) const {
  const uint8_t* b = blocked_;
  int x = index + step;
  for (int k = 1;; ++k, x += step) {
    if (b[x] != 0) return 0;
    if (x == goal_) return k;
    if ((b[x + side] == 0 && b[x - step + side] != 0) ||
        (b[x - side] == 0 && b[x - step - side] != 0)) {
      return k;
    }
  }
}

// Jumps from `index` in direction (dx, dy); returns the steps to the jump point or 0.
int JpsPlanner::Jump(int index, int dx, int dy) const {
  const int sx = dx;
  const int sy = dy * stride_;
  if (dx == 0 || dy == 0) return JumpStraight(index, sx + sy, dx == 0 ? 1 : stride_);
  const uint8_t* b = blocked_;
  int x = index;
  for (int k = 1;; ++k) {
    // No corner cutting: the diagonal step needs both orthogonal cells beside it.
    if ((b[x + sx] | b[x + sy] | b[x + sx + sy]) != 0) return 0;
    x += sx + sy;
    if (x == goal_) return k;
    // Diagonal moves have no forced neighbours here; x is a jump point when a straight scan
    // from it finds one.
    if (JumpStraight(x, sx, stride_) > 0 || JumpStraight(x, sy, 1) > 0) return k;
  }
}

void JpsPlanner::ExpandSuccessors(int index, Cell c) {
  int dirs[8][2];
  int n = 0;
  auto add = [&dirs, &n](int dx, int dy) {
    dirs[n][0] = dx;
    dirs[n][1] = dy;
    ++n;
  };
  const int tag = state_.Tag(index);
  if (tag == kNoDirection) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx != 0 || dy != 0) add(dx, dy);
      }
    }
  } else {
    const int dx = tag / 3 - 1;
    const int dy = tag % 3 - 1;
    add(dx, dy);
    if (dx != 0 && dy != 0) {
      add(dx, 0);
      add(0, dy);
    } else {
      // Forced neighbours of a straight move: side cell s free and the cell behind it blocked;
      // then both the side cell and the diagonal ahead towards it become successors.
      const int step = dx + dy * stride_;
      for (int s = -1; s <= 1; s += 2) {
        const int side = dx != 0 ? s * stride_ : s;
        if (blocked_[index + side] != 0 || blocked_[index - step + side] == 0) continue;
        const int side_dx = dx != 0 ? 0 : s;
        const int side_dy = dx != 0 ? s : 0;
        add(side_dx, side_dy);
        add(dx + side_dx, dy + side_dy);
      }
    }
  }
  const double g = state_.G(index);
  for (int k = 0; k < n; ++k) {
    const int dx = dirs[k][0];
    const int dy = dirs[k][1];
    const int steps = Jump(index, dx, dy);
    if (steps == 0) continue;
    const int j = index + steps * (dx + dy * stride_);
    const Cell jc{c.x + dx * steps, c.y + dy * steps};
    const double cost = (dx != 0 && dy != 0) ? kSqrt2 * steps : steps;
    state_.Relax(j, g + cost, OctileDistance(jc, goal_cell_), index, EncodeDirection(dx, dy));
  }
}

std::optional<Path> JpsPlanner::Plan(const OccupancyGrid& grid, Cell start, Cell goal) {
  expanded_ = 0;
  if (!grid.Passable(start) || !grid.Passable(goal)) return std::nullopt;
  state_.Begin(grid.padded_size());
  blocked_ = grid.padded_data();
  stride_ = grid.stride();
  goal_ = grid.Index(goal.x, goal.y);
  goal_cell_ = goal;
  state_.Relax(grid.Index(start.x, start.y), 0.0, OctileDistance(start, goal), -1, kNoDirection);
  for (int i = state_.PopBest(); i >= 0; i = state_.PopBest()) {
    if (i == goal_) return TraceJumpPath(grid, state_, i);
    ++expanded_;
    ExpandSuccessors(i, grid.CellOf(i));
  }
  return std::nullopt;
}

}  // namespace safevln
