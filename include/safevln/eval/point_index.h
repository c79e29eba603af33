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
  // Distance from p to the nearest point if it is at most cell_m away, else +inf.
  float NearestWithinCell(const Vec2f& p) const;

 private:
  int64_t Key(int64_t i, int64_t j) const { return (i << 32) ^ (j & 0xffffffff); }
  int64_t CellOf(float v) const;
  float cell_m_;
  std::unordered_map<int64_t, std::vector<Vec2f>> cells_;
};

}  // namespace safevln
