// Waypoint collisions (W-C) of Safe-VLN: a candidate waypoint is in a collision area when the
// agent cannot stand there, i.e. its position (at the agent's floor height, as
// CandidatePosition gives it) is not navigable (NavMesh::IsNavigable). The W-C of a decision
// step is the fraction of its candidates in collision areas; the W-C of an episode is the mean
// over its steps (steps without candidates are skipped: they have no fraction).
//
// Each candidate also records whether the straight move to it collides, as the low-level
// controller would execute it (references.md section 8): the straight segment with
// NavMesh::TryStep without sliding (kSegment), or rotate-then-forward in forward_step_m steps
// with sliding and Habitat's collided rule, floor(d / step) of them (kForwardSteps).
#pragma once

#include <vector>

#include "safevln/core/math.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/safety/heatmap.h"

namespace safevln {

enum class StraightMoveCheck { kSegment, kForwardSteps };

struct WaypointCollisionConfig {
  StraightMoveCheck move_check = StraightMoveCheck::kSegment;
  // kSegment: the move collides when it stops farther than this (horizontally) from the
  // candidate. TryStep stops 1 mm before a wall, so anything above that is a blocked move.
  float reach_tolerance_m = 0.01f;
  float forward_step_m = 0.25f;  // kForwardSteps
  void Validate() const;         // throws ConfigError
};

struct CandidateCollision {
  Vec3f position = Vec3f::Zero();
  bool in_collision_area = false;  // not navigable
  bool move_collides = false;      // the straight move from the agent is blocked
};

struct WaypointCollisionStep {
  std::vector<CandidateCollision> candidates;
  int num_in_collision_area = 0;
  int num_blocked_moves = 0;
  // Fractions over the candidates (0 when there are none).
  double waypoint_collision_rate = 0.0;  // the step's W-C
  double blocked_move_rate = 0.0;
};

WaypointCollisionStep ClassifyWaypoints(const NavMesh& navmesh, const Vec3f& agent_position,
                                        const std::vector<Vec3f>& candidate_positions,
                                        const WaypointCollisionConfig& config = {});
WaypointCollisionStep ClassifyWaypoints(const NavMesh& navmesh, const Vec3f& agent_position,
                                        const std::vector<WaypointCandidate>& candidates,
                                        const WaypointCollisionConfig& config = {});

// W-C of an episode: mean over the steps that had candidates.
class WaypointCollisionMeter {
 public:
  void Add(const WaypointCollisionStep& step);
  double Mean() const { return steps_ == 0 ? 0.0 : sum_ / steps_; }
  double MeanBlockedMoves() const { return steps_ == 0 ? 0.0 : blocked_sum_ / steps_; }
  int steps() const { return steps_; }
  long candidates() const { return candidates_; }

 private:
  double sum_ = 0.0, blocked_sum_ = 0.0;
  int steps_ = 0;
  long candidates_ = 0;
};

}  // namespace safevln
