// W-C accounting (the paper's waypoint collision): per planning step the fraction of the
// proposed waypoints that lie in a collision area; per episode the mean over the steps that
// proposed any. Which waypoints collide is decided by whoever knows the ground truth (the
// evaluator's navmesh in simulation, a map or a later scan on a robot).
#pragma once

namespace safevln {

class WaypointCollisionRateMeter {
 public:
  // One planning step; steps without waypoints are not counted.
  void Add(int waypoints_in_collision, int waypoints);
  double Mean() const { return steps_ == 0 ? 0.0 : sum_ / steps_; }
  int steps() const { return steps_; }

 private:
  double sum_ = 0.0;
  int steps_ = 0;
};

}  // namespace safevln
