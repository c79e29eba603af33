#include "safevln/safety/waypoint_collision_rate.h"

#include "safevln/core/check.h"

namespace safevln {

void WaypointCollisionRateMeter::Add(int in_collision, int waypoints) {
  SAFEVLN_CHECK(in_collision >= 0 && in_collision <= waypoints);
  if (waypoints == 0) return;
  sum_ += static_cast<double>(in_collision) / waypoints;
  ++steps_;
}

}  // namespace safevln
