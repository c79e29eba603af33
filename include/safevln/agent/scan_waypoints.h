// Safe waypoints from one planar range scan, with no camera: what a robot with a real LiDAR
// runs. The scan's free range per heading row gives the geometric predictor's heatmap H; the
// same scan gives the Safe-VLN occupancy mask M; then H* = norm(H + delta * M) and ETPNav's
// NMS. Candidates are returned in the agent frame of the mask (x forward, y left, metres; the
// sensor frame when MaskConfig::sensor_yaw_offset_rad = 0), so they do not depend on the
// simulator's axes; ToWorld places them with the pose (CARMEN frame: z up, theta CCW).
#pragma once

#include <vector>

#include "safevln/agent/waypoint_source.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/sensors/carmen_log.h"
#include "safevln/sensors/laser_scan.h"

namespace safevln {

// The safety module's waypoint settings (nms, delta, min_score), with min_score 1e-6: a scan
// with one or two open directions would otherwise also get NMS picks from the heatmap's
// Gaussian tail, which lie next to walls.
struct ScanWaypointConfig : SafeWaypointConfig {
  ScanWaypointConfig() { min_score = 1e-6f; }
  MaskConfig mask;  // clearance_m = 0 is the paper's mask
  GeometricWaypointConfig geometric;
  void Validate() const;  // throws ConfigError
};

struct ScanWaypoint : SafeWaypoint {
  float clearance_m = 0.0f;  // distance to the nearest hit of the scan (+inf without hits)
};

struct ScanWaypoints {
  PolarGrid mask;   // M
  Heatmap heatmap;  // H
  Heatmap fused;    // H*
  std::vector<ScanWaypoint> waypoints;
  std::vector<Vec2f> hits;           // the scan's hits in the same frame (ScanHitPoints)
  float occupied_proportion = 0.0f;  // p_o of M
  int covered_rows = 0;              // heading rows with at least one valid beam
  int dropped_below_min_score = 0;   // NMS picks below ScanWaypointConfig::min_score
};

ScanWaypoints ProposeScanWaypoints(const LaserScan& scan, const ScanWaypointConfig& config);

// Hit points of the scan (x forward, y left of a frame rotated by yaw_offset_rad CCW from the
// sensor, e.g. MaskConfig::sensor_yaw_offset_rad for the agent frame).
std::vector<Vec2f> ScanHitPoints(const LaserScan& scan, float yaw_offset_rad = 0.0f);

// The world pose of a waypoint given in the frame of `sensor` (x forward, y left): its position,
// and theta = the heading from the sensor towards it, in (-pi, pi] (the robot's heading on
// arrival when it drives straight there).
Pose2D ToWorld(const Pose2D& sensor, float forward_m, float left_m);

}  // namespace safevln
