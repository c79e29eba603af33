#include "safevln/sensors/polar_grid.h"

#include <cmath>

namespace safevln {

float PolarGrid::Sum() const {
  double s = 0.0;
  for (float v : data) s += v;
  return static_cast<float>(s);
}

int HeadingRowOfClockwiseAngle(double cw_rad) {
  // Row a covers [a - 0.5, a + 0.5) bins. Beams meant to lie exactly on a boundary (every 12th
  // beam of a 0.25 deg scan) arrive with float rounding of angle_min + i * angle_increment
  // (~1e-5 bins for i ~ 1e3); the 1e-4 bin (0.0003 deg) epsilon puts them on the upper side.
  const double bins = cw_rad / PolarGrid::kHeadingBinRad + 0.5 + 1e-4;
  int row = static_cast<int>(std::floor(bins)) % PolarGrid::kNumHeadings;
  if (row < 0) row += PolarGrid::kNumHeadings;
  return row;
}

}  // namespace safevln
