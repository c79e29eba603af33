#include "safevln/grid/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include "safevln/core/check.h"

namespace safevln {

OccupancyGrid::OccupancyGrid(int width, int height, double cell_size, Vec2f origin)
    : width_(width), height_(height), cell_size_(cell_size), origin_(origin) {
  SAFEVLN_CHECK(width >= 0 && height >= 0);
  SAFEVLN_CHECK(cell_size > 0.0);
  cells_.assign(static_cast<size_t>(width + 2) * (height + 2), 1);
  Fill(false);
}

OccupancyGrid::OccupancyGrid(int width, int height, const std::vector<uint8_t>& blocked,
                             double cell_size, Vec2f origin)
    : OccupancyGrid(width, height, cell_size, origin) {
  SAFEVLN_CHECK(blocked.size() == static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      cells_[Index(x, y)] = blocked[static_cast<size_t>(y) * width + x] != 0 ? 1 : 0;
    }
  }
}

void OccupancyGrid::SetBlocked(int x, int y, bool blocked) {
  SAFEVLN_CHECK(InBounds(x, y));
  cells_[Index(x, y)] = blocked ? 1 : 0;
}

void OccupancyGrid::Fill(bool blocked) {
  for (int y = 0; y < height_; ++y) {
    std::fill_n(cells_.begin() + Index(0, y), width_, blocked ? 1 : 0);
  }
}

size_t OccupancyGrid::CountBlocked() const {
  size_t n = 0;
  for (int y = 0; y < height_; ++y) {
    n += std::count(cells_.begin() + Index(0, y), cells_.begin() + Index(0, y) + width_, 1);
  }
  return n;
}

std::vector<uint8_t> OccupancyGrid::ToBlockedMask() const {
  std::vector<uint8_t> mask(static_cast<size_t>(width_) * height_);
  for (int y = 0; y < height_; ++y) {
    std::copy_n(cells_.begin() + Index(0, y), width_,
                mask.begin() + static_cast<size_t>(y) * width_);
  }
  return mask;
}

Vec2f OccupancyGrid::CellCenter(Cell c) const {
  const float s = static_cast<float>(cell_size_);
  return origin_ + Vec2f((c.x + 0.5f) * s, (c.y + 0.5f) * s);
}

std::optional<Cell> OccupancyGrid::WorldToCell(const Vec2f& p) const {
  const double fx = std::floor((p.x() - origin_.x()) / cell_size_);
  const double fy = std::floor((p.y() - origin_.y()) / cell_size_);
  if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) return std::nullopt;
  return Cell{static_cast<int>(fx), static_cast<int>(fy)};
}

}  // namespace safevln
