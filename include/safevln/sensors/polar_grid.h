// The 120 x 12 polar grid shared by the waypoint heatmap and the occupancy mask.
//
// Convention of the CWP / ETPNav waypoint predictor (references.md section 7): row a is the
// heading centred a * 3 deg CLOCKWISE from the agent heading (it covers clockwise angles
// [3a - 1.5, 3a + 1.5) deg), column d is the range (d + 1) * 0.25 m.
#pragma once

#include <array>
#include <cstddef>

namespace safevln {

struct PolarGrid {
  static constexpr int kNumHeadings = 120;
  static constexpr int kNumRanges = 12;
  static constexpr int kSize = kNumHeadings * kNumRanges;
  static constexpr double kHeadingBinRad = 2.0 * 3.14159265358979323846 / kNumHeadings;
  static constexpr float kRangeStepM = 0.25f;

  // Row-major: data[a * kNumRanges + d].
  std::array<float, kSize> data{};

  float& at(int heading, int range) { return data[heading * kNumRanges + range]; }
  float at(int heading, int range) const { return data[heading * kNumRanges + range]; }
  float Sum() const;

  // Range of column d: (d + 1) * 0.25 m.
  static float RangeOfColumn(int d) { return static_cast<float>(d + 1) * kRangeStepM; }
};

// Heading row that contains the clockwise angle `cw_rad` (any value; wrapped to [0, 2 pi)).
int HeadingRowOfClockwiseAngle(double cw_rad);

}  // namespace safevln
