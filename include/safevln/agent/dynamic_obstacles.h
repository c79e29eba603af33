// Safe-VLN's dynamic collisions: with probability p the waypoint the agent selects becomes
// blocked while the agent moves toward it.
//   kPhysical: a person-sized cylinder (r 0.25 m, h 1.7 m) appears at the waypoint through
//     Simulator::AddObstacle (rendering, LiDAR and navmesh; navmesh only when `visible` is
//     false) and stays until the next Reset.
//   kLogical (the paper's protocol): no geometry; the waypoint is only flagged unreachable and
//     the agent is told the move failed (it must re-plan).
// No event is placed within min_goal_distance_m of the goal, nor where the cylinder would
// overlap the agent (within radius + agent_clearance_m). The draw happens for every selection
// (also for skipped placements), so the random stream depends only on the number of
// selections.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/sim/simulator.h"

namespace safevln {

enum class DynamicMode { kPhysical, kLogical };

struct DynamicObstacleConfig {
  bool enabled = false;
  double probability = 0.1;
  DynamicMode mode = DynamicMode::kPhysical;
  float radius_m = 0.25f;
  float height_m = 1.7f;
  float min_goal_distance_m = 1.0f;
  float agent_clearance_m = 0.2f;
  // The cylinder base is sunk this far below the waypoint height (the navmesh surface lies up
  // to a cell height above the floor) so no gap shows under it.
  float base_drop_m = 0.2f;
  // kPhysical: an obstacle that would cut the agent off from the goal (a person standing in
  // the only doorway) is taken away again and the event does not fire. Otherwise the episode
  // becomes impossible for any agent and D-C SR measures the obstacle, not the navigator.
  bool keep_goal_reachable = true;
  // kPhysical: an obstacle that lengthens the agent's route to the goal by more than this
  // (m) is taken away too (`--dynamic-max-route-increase`, a protocol variant: the person
  // then never stands in the only short way, so D-C SR measures recovery from the obstacle,
  // not the length of the way round). Infinity (default) keeps every reachable placement.
  float max_route_increase_m = std::numeric_limits<float>::infinity();
  // kPhysical only. false: the obstacle blocks the navmesh but is not rendered, so neither
  // the cameras nor the LiDAR see it (`--dynamic-mode invisible`, a diagnostic). The teacher
  // planner, which reads geodesics on the navmesh, still knows about it.
  bool visible = true;
  void Validate() const;  // throws ConfigError
};

// kPhysical events also record what the obstacle did to the shortest route, so that a run
// lost to a person standing in the only short way can be found: the agent's geodesic
// distance to the goal just before and just after the obstacle appeared, and the waypoint's
// clearance before it (distance to the nearest edge of the walkable area, capped at 2 m).
// NaN in kLogical.
struct DynamicEvent {
  Vec3f position = Vec3f::Zero();  // the blocked waypoint
  int obstacle_id = -1;            // simulator obstacle id (kPhysical), else -1
  float route_before_m = std::numeric_limits<float>::quiet_NaN();
  float route_after_m = std::numeric_limits<float>::quiet_NaN();
  float clearance_m = std::numeric_limits<float>::quiet_NaN();
};

// Writes per-event lists (kPhysical runs; empty lists when no event fired), in event order:
// dynamic_route_before_m, dynamic_route_increase_m (after - before; null when the obstacle
// cut the agent off) and dynamic_clearance_m. Events without a route record (kLogical) or
// whose goal was already unreachable before are left out.
void AddDynamicRouteStats(const std::vector<DynamicEvent>& events, nlohmann::json* stats);

class DynamicObstacleInjector {
 public:
  explicit DynamicObstacleInjector(const DynamicObstacleConfig& config = {});

  // Removes the obstacles of the previous episode from `sim` and clears the event list.
  void Reset(Simulator& sim);
  // Called when the agent selects `waypoint`; returns the event when one fires.
  std::optional<DynamicEvent> OnSelect(Simulator& sim, Rng& rng, const Vec3f& waypoint,
                                       const Vec3f& agent_position, const Vec3f& goal);

  const std::vector<DynamicEvent>& events() const { return events_; }
  // Events dropped by keep_goal_reachable / by max_route_increase_m in this episode.
  int unreachable_skips() const { return unreachable_skips_; }
  int long_route_skips() const { return long_route_skips_; }
  const DynamicObstacleConfig& config() const { return config_; }

 private:
  DynamicObstacleConfig config_;
  std::vector<DynamicEvent> events_;
  int unreachable_skips_ = 0;
  int long_route_skips_ = 0;
};

// The episode's dynamic-obstacle statistics of an agent: dynamic_events,
// dynamic_unreachable_skips, dynamic_long_route_skips (with a route-increase limit), the route
// statistics (physical obstacles), dynamic_probability (0 when off) and dynamic_mode (none,
// logical, physical or invisible).
void AddDynamicStats(const DynamicObstacleConfig& config, const DynamicObstacleInjector& injector,
                     nlohmann::json* stats);

}  // namespace safevln
