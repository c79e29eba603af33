#include "safevln/data/point_goal_episodes.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

constexpr const char* kIfc = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";

TEST(PointGoalEpisodes, RealIfcHouseGivesReachableEpisodesWithOracleGroundTruth) {
  if (!FileExists(kIfc)) GTEST_SKIP() << "assimp-testmodels not installed";
  PointGoalConfig cfg;
  cfg.count = 6;
  cfg.min_geodesic_m = 3;
  cfg.max_geodesic_m = 15;
  const PointGoalSet set = GeneratePointGoalEpisodes(kIfc, "AC14-FZK-Haus.ifc", cfg);
  ASSERT_EQ(set.episodes.episodes.size(), 6u);
  const NavMesh nav = NavMesh::Build(LoadMesh(kIfc));
  for (const Episode& e : set.episodes.episodes) {
    const float geo = nav.GeodesicDistance(e.start_position, e.goals[0].position);
    EXPECT_NEAR(geo, e.geodesic_distance, 1e-3 * geo);
    EXPECT_GE(geo, 3.0f);
    EXPECT_LE(geo, 15.0f);
    const GtEntry& gt = set.gt.at(e.episode_id);
    EXPECT_EQ(gt.actions.back(), 0);
    EXPECT_EQ(static_cast<int>(gt.locations.size()), gt.forward_steps + 1);
    // The follower ends within its 0.5 m goal radius (+ one step of slack).
    EXPECT_LT(nav.GeodesicDistance(gt.locations.back(), e.goals[0].position), 0.75f);
  }
  // Round trip through the R2R-CE writer and reader.
  const std::string path = ::testing::TempDir() + "/ifc_episodes.json.gz";
  WriteEpisodes(path, set.episodes);
  EXPECT_EQ(ReadEpisodes(path).episodes, set.episodes.episodes);
}

TEST(PointGoalEpisodes, SceneWithoutFloorIsAnInputErrorNamingTheFile) {
  const std::string path = ::testing::TempDir() + "/wall_only.obj";
  WriteFileAtomic(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  try {
    GeneratePointGoalEpisodes(path, "wall_only.obj", {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace
}  // namespace safevln
