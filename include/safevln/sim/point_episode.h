// Random point-goal episodes on a navmesh (start, heading, goal at a bounded geodesic distance).
// Used by the demo and tests; the R2R-style benchmark builds on navigation graphs instead.
#pragma once

#include <optional>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {

struct PointEpisode {
  Vec3f start = Vec3f::Zero();
  float start_yaw_rad = 0;
  Vec3f goal = Vec3f::Zero();
  float geodesic_m = 0;
  std::vector<Vec3f> shortest_path;  // navmesh straight path, start and goal included
};

// Start and goal on the largest island with min_m <= geodesic <= max_m; nullopt when no pair
// is found in `max_tries` draws.
std::optional<PointEpisode> SamplePointEpisode(const NavMesh& navmesh, Rng& rng, float min_m,
                                               float max_m, int max_tries = 500);

}  // namespace safevln
