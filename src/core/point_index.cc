#include "safevln/core/point_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/check.h"

namespace safevln {

PointIndex2D::PointIndex2D(const std::vector<Vec2f>& points, float cell_m) : cell_m_(cell_m) {
  SAFEVLN_CHECK(cell_m > 0.0f);
  for (const Vec2f& p : points) {
    SAFEVLN_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()));
    cells_[Key(CellOf(p.x()), CellOf(p.y()))].push_back(p);
  }
}

int64_t PointIndex2D::CellOf(float v) const {
  return static_cast<int64_t>(std::floor(v / cell_m_));
}

float PointIndex2D::NearestWithinCell(const Vec2f& p) const {
  SAFEVLN_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()));
  float best = std::numeric_limits<float>::infinity();
  const int64_t ci = CellOf(p.x()), cj = CellOf(p.y());
  // A point within cell_m lies in the 3 x 3 cells around p's cell.
  for (int64_t di = -1; di <= 1; ++di) {
    for (int64_t dj = -1; dj <= 1; ++dj) {
      const auto it = cells_.find(Key(ci + di, cj + dj));
      if (it == cells_.end()) continue;
      for (const Vec2f& q : it->second) best = std::min(best, (q - p).norm());
    }
  }
  return best <= cell_m_ ? best : std::numeric_limits<float>::infinity();
}

}  // namespace safevln
