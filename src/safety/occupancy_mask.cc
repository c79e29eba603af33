#include "safevln/safety/occupancy_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "safevln/core/median.h"
#include "safevln/core/point_index.h"

namespace safevln {

HeadingRanges BinScanByHeading(const LaserScan& scan, const MaskConfig& config, bool with_hits) {
  HeadingRanges out;
  out.range.fill(std::numeric_limits<float>::infinity());
  out.covered.fill(false);
  const bool median = config.row_range == MaskConfig::RowRange::kMedian;
  std::vector<std::vector<double>> row_beams(median ? PolarGrid::kNumHeadings : 0);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const BeamKind kind = ClassifyBeam(scan, i);
    if (kind == BeamKind::kInvalid) continue;
    // CCW beam angle in the agent frame -> clockwise heading of the heatmap rows.
    const double ccw = scan.AngleOf(i) + config.sensor_yaw_offset_rad;
    const int row = HeadingRowOfClockwiseAngle(-ccw);
    out.covered[row] = true;
    if (median) {
      row_beams[static_cast<size_t>(row)].push_back(
          kind == BeamKind::kHit ? scan.ranges[i] : std::numeric_limits<double>::infinity());
    }
    if (kind != BeamKind::kHit) continue;
    if (!median) out.range[row] = std::min(out.range[row], scan.ranges[i]);
    if (with_hits)
      out.hits.emplace_back(static_cast<float>(scan.ranges[i] * std::cos(ccw)),
                            static_cast<float>(scan.ranges[i] * std::sin(ccw)));
  }
  for (size_t row = 0; row < row_beams.size(); ++row) {
    if (!row_beams[row].empty()) out.range[row] = static_cast<float>(Median(row_beams[row]));
  }
  return out;
}

Vec2f CellCentre(int heading_row, int range_column) {
  const double ccw = -heading_row * PolarGrid::kHeadingBinRad;  // rows run clockwise
  const double r = PolarGrid::RangeOfColumn(range_column);
  return {static_cast<float>(r * std::cos(ccw)), static_cast<float>(r * std::sin(ccw))};
}

namespace {

// Marks the cells whose centre lies closer than clearance_m to any hit. The hash grid keeps it
// at ~1440 cells x the few hits near each (bench_safety BM_OccupancyMaskClearance).
void InflateByClearance(const std::vector<Vec2f>& hits, float clearance_m, PolarGrid* mask) {
  if (hits.empty()) return;
  const PointIndex2D index(hits, clearance_m);
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      if (mask->at(a, d) < 0.0f) continue;
      if (index.NearestWithinCell(CellCentre(a, d)) < clearance_m) mask->at(a, d) = -1.0f;
    }
  }
}

}  // namespace

PolarGrid MaskFromHeadingRanges(const HeadingRanges& ranges, float clearance_m,
                                bool block_unseen_rows) {
  PolarGrid mask;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    if (!ranges.covered[a] && !block_unseen_rows) continue;
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      if (!ranges.covered[a] || PolarGrid::RangeOfColumn(d) >= ranges.range[a]) {
        mask.at(a, d) = -1.0f;
      }
    }
  }
  if (clearance_m > 0.0f) InflateByClearance(ranges.hits, clearance_m, &mask);
  return mask;
}

PolarGrid OccupancyMask(const LaserScan& scan, const MaskConfig& config) {
  return MaskFromHeadingRanges(BinScanByHeading(scan, config, config.clearance_m > 0.0f),
                               config.clearance_m, config.block_unseen_rows);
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
