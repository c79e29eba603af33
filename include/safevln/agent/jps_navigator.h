// Low-level controllers that take the agent to a waypoint with the simulator's discrete actions
// (TURN_LEFT / TURN_RIGHT by the turn angle, MOVE_FORWARD by the step):
//
// - NavigateTo: the "ETPNav w/ JPS" baseline (references.md section 9). Every decision step it
//   renders the depth panorama, builds the 50 x 50 egocentric grid (grid/egocentric_grid.h),
//   plans with Jump Point Search from the agent's cell to the target's cell, turns toward the
//   path point `lookahead_m` ahead (rounded to the turn angle) and walks up to
//   `max_forward_per_decision` steps toward it, then replans. A collision ends the decision
//   step early (the pose deviated from the plan). Targets outside the grid are replaced by the
//   point where the segment agent -> target leaves the grid; a blocked target cell by the
//   nearest free cell; an unreachable one by the nearest cell reachable from the agent.
// - NavigateStraight: ETPNav's rotate-then-forward controller (references.md section 8): one
//   rotation toward the target rounded to the turn angle, then floor(d / step) forward steps
//   (the remainder is dropped), no perception.
#pragma once

#include <optional>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/grid/egocentric_grid.h"
#include "safevln/grid/jps.h"
#include "safevln/render/panorama.h"
#include "safevln/sim/simulator.h"

namespace safevln {

struct JpsNavigatorConfig {
  EgocentricGridConfig grid;
  float goal_radius_m = 0.25f;       // reached when the horizontal distance is below this
  float lookahead_m = 0.5f;          // steer toward the first path point this far away
  int max_forward_per_decision = 2;  // forward steps before replanning
  int max_actions = 100;             // action budget of one NavigateTo call
  void Validate() const;             // throws ConfigError
};

struct NavigationResult {
  bool reached = false;
  int actions = 0;                // actions taken (turns + forward steps)
  int collisions = 0;             // forward steps whose collided flag fired
  int decisions = 0;              // plans made (NavigateTo) / 1 (NavigateStraight)
  int failed_plans = 0;           // decisions without any usable path
  float final_distance_m = 0.0f;  // horizontal distance to the target at the end
  double planning_time_us = 0.0;  // JPS only, summed over decisions
  double grid_time_us = 0.0;      // egocentric grid building, summed
  double render_time_us = 0.0;    // depth panoramas, summed
  std::vector<Action> action_log;
  std::vector<Vec3f> positions;  // start first, then one entry per action
};

// The panorama layout of `cfg` as the sensors module describes it.
PanoramaGeometry GeometryOfPanorama(const PanoramaConfig& cfg);

// Turns that rotate by `rel_yaw_rad` (CCW positive) rounded to multiples of `turn_deg`.
std::vector<Action> TurnActions(float rel_yaw_rad, double turn_deg);

// Reusable planning state (grid builder, grid storage, JPS memory) of one agent.
class JpsLocalPlanner {
 public:
  JpsLocalPlanner(const PanoramaConfig& panorama, const EgocentricGridConfig& grid = {});

  struct Plan {
    std::vector<Vec2f> waypoints;  // egocentric metres, agent (0, 0) first, goal last
    Cell goal_cell;
    bool goal_substituted = false;  // the target cell was blocked, outside or unreachable
  };
  // Builds the grid from `depth` and plans to `target_local` (egocentric metres); nullopt
  // when no cell other than the agent's own is reachable. The agent's cell is free whatever
  // the inflation says, and so are the cells within `free_cells` of it (Chebyshev).
  std::optional<Plan> PlanTo(const std::vector<ImageF>& depth, const Vec2f& target_local,
                             int free_cells = 0);
  // PlanTo, then the first path point at least `lookahead_m` from the agent (else the last):
  // where NavigateTo steers. nullopt when PlanTo finds no plan.
  std::optional<Vec2f> AimPoint(const std::vector<ImageF>& depth, const Vec2f& target_local,
                                float lookahead_m, int free_cells = 0);
  const OccupancyGrid& grid() const { return grid_; }
  double last_grid_us() const { return grid_us_; }
  double last_plan_us() const { return plan_us_; }

 private:
  std::optional<Cell> GoalCell(const Vec2f& target_local, bool* substituted);

  EgocentricGridBuilder builder_;
  OccupancyGrid grid_;
  JpsPlanner jps_;
  double grid_us_ = 0.0, plan_us_ = 0.0;
};

NavigationResult NavigateTo(Simulator& sim, const Vec3f& target,
                            const JpsNavigatorConfig& config = {});
NavigationResult NavigateStraight(Simulator& sim, const Vec3f& target, float goal_radius_m = 0.25f);

}  // namespace safevln
