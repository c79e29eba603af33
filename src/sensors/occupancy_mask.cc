#include "safevln/sensors/occupancy_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace safevln {

HeadingRanges BinScanByHeading(const LaserScan& scan, const MaskConfig& config) {
  HeadingRanges out;
  out.range.fill(std::numeric_limits<float>::infinity());
  out.covered.fill(false);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const BeamKind kind = ClassifyBeam(scan, i);
    if (kind == BeamKind::kInvalid) continue;
    // CCW beam angle in the agent frame -> clockwise heading of the heatmap rows.
    const double ccw = scan.AngleOf(i) + config.sensor_yaw_offset_rad;
    const int row = HeadingRowOfClockwiseAngle(-ccw);
    out.covered[row] = true;
    if (kind == BeamKind::kHit) out.range[row] = std::min(out.range[row], scan.ranges[i]);
  }
  return out;
}

PolarGrid MaskFromHeadingRanges(const HeadingRanges& ranges) {
  PolarGrid mask;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    if (!ranges.covered[a]) continue;
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      if (PolarGrid::RangeOfColumn(d) >= ranges.range[a]) mask.at(a, d) = -1.0f;
    }
  }
  return mask;
}

PolarGrid OccupancyMask(const LaserScan& scan, const MaskConfig& config) {
  return MaskFromHeadingRanges(BinScanByHeading(scan, config));
}

PolarGrid FuseMasks(const PolarGrid& a, const PolarGrid& b, MaskNorm norm) {
  PolarGrid out;
  float max_abs = 0.0f;
  for (int i = 0; i < PolarGrid::kSize; ++i) {
    out.data[i] = a.data[i] + b.data[i];
    max_abs = std::max(max_abs, std::fabs(out.data[i]));
  }
  for (float& v : out.data) {
    if (norm == MaskNorm::kClamp) {
      v = std::clamp(v, -1.0f, 0.0f);
    } else if (max_abs > 0.0f) {
      v /= max_abs;
    }
  }
  return out;
}

float OccupiedProportion(const PolarGrid& mask) {
  return -mask.Sum() / static_cast<float>(PolarGrid::kSize);
}

void OccupiedProportionMeter::Add(const PolarGrid& mask) {
  sum_ += OccupiedProportion(mask);
  ++steps_;
}

}  // namespace safevln
