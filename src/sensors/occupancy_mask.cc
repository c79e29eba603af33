#include "safevln/sensors/occupancy_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

namespace {

struct Point2 {
  float x, y;
};

// Centre of row a (clockwise angle 3a deg) at range r, in any fixed planar frame.
Point2 RowPoint(int a, float r) {
  const double angle = a * PolarGrid::kHeadingBinRad;
  return {static_cast<float>(r * std::cos(angle)), static_cast<float>(r * std::sin(angle))};
}

// Marks the cells within clearance_m of a row's nearest hit. Brute force over 1440 cells x
// 120 hits: 93 us per mask (bench_safety BM_OccupancyMaskClearance), under 2 % of a decision
// step, so no spatial pruning.
void InflateByClearance(const HeadingRanges& ranges, float clearance_m, PolarGrid* mask) {
  std::vector<Point2> hits;
  for (int b = 0; b < PolarGrid::kNumHeadings; ++b) {
    if (ranges.covered[b] && std::isfinite(ranges.range[b])) {
      hits.push_back(RowPoint(b, ranges.range[b]));
    }
  }
  const float c2 = clearance_m * clearance_m;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      if (mask->at(a, d) < 0.0f) continue;
      const Point2 p = RowPoint(a, PolarGrid::RangeOfColumn(d));
      for (const Point2& q : hits) {
        const float dx = p.x - q.x, dy = p.y - q.y;
        if (dx * dx + dy * dy < c2) {
          mask->at(a, d) = -1.0f;
          break;
        }
      }
    }
  }
}

}  // namespace

PolarGrid MaskFromHeadingRanges(const HeadingRanges& ranges, float clearance_m) {
  PolarGrid mask;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    if (!ranges.covered[a]) continue;
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      if (PolarGrid::RangeOfColumn(d) >= ranges.range[a]) mask.at(a, d) = -1.0f;
    }
  }
  if (clearance_m > 0.0f) InflateByClearance(ranges, clearance_m, &mask);
  return mask;
}

PolarGrid OccupancyMask(const LaserScan& scan, const MaskConfig& config) {
  return MaskFromHeadingRanges(BinScanByHeading(scan, config), config.clearance_m);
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
