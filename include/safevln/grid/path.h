// Grid paths on the 8-connected grid without corner cutting, and their octile lengths.
#pragma once

#include <string>
#include <vector>

#include "safevln/grid/occupancy_grid.h"

namespace safevln {

inline constexpr double kSqrt2 = 1.41421356237309504880;

struct Path {
  std::vector<Cell> cells;  // start first, goal last, consecutive cells 8-adjacent
  double length = 0.0;      // in cells (multiply by cell_size for metres)
};

// Shortest distance on an empty 8-connected grid: the octile heuristic.
inline double OctileDistance(Cell a, Cell b) {
  const int dx = a.x > b.x ? a.x - b.x : b.x - a.x;
  const int dy = a.y > b.y ? a.y - b.y : b.y - a.y;
  return dx > dy ? (dx - dy) + kSqrt2 * dy : (dy - dx) + kSqrt2 * dx;
}

// Whether moving from `a` to the 8-neighbour `b` is legal: both cells free and, for a diagonal
// move, both orthogonal cells beside it free (no corner cutting).
bool IsLegalMove(const OccupancyGrid& grid, Cell a, Cell b);

// Sum of step lengths (1 or sqrt(2)); consecutive cells must be 8-adjacent.
double SummedLength(const std::vector<Cell>& cells);

// Checks every step with IsLegalMove; on failure writes the reason to *why (if given).
bool IsValidPath(const OccupancyGrid& grid, const std::vector<Cell>& cells,
                 std::string* why = nullptr);

}  // namespace safevln
