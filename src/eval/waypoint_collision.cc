#include "safevln/eval/waypoint_collision.h"

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/navmesh/collision_rule.h"

namespace safevln {
namespace {

float HorizontalDistance(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

bool SegmentBlocked(const NavMesh& nav, const Vec3f& from, const Vec3f& to, float tolerance) {
  return HorizontalDistance(nav.TryStep(from, to, /*allow_sliding=*/false), to) > tolerance;
}

// The controller's forward steps along the horizontal direction to the candidate: blocked
// when any step collides (Habitat's rule, with sliding as in R2R-CE).
bool ForwardStepsBlocked(const NavMesh& nav, const Vec3f& from, const Vec3f& to, float step) {
  Vec3f dir(to.x() - from.x(), 0.0f, to.z() - from.z());
  const float d = dir.norm();
  if (d <= 0.0f) return false;
  dir *= step / d;
  const int steps = static_cast<int>(std::floor(d / step));
  Vec3f p = from;
  for (int i = 0; i < steps; ++i) {
    const Vec3f e = p + dir;
    const Vec3f f = nav.TryStep(p, e, /*allow_sliding=*/true);
    if (StepCollided(p, e, f)) return true;
    p = f;
  }
  return false;
}

}  // namespace

void WaypointCollisionConfig::Validate() const {
  if (!(reach_tolerance_m > 0.0f)) {
    throw ConfigError("waypoint_collision.reach_tolerance_m", "must be > 0");
  }
  if (!(forward_step_m > 0.0f)) {
    throw ConfigError("waypoint_collision.forward_step_m", "must be > 0");
  }
}

WaypointCollisionStep ClassifyWaypoints(const NavMesh& navmesh, const Vec3f& agent_position,
                                        const std::vector<Vec3f>& candidate_positions,
                                        const WaypointCollisionConfig& config) {
  config.Validate();
  WaypointCollisionStep step;
  for (const Vec3f& p : candidate_positions) {
    CandidateCollision c;
    c.position = p;
    c.in_collision_area = !navmesh.IsNavigable(p);
    c.move_collides = config.move_check == StraightMoveCheck::kSegment
                          ? SegmentBlocked(navmesh, agent_position, p, config.reach_tolerance_m)
                          : ForwardStepsBlocked(navmesh, agent_position, p, config.forward_step_m);
    step.num_in_collision_area += c.in_collision_area ? 1 : 0;
    step.num_blocked_moves += c.move_collides ? 1 : 0;
    step.candidates.push_back(c);
  }
  if (!step.candidates.empty()) {
    const double n = static_cast<double>(step.candidates.size());
    step.waypoint_collision_rate = step.num_in_collision_area / n;
    step.blocked_move_rate = step.num_blocked_moves / n;
  }
  return step;
}

WaypointCollisionStep ClassifyWaypoints(const NavMesh& navmesh, const Vec3f& agent_position,
                                        const std::vector<WaypointCandidate>& candidates,
                                        const WaypointCollisionConfig& config) {
  std::vector<Vec3f> positions;
  positions.reserve(candidates.size());
  for (const WaypointCandidate& c : candidates) positions.push_back(c.position);
  return ClassifyWaypoints(navmesh, agent_position, positions, config);
}

void WaypointCollisionMeter::Add(const WaypointCollisionStep& step) {
  if (step.candidates.empty()) return;
  sum_ += step.waypoint_collision_rate;
  blocked_sum_ += step.blocked_move_rate;
  ++steps_;
  candidates_ += static_cast<long>(step.candidates.size());
}

}  // namespace safevln
