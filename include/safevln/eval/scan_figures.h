// Pictures of safe waypoints from real scans (`safevln lidar waypoints`).
#pragma once

#include <vector>

#include "safevln/agent/scan_waypoints.h"
#include "safevln/core/image.h"
#include "safevln/sensors/carmen_log.h"

namespace safevln {

// One scan in its agent frame, forward up: the occupied cells of M shaded red, the scan's
// hits in black, the waypoints as green discs (orange when in the mask), the robot in blue.
ImageU8 DrawScanWaypoints(const ScanWaypoints& proposal, float metres_per_pixel = 0.02f);

struct LoggedWaypoints {
  Pose2D pose;  // the pose the scan was taken at
  std::vector<Vec2f> hits_world;
  std::vector<Vec2f> waypoints_world;
};

// The whole log in its world frame (x right, y up): hits grey, the trajectory blue, the
// waypoints green. metres_per_pixel grows when the log would need more than max_side_px.
// Coordinates must be finite.
ImageU8 DrawLogMap(const std::vector<LoggedWaypoints>& log, float metres_per_pixel = 0.05f,
                   int max_side_px = 4000);

}  // namespace safevln
