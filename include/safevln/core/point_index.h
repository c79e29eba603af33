// Nearest-point queries over many 2-D points (e.g. every hit of a whole LiDAR log), on a
// uniform hash grid: exact within `cell_m`, and +inf beyond it.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "safevln/core/math.h"

namespace safevln {

class PointIndex2D {
 public:
  PointIndex2D(const std::vector<Vec2f>& points, float cell_m);
  // Distance from p to the nearest point if it is at most cell_m away, else +inf. Points and
  // queries must be finite.
  float NearestWithinCell(const Vec2f& p) const;

 private:
  static int64_t Key(int64_t i, int64_t j) {
    return static_cast<int64_t>((static_cast<uint64_t>(i) << 32) | static_cast<uint32_t>(j));
  }
  int64_t CellOf(float v) const;
  float cell_m_;
  std::unordered_map<int64_t, std::vector<Vec2f>> cells_;
};

}  // namespace safevln
