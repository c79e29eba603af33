// Safe waypoints from a heatmap: Safe-VLN's fusion H* = norm(H + delta M) with the occupancy
// mask M (when one is given), then ETPNav's NMS, in the agent frame (x forward, y left,
// metres). Every agent's candidates come from here: the ETPNav-style agent places them in the
// world (PlaceInWorld), `lidar waypoints` and the safety layer return them as they are.
#pragma once

#include <vector>

#include "safevln/core/math.h"
#include "safevln/safety/heatmap.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

struct SafeWaypointConfig {
  NmsConfig nms;
  float delta = 1e-4f;  // H* = norm(H + delta * M)
  // NMS always returns up to max_predictions picks, so a map with one or two open directions
  // also gets picks from its tail. Picks whose fused score is below this are dropped (0 keeps
  // every pick, as the reference does).
  float min_score = 0.0f;
  void Validate() const;  // throws ConfigError (fields named waypoints.*)
};

struct SafeWaypoint {
  int heading_bin = 0;
  int range_bin = 0;
  float rel_heading_rad = 0.0f;  // CCW from the agent heading, (0, 2 pi]
  float distance_m = 0.0f;
  float forward_m = 0.0f;  // agent frame (x forward, y left)
  float left_m = 0.0f;
  float score = 0.0f;  // H* at the pick
  // The cell is occupied in M (H put more than delta there, or the fusion fell back to H);
  // false without a mask.
  bool in_mask = false;
};

struct SafeWaypointSet {
  Heatmap heatmap;  // H
  Heatmap fused;    // H* (== H without a mask)
  std::vector<SafeWaypoint> waypoints;
  int dropped_below_min_score = 0;
};

// `mask` may be null (no mask: the candidates of H).
SafeWaypointSet ProposeSafeWaypoints(const Heatmap& h, const PolarGrid* mask,
                                     const SafeWaypointConfig& config = {});

// The waypoint as a world candidate of an agent at `agent_pos` with yaw `agent_yaw_rad`
// (simulator frame, CandidatePosition).
WaypointCandidate PlaceInWorld(const SafeWaypoint& w, const Vec3f& agent_pos, float agent_yaw_rad);

// NMS peaks turned into candidate waypoints around the agent.
std::vector<WaypointCandidate> ExtractCandidates(const Heatmap& h, const Vec3f& agent_pos,
                                                 float agent_yaw_rad, const NmsConfig& config = {});

}  // namespace safevln
