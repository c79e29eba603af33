// Jump Point Search (Harabor & Grastien 2011) for the 8-connected grid without corner cutting:
// a diagonal move needs both orthogonal cells beside it free. With that rule diagonal moves
// have no forced neighbours, and a straight move from p to x forces the side cell n = x + s
// (s perpendicular) when n is free and p + s is blocked (p could not reach n diagonally), so n
// and the diagonal x + d + s become successors. Returns the same optimal lengths as A*.
#pragma once

#include <cstddef>
#include <optional>

#include "safevln/grid/occupancy_grid.h"
#include "safevln/grid/path.h"
#include "safevln/grid/search_state.h"

namespace safevln {

// Holds the search memory; reuse one object for many queries (not thread-safe: one per thread).
class JpsPlanner {
 public:
  // The returned path lists every cell (jump points are expanded), like AStarPlanner.
  std::optional<Path> Plan(const OccupancyGrid& grid, Cell start, Cell goal);
  // Jump points expanded by the last Plan call.
  size_t last_expanded() const { return expanded_; }

 private:
  int Jump(int index, int dx, int dy) const;
  int JumpStraight(int index, int step, int side) const;
  void ExpandSuccessors(int index, Cell cell);

  GridSearchState state_;
  const uint8_t* blocked_ = nullptr;
  int stride_ = 0;
  int goal_ = -1;
  Cell goal_cell_;
  size_t expanded_ = 0;
};

}  // namespace safevln
