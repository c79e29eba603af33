// Reader for CARMEN log files (http://carmen.sourceforge.net/logger_playback.html), e.g. the
// Radish "*-corrected.log.gz" datasets. Only laser messages are returned:
//   FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
//   ROBOTLASER1 laser_type start_angle fov angular_resolution maximum_range accuracy
//     remission_mode n r_1..r_n m e_1..e_m laser_x laser_y laser_theta robot_x robot_y
//     robot_theta tv rv forward_safety_dist side_safety_dist [turn_axis]
//     ipc_timestamp host logger_timestamp
// FLASER carries no sensor configuration. The log's own PARAM lines set it for the FLASER lines
// that follow them: robot_front_laser_max (m), laser_front_laser_resolution (deg) and
// laser_front_laser_fov (deg, first beam at -fov / 2). Without them, like CARMEN's own reader,
// we assume a SICK LMS: first beam at -90 deg, the increment of
// carmen_laser_guess_angle_increment (1 deg for 180/181 beams, 0.5 deg for 360/361, 0.25 deg
// for 400/401, else 180 deg / (n - 1)) and a maximum range of 80 m.
// CARMEN reports "no return" as the maximum range or a reading past it (81.83 m in the Intel
// log): readings >= the maximum are stored as +inf, LaserScan's kNoReturn, for FLASER and
// ROBOTLASER1 alike.
// Comments (#), empty lines and other messages (ODOM, NEFF, other PARAMs ...) are skipped.
#pragma once

#include <string>
#include <vector>

#include "safevln/sensors/laser_scan.h"

namespace safevln {

// CARMEN world frame: z up, x/y in the floor plane, theta CCW, metres and radians.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

struct CarmenLaser {
  LaserScan scan;     // scan.time = ipc_timestamp
  Pose2D laser_pose;  // FLASER "x y theta" (the corrected pose in *-corrected logs)
  Pose2D robot_pose;  // FLASER "odom_x odom_y odom_theta"
  double logger_timestamp = 0.0;
  int line = 0;              // 1-based line number in the log
  bool robot_laser = false;  // true for ROBOTLASER1, false for FLASER
  // The sensor configuration came from the log (ROBOTLASER1's own fields or PARAM lines), not
  // from CARMEN's defaults.
  bool params_from_log = false;
};

// Reads a (possibly gzipped) log. Throws InputError naming the file, the line and the problem
// for malformed laser lines (too few fields, non-numeric values, negative ranges).
std::vector<CarmenLaser> ReadCarmenLog(const std::string& path);
// Same for log text already in memory; `name` is used in error messages.
std::vector<CarmenLaser> ParseCarmenLog(const std::string& text, const std::string& name);

}  // namespace safevln
