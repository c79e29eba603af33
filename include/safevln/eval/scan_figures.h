// Pictures of safe waypoints from real scans (`safevln lidar waypoints`).
#pragma once

#include <vector>

#include "safevln/agent/scan_waypoints.h"
#include "safevln/core/canvas.h"
#include "safevln/core/image.h"
#include "safevln/eval/topdown.h"
#include "safevln/sensors/carmen_log.h"

namespace safevln {

// One scan in its agent frame, forward up: the occupied cells of M shaded red, the scan's
// hits in black, the waypoints as green discs (orange when in the mask), the robot in blue.
TopDownMap DrawScanWaypoints(const ScanWaypoints& proposal, float metres_per_pixel = 0.02f);
// DrawScanWaypoints as a figure: axes in metres (right / forward of the robot), a scale bar and
// a legend.
Canvas ScanWaypointsFigure(const ScanWaypoints& proposal, const std::string& title);

struct LoggedWaypoints {
  Pose2D pose;  // the pose the scan was taken at
  std::vector<Vec2f> hits_world;
  std::vector<Vec2f> waypoints_world;
};

// A step between consecutive scan poses longer than this is a pose jump (a relocalisation or a
// gap in the log, not motion), and the trajectory is not drawn across it. Logs keep a scan every
// metre of travel or less (the corrected Intel Lab log: median 0.67 m, longest 1.16 m).
constexpr double kPoseJumpM = 2.0;

// The trajectory as pieces between pose jumps (steps > max_step_m); each piece holds >= 1 pose.
std::vector<std::vector<Vec2f>> TrajectoryPieces(const std::vector<LoggedWaypoints>& log,
                                                 double max_step_m = kPoseJumpM);

// The whole log in its world frame (x right, y up): hits grey, the trajectory blue (broken at
// pose jumps), the waypoints green. metres_per_pixel grows when the log would need more than
// max_side_px. Coordinates must be finite.
TopDownMap DrawLogMap(const std::vector<LoggedWaypoints>& log, float metres_per_pixel = 0.05f,
                      int max_side_px = 4000);
// DrawLogMap as a figure: axes in world metres, a scale bar, a legend that counts the jumps.
Canvas LogMapFigure(const std::vector<LoggedWaypoints>& log, const std::string& title,
                    float metres_per_pixel = 0.05f, int max_side_px = 4000);

}  // namespace safevln
