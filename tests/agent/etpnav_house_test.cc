#include <gtest/gtest.h>

#include "agent_fixtures.h"
#include "safevln/agent/etpnav_agent.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/point_episode.h"

namespace safevln {
namespace {

using agent_test::EpisodeRun;
using agent_test::PointGoalEpisode;
using agent_test::RunEpisode;

// Point-goal episodes in generated houses with the teacher and geometric waypoints.
class HouseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Rng rng(11);
    house_ = new Mesh(GenerateHouse(HouseConfig(), rng));
    sim_ = new Simulator(*house_, NavMesh::Build(*house_));
    for (int k = 0; k < 5; ++k) {
      const auto p = SamplePointEpisode(sim_->navmesh(), rng, 4, 10);
      ASSERT_TRUE(p);
      Episode e = PointGoalEpisode(p->start, p->start_yaw_rad, p->goal, k);
      e.reference_path = p->shortest_path;
      episodes_.push_back(e);
    }
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete house_;
  }
  static Mesh* house_;
  static Simulator* sim_;
  static std::vector<Episode> episodes_;
};
Mesh* HouseTest::house_ = nullptr;
Simulator* HouseTest::sim_ = nullptr;
std::vector<Episode> HouseTest::episodes_;

TEST_F(HouseTest, TeacherWithGeometricWaypointsReachesMostGoals) {
  EtpNavConfig c;
  c.safe_vln = SafeVlnMode::kFull;
  auto agent = MakeEtpNavAgent(c);
  int success = 0;
  for (const Episode& e : episodes_) {
    const EpisodeRun r = RunEpisode(*sim_, *agent, e, 5);
    const float ne = sim_->navmesh().GeodesicDistance(r.positions.back(), e.goals[0].position);
    success += r.stopped && ne < 3.0f;
    EXPECT_LE(r.stats["planning_steps"].get<int>(), 15);
    EXPECT_GE(r.stats["occupied_proportion"].get<double>(), 0.0);
    EXPECT_LE(r.stats["occupied_proportion"].get<double>(), 1.0);
    EXPECT_GE(r.stats["waypoint_collision"].get<double>(), 0.0);
    EXPECT_GT(r.stats["decision_ms_median"].get<double>(), 0.0);
    std::printf("episode %d: %d steps, NE %.2f, %s\n", e.episode_id, r.steps, ne,
                r.stats.dump().c_str());
  }
  EXPECT_GE(success, 4);
}

TEST_F(HouseTest, SameSeedGivesIdenticalTraces) {
  EtpNavConfig c;
  c.safe_vln = SafeVlnMode::kFull;
  c.controller.tryout = TryoutMode::kOn;  // draws random sides
  c.dynamic.enabled = true;
  c.dynamic.probability = 0.5;
  const Episode& e = episodes_[0];
  auto strip = [](nlohmann::json j) {
    j.erase("decision_ms_median");
    j.erase("sensor_ms_median");
    j.erase("decision_ms_total");
    return j;
  };
  // Each agent's Reset removes its own obstacles; the helper clears them after every run.
  auto run = [&](EtpNavAgent& agent) {
    EpisodeRun r = RunEpisode(*sim_, agent, e, 42);
    agent.Reset(*sim_, {&e, 0});
    return r;
  };
  auto a = MakeEtpNavAgent(c);
  const EpisodeRun r1 = run(*a);
  auto b = MakeEtpNavAgent(c);
  const EpisodeRun r2 = run(*b);
  EXPECT_EQ(r1.positions, r2.positions);
  EXPECT_EQ(strip(r1.stats), strip(r2.stats));
  // Re-using an agent across episodes gives the same trace too (Reset clears everything).
  const EpisodeRun r3 = run(*a);
  EXPECT_EQ(r1.positions, r3.positions);
  EXPECT_GT(r1.stats["planning_steps"].get<int>(), 0);
}

}  // namespace
}  // namespace safevln
