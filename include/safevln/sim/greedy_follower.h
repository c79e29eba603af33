// Habitat's greedy geodesic follower (the R2R-CE teacher / oracle, references.md section 6):
// tries k = 0..N turns (left before right) followed by one forward step through the same
// navmesh filter and takes the first action of the best primitive.
#pragma once

#include <deque>
#include <vector>

#include "safevln/sim/simulator.h"

namespace safevln {

struct FollowerConfig {
  float goal_radius_m = 0.5f;
  double max_turn_deg = 180.0;
  float turn_cost = 0.0125f;
  float collision_cost = 0.25f;
  float obstacle_cost = 0.05f;        // when the step ends closer than obstacle_distance_m
  float obstacle_distance_m = 0.2f;
  float early_accept_reward = 0.99f;
  float min_reward = -0.25f;          // the best primitive must beat this
  int thrash_window = 16;             // alternating L/R actions before committing
};

class GreedyGeodesicFollower {
 public:
  GreedyGeodesicFollower(const Simulator& sim, const Vec3f& goal,
                         const FollowerConfig& config = FollowerConfig());
  // Next action from `state`; STOP within the goal radius or when no path/primitive exists.
  Action NextAction(const AgentState& state);

 private:
  struct Primitive {
    std::vector<Action> actions;
    float reward;
  };
  Primitive BestPrimitive(const AgentState& state) const;
  bool Thrashing() const;

  const Simulator& sim_;
  Vec3f goal_;
  FollowerConfig config_;
  std::deque<Action> committed_;
  std::vector<Action> history_;
};

// Runs the follower from the simulator's current pose until STOP or the action limit; returns
// the actions taken (ending in STOP unless the limit was hit).
std::vector<Action> RunFollower(Simulator& sim, const Vec3f& goal,
                                const FollowerConfig& config = FollowerConfig());

}  // namespace safevln
