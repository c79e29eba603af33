// A small real benchmark for runner-level tests: generated houses saved as PLY scenes under
// <dir>/scenes/, each with point-goal episodes (goal radius 3 m, the shortest path as the
// reference), numbered from `first_id`.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/data/episode.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/house_generator.h"
#include "safevln/scene/loader.h"
#include "safevln/sim/point_episode.h"

namespace safevln::testing_support {

// Appends `episodes` episodes in a new house <dir>/<scene_id> (generated from `rng`) to `file`;
// paths between min_m and max_m of geodesic length.
inline void AddHouseWithPointGoals(const std::string& dir, const std::string& scene_id,
                                   int episodes, float min_m, float max_m, Rng& rng,
                                   EpisodeFile* file) {
  MakeDirs(dir + "/scenes");
  const Mesh house = GenerateHouse(HouseConfig(), rng);
  SavePly(house, dir + "/" + scene_id);
  const NavMesh nav = NavMesh::Build(house);
  for (int k = 0; k < episodes; ++k) {
    const auto p = SamplePointEpisode(nav, rng, min_m, max_m);
    ASSERT_TRUE(p);
    Episode e;
    e.episode_id = static_cast<int>(file->episodes.size());
    e.trajectory_id = e.episode_id;
    e.scene_id = scene_id;
    e.start_position = p->start;
    e.start_rotation = QuatFromYaw(p->start_yaw_rad);
    e.goals = {{p->goal, 3.0f}};
    e.reference_path = p->shortest_path;
    e.geodesic_distance = p->geodesic_m;
    file->episodes.push_back(e);
  }
}

}  // namespace safevln::testing_support
