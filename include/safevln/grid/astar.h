// A* on the 8-connected grid (octile heuristic, diagonal cost sqrt(2), no corner cutting).
#pragma once

#include <cstddef>
#include <optional>

#include "safevln/grid/occupancy_grid.h"
#include "safevln/grid/path.h"
#include "safevln/grid/search_state.h"

namespace safevln {

// Holds the search memory; reuse one object for many queries (not thread-safe: one per thread).
class AStarPlanner {
 public:
  // nullopt if start or goal is blocked / out of bounds or the goal is unreachable.
  std::optional<Path> Plan(const OccupancyGrid& grid, Cell start, Cell goal);
  // Nodes expanded by the last Plan call.
  size_t last_expanded() const { return expanded_; }

 private:
  GridSearchState state_;
  size_t expanded_ = 0;
};

}  // namespace safevln
