// A 2-D occupancy grid (blocked / free cells) with a metric frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "safevln/core/math.h"

namespace safevln {

// Integer cell coordinates: x is the column (0..width-1), y the row (0..height-1).
struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

// Cells are stored with a one-cell blocked border so that planners can step to any of the 8
// neighbours of an in-bounds cell without a bounds check (see padded_data()).
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // All cells free. `origin` is the world position of the outer corner of cell (0, 0); cell
  // (x, y) covers [origin + (x, y) * cell_size, origin + (x + 1, y + 1) * cell_size).
  OccupancyGrid(int width, int height, double cell_size = 1.0, Vec2f origin = Vec2f::Zero());
  // `blocked` is row-major (index y * width + x), non-zero = blocked.
  OccupancyGrid(int width, int height, const std::vector<uint8_t>& blocked, double cell_size = 1.0,
                Vec2f origin = Vec2f::Zero());

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_size() const { return cell_size_; }
  const Vec2f& origin() const { return origin_; }

  bool InBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool InBounds(Cell c) const { return InBounds(c.x, c.y); }
  // False outside the grid.
  bool Passable(int x, int y) const { return InBounds(x, y) && cells_[Index(x, y)] == 0; }
  bool Passable(Cell c) const { return Passable(c.x, c.y); }
  // True outside the grid.
  bool Blocked(int x, int y) const { return !Passable(x, y); }
  void SetBlocked(int x, int y, bool blocked = true);  // x, y must be in bounds
  void Fill(bool blocked);
  size_t CountBlocked() const;
  // Row-major copy without the border (1 = blocked).
  std::vector<uint8_t> ToBlockedMask() const;

  // World position of the centre of a cell, and the cell containing a world position.
  Vec2f CellCenter(Cell c) const;
  std::optional<Cell> WorldToCell(const Vec2f& p) const;

  // Padded layout for planners: stride() = width + 2, cell (x, y) at Index(x, y); the border
  // cells (x or y = -1 / width / height) are always blocked (value 1).
  const uint8_t* padded_data() const { return cells_.data(); }
  int stride() const { return width_ + 2; }
  size_t padded_size() const { return cells_.size(); }
  int Index(int x, int y) const { return (y + 1) * (width_ + 2) + (x + 1); }
  Cell CellOf(int index) const { return {index % (width_ + 2) - 1, index / (width_ + 2) - 1}; }

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_size_ = 1.0;
  Vec2f origin_ = Vec2f::Zero();
  std::vector<uint8_t> cells_ = std::vector<uint8_t>(4, 1);
};

}  // namespace safevln
