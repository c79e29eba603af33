// Safe-VLN as one object between a waypoint-based agent and its robot (or simulator). It needs
// only what a robot has: the agent's waypoint heatmap, an occupancy mask from a scan or depth
// (OccupancyMask, DepthMask), the planner's scores for the waypoints it proposed, and per
// forward step the collision flag and the distance to the waypoint before and after (odometry).
//
//   every planning step   Propose(H, M)        -> safe waypoints (agent frame), H* = norm(H + dM)
//                         StartLeg(k, scores)  -> the agent walks to waypoint k
//   every forward step    ReportForwardStep()  -> keep going, or walk to another waypoint, or plan
//                                                 again (the stall detector fired)
//
// Re-selection takes the next best waypoint of the same step's scores and never one that
// already failed in this step, at most max_reselections_per_step times. With the mask off the
// waypoints come from H (the mask is still used for p_o); with re-selection off a stall is
// counted and the agent keeps going, as without Safe-VLN.
#pragma once

#include <vector>

#include "safevln/safety/candidate_ranking.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/safety/stall_detector.h"

namespace safevln {

struct SafetyLayerConfig {
  bool use_mask = true;  // fuse the occupancy mask into the heatmap
  bool reselect = true;  // re-selection navigator
  SafeWaypointConfig waypoints;
  StallConfig stall;
  int max_reselections_per_step = 3;
  void Validate() const;  // throws ConfigError
};

enum class LegAction {
  kKeepGoing,    // continue toward current_waypoint()
  kNewWaypoint,  // re-selected: walk to current_waypoint() from here
  kReplan,       // stalled and no waypoint left (or re-selection off after a failure): plan again
};

class SafetyLayer {
 public:
  explicit SafetyLayer(const SafetyLayerConfig& config = {});

  // Forgets the episode's statistics.
  void Reset();

  // A planning step: waypoints from `heatmap` (a probability map on the 120 x 12 grid) and,
  // when the mask is on and `mask` is not null, the occupancy mask. Records p_o of `mask`.
  const SafeWaypointSet& Propose(const Heatmap& heatmap, const PolarGrid* mask);

  // The agent heads for waypoint `waypoint` of the last Propose(); `scores` has the planner's
  // score for each of those waypoints (higher is better; re-selection ranks by them).
  void StartLeg(int waypoint, std::vector<float> scores);

  // One forward step toward current_waypoint().
  LegAction ReportForwardStep(bool collided, float distance_before_m, float distance_after_m);

  // The current waypoint cannot be reached for another reason (e.g. the robot's local planner
  // says it is blocked): re-select at once when re-selection is on.
  LegAction ReportFailure();

  int current_waypoint() const { return current_; }
  const SafeWaypointSet& last_proposal() const { return proposal_; }
  const SafetyLayerConfig& config() const { return config_; }

  // Episode statistics.
  double occupied_proportion() const { return po_.Mean(); }  // mean p_o over masked steps
  int masked_steps() const { return po_.steps(); }
  int stalls() const { return stalls_; }
  int reselections() const { return reselections_; }

 private:
  LegAction Reselect();

  SafetyLayerConfig config_;
  StallDetector stall_;
  SafeWaypointSet proposal_;
  std::vector<float> scores_;
  std::vector<int> tried_;
  int current_ = -1;
  int reselections_in_step_ = 0;
  OccupiedProportionMeter po_;
  int stalls_ = 0, reselections_ = 0;
};

}  // namespace safevln
