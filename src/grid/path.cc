#include "safevln/grid/path.h"

#include <cstdlib>

#include "safevln/core/check.h"

namespace safevln {

bool IsLegalMove(const OccupancyGrid& grid, Cell a, Cell b) {
  const int dx = b.x - a.x;
  const int dy = b.y - a.y;
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) return false;
  if (!grid.Passable(a) || !grid.Passable(b)) return false;
  if (dx != 0 && dy != 0) {
    return grid.Passable(a.x + dx, a.y) && grid.Passable(a.x, a.y + dy);
  }
  return true;
}

double SummedLength(const std::vector<Cell>& cells) {
  double length = 0.0;
  for (size_t i = 1; i < cells.size(); ++i) {
    const int dx = std::abs(cells[i].x - cells[i - 1].x);
    const int dy = std::abs(cells[i].y - cells[i - 1].y);
    SAFEVLN_CHECK(dx <= 1 && dy <= 1 && dx + dy > 0);
    length += (dx + dy == 2) ? kSqrt2 : 1.0;
  }
  return length;
}

bool IsValidPath(const OccupancyGrid& grid, const std::vector<Cell>& cells, std::string* why) {
  auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (cells.empty()) return fail("empty path");
  if (!grid.Passable(cells[0])) return fail("start cell is blocked or outside the grid");
  for (size_t i = 1; i < cells.size(); ++i) {
    if (!IsLegalMove(grid, cells[i - 1], cells[i])) {
      return fail("illegal step " + std::to_string(i) + ": (" + std::to_string(cells[i - 1].x) +
                  "," + std::to_string(cells[i - 1].y) + ") -> (" + std::to_string(cells[i].x) +
                  "," + std::to_string(cells[i].y) + ")");
    }
  }
  return true;
}

}  // namespace safevln
