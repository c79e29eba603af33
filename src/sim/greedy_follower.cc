#include "safevln/sim/greedy_follower.h"

#include <cmath>

namespace safevln {

GreedyGeodesicFollower::GreedyGeodesicFollower(const Simulator& sim, const Vec3f& goal,
                                               const FollowerConfig& config)
    : sim_(sim), goal_(goal), config_(config) {}

GreedyGeodesicFollower::Primitive GreedyGeodesicFollower::BestPrimitive(
    const AgentState& state) const {
  const NavMesh& nav = sim_.navmesh();
  const float geo_before = nav.GeodesicDistance(state.position, goal_);
  const int max_turns =
      static_cast<int>(std::lround(config_.max_turn_deg / sim_.config().turn_angle_deg));
  const float step = sim_.config().forward_step_m;
  Primitive best{{Action::kStop}, -INFINITY};
  for (int k = 0; k <= max_turns; ++k) {
    for (Action turn : {Action::kTurnLeft, Action::kTurnRight}) {
      if (k == 0 && turn == Action::kTurnRight) continue;  // k = 0 has one candidate
      AgentState s = state;
      std::vector<Action> actions(k, turn);
      for (int i = 0; i < k; ++i) s = sim_.Peek(s, turn).state;
      const StepResult fwd = sim_.Peek(s, Action::kMoveForward);
      actions.push_back(Action::kMoveForward);
      const float geo_after = nav.GeodesicDistance(fwd.state.position, goal_);
      if (!std::isfinite(geo_after)) continue;
      float reward = (geo_before - geo_after) / step - config_.turn_cost * k;
      if (fwd.collided) reward -= config_.collision_cost;
      if (nav.DistanceToClosestObstacle(fwd.state.position, config_.obstacle_distance_m) <
          config_.obstacle_distance_m) {
        reward -= config_.obstacle_cost;
      }
      if (reward > best.reward) best = {actions, reward};
      if (best.reward > config_.early_accept_reward) return best;
    }
  }
  return best;
}

bool GreedyGeodesicFollower::Thrashing() const {
  const int n = config_.thrash_window;
  if (static_cast<int>(history_.size()) < n) return false;
  for (int i = static_cast<int>(history_.size()) - n; i < static_cast<int>(history_.size()); ++i) {
    const Action a = history_[i];
    if (a != Action::kTurnLeft && a != Action::kTurnRight) return false;
    if (i > static_cast<int>(history_.size()) - n && a == history_[i - 1]) return false;
  }
  return true;
}

Action GreedyGeodesicFollower::NextAction(const AgentState& state) {
  Action a = Action::kStop;
  if (!committed_.empty()) {
    a = committed_.front();
    committed_.pop_front();
  } else {
    const float geo = sim_.navmesh().GeodesicDistance(state.position, goal_);
    if (std::isfinite(geo) && geo >= config_.goal_radius_m) {
      Primitive best = BestPrimitive(state);
      if (best.reward > config_.min_reward) {
        a = best.actions.front();
        if (Thrashing()) committed_.assign(best.actions.begin() + 1, best.actions.end());
      }
    }
  }
  history_.push_back(a);
  return a;
}

std::vector<Action> RunFollower(Simulator& sim, const Vec3f& goal, const FollowerConfig& config) {
  GreedyGeodesicFollower follower(sim, goal, config);
  std::vector<Action> actions;
  while (!sim.episode_over()) {
    const Action a = follower.NextAction(sim.state());
    sim.Step(a);
    actions.push_back(a);
  }
  return actions;
}

}  // namespace safevln
