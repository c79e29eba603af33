#include "safevln/sim/point_episode.h"

#include <cmath>

namespace safevln {

std::optional<PointEpisode> SamplePointEpisode(const NavMesh& navmesh, Rng& rng, float min_m,
                                               float max_m, int max_tries) {
  for (int i = 0; i < max_tries; ++i) {
    PointEpisode e;
    e.start = navmesh.RandomNavigablePoint(rng, 0);
    e.goal = navmesh.RandomNavigablePoint(rng, 0);
    e.start_yaw_rad = static_cast<float>(rng.Uniform(-kPi, kPi));
    e.geodesic_m = navmesh.GeodesicDistance(e.start, e.goal);
    if (!std::isfinite(e.geodesic_m) || e.geodesic_m < min_m || e.geodesic_m > max_m) continue;
    e.shortest_path = navmesh.StraightPath(e.start, e.goal);
    return e;
  }
  return std::nullopt;
}

}  // namespace safevln
