#include "safevln/agent/scan_waypoints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/error.h"

namespace safevln {

void ScanWaypointConfig::Validate() const {
  nms.Validate();
  geometric.Validate();
  if (!(delta >= 0.0f) || !std::isfinite(delta)) {
    throw ConfigError("scan_waypoints.delta", "must be a finite number >= 0");
  }
  if (!(mask.clearance_m >= 0.0f) || !std::isfinite(mask.clearance_m)) {
    throw ConfigError("scan_waypoints.mask.clearance_m", "must be a finite number >= 0");
  }
  if (!(min_score >= 0.0f && min_score < 1.0f)) {
    throw ConfigError("scan_waypoints.min_score", "must be in [0, 1)");
  }
  if (!std::isfinite(mask.sensor_yaw_offset_rad)) {
    throw ConfigError("scan_waypoints.mask.sensor_yaw_offset_rad", "must be finite");
  }
}

std::vector<Vec2f> ScanHitPoints(const LaserScan& scan, float yaw_offset_rad) {
  MaskConfig frame;
  frame.sensor_yaw_offset_rad = yaw_offset_rad;
  return BinScanByHeading(scan, frame).hits;
}

Pose2D ToWorld(const Pose2D& sensor, float forward_m, float left_m) {
  const double c = std::cos(sensor.theta), s = std::sin(sensor.theta);
  return {sensor.x + c * forward_m - s * left_m, sensor.y + s * forward_m + c * left_m,
          WrapAngle(sensor.theta + std::atan2(left_m, forward_m))};
}

namespace {

float NearestHitDistance(const std::vector<Vec2f>& hits, const Vec2f& p) {
  float best = std::numeric_limits<float>::infinity();
  for (const Vec2f& h : hits) best = std::min(best, (h - p).norm());
  return best;
}

// The geometric predictor's input: the free range of each row, 0 for rows the scanner did not
// cover (no measurement, so no waypoint there, e.g. behind a 180 deg scanner). A row that saw
// no return is free only up to the scanner's range_max.
std::vector<float> FreeRangePerRow(const HeadingRanges& ranges, float range_max_m,
                                   int* covered_rows) {
  std::vector<float> free(PolarGrid::kNumHeadings, 0.0f);
  *covered_rows = 0;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    if (!ranges.covered[a]) continue;
    free[a] = std::min(ranges.range[a], range_max_m);
    ++*covered_rows;
  }
  return free;
}

}  // namespace

ScanWaypoints ProposeScanWaypoints(const LaserScan& scan, const ScanWaypointConfig& config) {
  config.Validate();
  ScanWaypoints out;
  const HeadingRanges ranges = BinScanByHeading(scan, config.mask);
  out.mask = MaskFromHeadingRanges(ranges, config.mask.clearance_m);
  out.occupied_proportion = OccupiedProportion(out.mask);
  const std::vector<float> free = FreeRangePerRow(ranges, scan.range_max, &out.covered_rows);
  out.heatmap = GeometricHeatmapPredictor(config.geometric).HeatmapFromRanges(free);
  out.fused = FuseHeatmap(out.heatmap, out.mask, config.delta);
  out.hits = ranges.hits;
  for (const HeatmapPeak& peak : HeatmapNms(out.fused, config.nms)) {
    if (peak.score < config.min_score) {
      ++out.dropped_below_min_score;
      continue;
    }
    ScanWaypoint w;
    w.heading_bin = peak.heading_bin;
    w.range_bin = peak.range_bin;
    w.rel_heading_rad = HeadingBinToRelativeYaw(peak.heading_bin);
    w.distance_m = RangeBinToDistance(peak.range_bin);
    w.forward_m = w.distance_m * std::cos(w.rel_heading_rad);
    w.left_m = w.distance_m * std::sin(w.rel_heading_rad);
    w.score = peak.score;
    w.in_mask = out.mask.at(peak.heading_bin, peak.range_bin) < 0.0f;
    w.clearance_m = NearestHitDistance(out.hits, Vec2f(w.forward_m, w.left_m));
    out.waypoints.push_back(w);
  }
  return out;
}

}  // namespace safevln
