// Safe-VLN's re-selection navigator: when the agent collides on the way to the chosen waypoint
// and stops making progress, the waypoint is marked blocked (masked in this and every later
// planning step) and the next best ghost of the planner's scores is chosen instead of
// retrying the same one.
//
// "Stops making progress" (StallDetector), over the controller's forward steps of the current
// leg (tryout probes excluded), gain = decrease of the horizontal distance to the leg target:
//   (a) the last `collision_window` (2) forward steps all collided and gained < min_gain_m
//       (0.1 m) together, or
//   (b) the last `stall_window` (4) forward steps gained <= 0 together.
// The history restarts with every leg.
#pragma once

#include <deque>
#include <vector>

#include "safevln/agent/planner.h"

namespace safevln {

struct ReselectionConfig {
  int collision_window = 2;
  float min_gain_m = 0.1f;
  int stall_window = 4;
  int max_per_planning_step = 3;  // re-selections before giving up the planning step
  void Validate() const;          // throws ConfigError
};

class StallDetector {
 public:
  explicit StallDetector(const ReselectionConfig& config = {});
  void Reset();
  // One forward step of the current leg; true when the agent is stalled after it.
  bool Add(bool collided, float distance_before, float distance_after);

 private:
  struct Step {
    bool collided;
    float gain;
  };
  ReselectionConfig config_;
  std::deque<Step> history_;
};

// The best selectable ghost by `logits` whose graph id is not in `excluded` (the graph's
// blocked flags are already part of `selectable`); -1 when none is left.
int NextBestGhost(const std::vector<float>& logits, const PlannerInput& input,
                  const std::vector<int>& excluded_graph_ids);

}  // namespace safevln
