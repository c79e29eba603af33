#include "safevln/agent/dynamic_obstacles.h"

#include <cmath>

#include "safevln/agent/controller.h"
#include "safevln/core/error.h"
#include "safevln/core/json_number.h"

namespace safevln {

void DynamicObstacleConfig::Validate() const {
  if (!(probability >= 0.0 && probability <= 1.0)) {
    throw ConfigError("dynamic.probability", "must be in [0, 1]");
  }
  if (!(radius_m > 0.0f)) throw ConfigError("dynamic.radius_m", "must be > 0");
  if (!(height_m > 0.0f)) throw ConfigError("dynamic.height_m", "must be > 0");
  if (!(min_goal_distance_m >= 0.0f)) {
    throw ConfigError("dynamic.min_goal_distance_m", "must be >= 0");
  }
  if (!(agent_clearance_m >= 0.0f)) throw ConfigError("dynamic.agent_clearance_m", "must be >= 0");
  if (!(base_drop_m >= 0.0f)) throw ConfigError("dynamic.base_drop_m", "must be >= 0");
  if (!(max_route_increase_m >= 0.0f)) {
    throw ConfigError("dynamic.max_route_increase_m", "must be >= 0 (infinity: no limit)");
  }
}

void AddDynamicRouteStats(const std::vector<DynamicEvent>& events, nlohmann::json* stats) {
  nlohmann::json before = nlohmann::json::array(), increase = nlohmann::json::array(),
                 clearance = nlohmann::json::array();
  for (const DynamicEvent& e : events) {
    if (!std::isfinite(e.route_before_m)) continue;
    before.push_back(e.route_before_m);
    increase.push_back(FiniteOrNull(e.route_after_m - e.route_before_m));  // cut off: inf
    clearance.push_back(FiniteOrNull(e.clearance_m));
  }
  (*stats)["dynamic_route_before_m"] = before;
  (*stats)["dynamic_route_increase_m"] = increase;
  (*stats)["dynamic_clearance_m"] = clearance;
}

DynamicObstacleInjector::DynamicObstacleInjector(const DynamicObstacleConfig& config)
    : config_(config) {
  config_.Validate();
}

void DynamicObstacleInjector::Reset(Simulator& sim) {
  for (const DynamicEvent& e : events_) {
    if (e.obstacle_id >= 0) sim.RemoveObstacle(e.obstacle_id);
  }
  events_.clear();
  unreachable_skips_ = 0;
  long_route_skips_ = 0;
  if (config_.enabled && config_.mode == DynamicMode::kPhysical &&
      !sim.navmesh().CanEditObstacles()) {
    ThrowInput("", "--dynamic-mode",
               "physical obstacles need a navmesh built from the scene mesh (pass "
               "--build-navmesh) or use --dynamic-mode logical");
  }
}

std::optional<DynamicEvent> DynamicObstacleInjector::OnSelect(Simulator& sim, Rng& rng,
                                                              const Vec3f& waypoint,
                                                              const Vec3f& agent_position,
                                                              const Vec3f& goal) {
  if (!config_.enabled) return std::nullopt;
  const bool fire = rng.Bernoulli(config_.probability);
  if (!fire) return std::nullopt;
  if ((waypoint - goal).norm() < config_.min_goal_distance_m) return std::nullopt;
  const float keep_out =
      config_.radius_m + sim.navmesh().settings().agent_radius + config_.agent_clearance_m;
  if (PlanarDistance(waypoint, agent_position) < keep_out) return std::nullopt;
  DynamicEvent e;
  e.position = waypoint;
  if (config_.mode == DynamicMode::kPhysical) {
    const Vec3f base = waypoint - Vec3f(0.0f, config_.base_drop_m, 0.0f);
    e.route_before_m = sim.navmesh().GeodesicDistance(agent_position, goal);
    e.clearance_m = sim.navmesh().DistanceToClosestObstacle(waypoint);
    e.obstacle_id = sim.AddObstacle(
        NavObstacle::Cylinder(base, config_.radius_m, config_.height_m + config_.base_drop_m),
        config_.visible);
    e.route_after_m = sim.navmesh().GeodesicDistance(agent_position, goal);
    const bool cut_off = std::isfinite(e.route_before_m) && !std::isfinite(e.route_after_m);
    const bool too_long = std::isfinite(e.route_after_m) &&
                          e.route_after_m - e.route_before_m > config_.max_route_increase_m;
    if ((cut_off && config_.keep_goal_reachable) || too_long) {
      sim.RemoveObstacle(e.obstacle_id);
      ++(too_long ? long_route_skips_ : unreachable_skips_);
      return std::nullopt;
    }
  }
  events_.push_back(e);
  return e;
}

void AddDynamicStats(const DynamicObstacleConfig& config, const DynamicObstacleInjector& injector,
                     nlohmann::json* stats) {
  nlohmann::json& j = *stats;
  j["dynamic_events"] = static_cast<int>(injector.events().size());
  j["dynamic_unreachable_skips"] = injector.unreachable_skips();
  if (std::isfinite(config.max_route_increase_m)) {
    j["dynamic_long_route_skips"] = injector.long_route_skips();
  }
  if (config.enabled && config.mode == DynamicMode::kPhysical) {
    AddDynamicRouteStats(injector.events(), &j);
  }
  j["dynamic_probability"] = config.enabled ? config.probability : 0.0;
  j["dynamic_mode"] = !config.enabled                        ? "none"
                      : config.mode == DynamicMode::kLogical ? "logical"
                      : config.visible                       ? "physical"
                                                             : "invisible";
}

}  // namespace safevln
