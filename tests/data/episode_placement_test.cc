#include "safevln/data/episode_placement.h"

#include <gtest/gtest.h>

#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/house_generator.h"
#include "safevln/scene/loader.h"
#include "safevln/sim/point_episode.h"
#include "test_paths.h"

namespace safevln {
namespace {

// One generated house saved as PLY (no .navmesh: the check builds it) and 4 sampled episodes.
class Placement : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir("placement");
    Rng rng(7);
    const Mesh house = GenerateHouse(HouseConfig(), rng);
    SavePly(house, dir_ + "/h.ply");
    bounds_ = house.Bounds();
    const NavMesh nav = NavMesh::Build(house);
    for (int k = 0; k < 4; ++k) {
      const auto p = SamplePointEpisode(nav, rng, 3, 12);
      ASSERT_TRUE(p);
      Episode e;
      e.episode_id = 10 + k;
      e.scene_id = "h.ply";
      e.start_position = p->start;
      e.goals = {{p->goal, 3.0f}};
      file_.episodes.push_back(e);
    }
  }
  std::vector<SchemaError> Check() const {
    return CheckEpisodePlacement(file_, {0, 1, 2, 3}, "eps.json", [&](const std::string& id) {
      return SceneFiles{dir_ + "/" + id, dir_ + "/" + id + ".navmesh"};
    });
  }
  std::string dir_;
  Aabb bounds_;
  EpisodeFile file_;
};

TEST_F(Placement, SampledEpisodesPassAndImpossibleOnesAreNamed) {
  EXPECT_TRUE(Check().empty());
  file_.episodes[1].start_position.y() += 2.5f;                    // in mid-air above the floor
  file_.episodes[2].goals[0].position.x() = bounds_.max.x() + 30;  // beyond the outer wall
  // Inside the bounds' margin but 0.8 m beyond the outer wall: nothing navigable that close.
  file_.episodes[3].start_position.z() = bounds_.min.z() - 0.8f;
  const std::vector<SchemaError> e = Check();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].Where(), "episode 11 (index 1): start_position");
  EXPECT_NE(e[0].problem.find("off the navmesh"), std::string::npos) << e[0].problem;
  EXPECT_EQ(e[1].Where(), "episode 12 (index 2): goals[0].position");
  EXPECT_NE(e[1].problem.find("outside the scene"), std::string::npos) << e[1].problem;
  EXPECT_EQ(e[2].Where(), "episode 13 (index 3): start_position");
  EXPECT_NE(e[2].problem.find("off the navmesh"), std::string::npos) << e[2].problem;
  EXPECT_EQ(e[0].file, "eps.json");
}

TEST_F(Placement, OnlyTheChosenEpisodesAndAMissingSceneOnce) {
  file_.episodes[0].start_position.y() += 2.5f;
  EXPECT_TRUE(CheckEpisodePlacement(file_, {1, 2}, "eps.json", [&](const std::string& id) {
                return SceneFiles{dir_ + "/" + id, ""};
              }).empty());
  for (Episode& e : file_.episodes) e.scene_id = "gone.ply";
  const std::vector<SchemaError> e = Check();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].file, dir_ + "/gone.ply");
  EXPECT_EQ(e[0].field, "scene_id");
}

}  // namespace
}  // namespace safevln
