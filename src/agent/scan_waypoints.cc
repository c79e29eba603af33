#include "safevln/agent/scan_waypoints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/error.h"

namespace safevln {

void ScanWaypointConfig::Validate() const {
  SafeWaypointConfig::Validate();
  geometric.Validate();
  if (!(mask.clearance_m >= 0.0f) || !std::isfinite(mask.clearance_m)) {
    throw ConfigError("scan_waypoints.mask.clearance_m", "must be a finite number >= 0");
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
  out.mask = MaskFromHeadingRanges(ranges, config.mask.clearance_m, config.mask.block_unseen_rows);
  out.occupied_proportion = OccupiedProportion(out.mask);
  const std::vector<float> free = FreeRangePerRow(ranges, scan.range_max, &out.covered_rows);
  out.heatmap = GeometricHeatmapPredictor(config.geometric).HeatmapFromRanges(free);
  out.hits = ranges.hits;
  SafeWaypointSet safe = ProposeSafeWaypoints(out.heatmap, &out.mask, config);
  out.fused = safe.fused;
  out.dropped_below_min_score = safe.dropped_below_min_score;
  for (const SafeWaypoint& w : safe.waypoints) {
    ScanWaypoint s;
    static_cast<SafeWaypoint&>(s) = w;
    s.clearance_m = NearestHitDistance(out.hits, Vec2f(w.forward_m, w.left_m));
    out.waypoints.push_back(s);
  }
  return out;
}

}  // namespace safevln
