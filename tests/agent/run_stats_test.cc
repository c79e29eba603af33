// The episode runner's aggregation of agent stats and the safety table (eval module).
#include <gtest/gtest.h>

#include "agent_fixtures.h"
#include "safevln/agent/etpnav_agent.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/waypoint_collision.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

// Stops at once and reports stats derived from the episode id.
class StatAgent : public NavigationAgent {
 public:
  void Reset(Simulator&, const EpisodeContext& c) override { id_ = c.episode->episode_id; }
  Action Act(Simulator&) override { return Action::kStop; }
  nlohmann::json EpisodeStats() const override {
    nlohmann::json j = {{"value", id_}, {"flag", true}, {"label", "x"}, {"success", 7.0}};
    if (id_ % 2 == 0) j["only_even"] = 10 * id_;
    return j;
  }

 private:
  int id_ = 0;
};

TEST(RunStats, AggregateHoldsTheMeanOfEveryNumericAgentStat) {
  const std::string dir = ::testing::TempDir() + "/run_stats_test";
  MakeDirs(dir);
  const Mesh room = agent_test::Room(-2, -2, 2, 2);
  SavePly(room, dir + "/room.ply");
  const NavMesh nav = NavMesh::Build(room);
  EpisodeFile file;
  for (int id = 0; id < 4; ++id) {
    Episode e = agent_test::PointGoalEpisode(*nav.Snap(Vec3f(0, 0, 1)), 0.0f,
                                             *nav.Snap(Vec3f(0, 0, -1)), id);
    e.scene_id = "room.ply";
    file.episodes.push_back(e);
  }
  RunConfig cfg;
  cfg.progress = false;
  const RunResult run = RunEpisodes(
      file, nullptr, {dir}, [] { return std::make_unique<StatAgent>(); }, cfg);
  ASSERT_EQ(run.episodes.size(), 4u);
  EXPECT_DOUBLE_EQ(run.agent_means.at("value"), 1.5);
  EXPECT_DOUBLE_EQ(run.agent_means.at("only_even"), 10.0);  // (0 + 20) / 2 episodes
  EXPECT_EQ(run.agent_means.count("flag"), 0u);
  EXPECT_EQ(run.agent_means.count("label"), 0u);
  EXPECT_DOUBLE_EQ(run.mean.success, 1.0);  // stopped 2 m from the goal

  WriteRunOutputs(dir + "/out", "stat", run, {});
  const nlohmann::json m = ReadJsonFile(dir + "/out/metrics.json");
  EXPECT_DOUBLE_EQ(m["aggregate"]["value"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(m["aggregate"]["success"].get<double>(), 1.0);  // the metric is kept
  EXPECT_DOUBLE_EQ(m["aggregate"]["agent_success"].get<double>(), 7.0);
  const nlohmann::json results = ReadJsonFile(dir + "/out/results.json");
  EXPECT_EQ(results["2"]["only_even"].get<int>(), 20);
  const std::string table = ReadFileBytes(dir + "/out/table.md");
  EXPECT_NE(table.find("| run | SR (%) | W-C (%) | N-C (%) | coll./m | clean SR (%) | stuck (%) "
                       "| D-C SR (%)"),
            std::string::npos);
}

TEST(SafetyTable, DynamicRunsReportTheirSrAsDcSr) {
  EpisodeMetrics m;
  m.success = 0.5;
  m.collision_rate = 0.1;
  m.collisions_per_m = 0.375;
  m.clean_success = 0.25;
  m.stuck = 0.125;
  const std::string t = SafetyTable({{"static",
                                      m,
                                      {{"waypoint_collision", 0.2},
                                       {"occupied_proportion", 0.3},
                                       {"reselections", 1.25},
                                       {"decision_ms_median", 4.0}}},
                                     {"dynamic", m, {{"dynamic_probability", 0.1}}}});
  EXPECT_NE(t.find("| static | 50.0 | 20.0 | 10.0 | 0.38 | 25.0 | 12.5 | - | 30.0 | 1.25 | 4.0 |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| dynamic | - | - | 10.0 | 0.38 | 25.0 | 12.5 | 50.0 | - | - | - |"),
            std::string::npos)
      << t;
}

// The agent's per-step W-C uses the definition of eval/waypoint_collision.h (the agent module
// cannot depend on eval, which depends on it).
TEST(RunStats, AgentWaypointCollisionMatchesTheEvalClassifier) {
  Mesh room = agent_test::Room(-3, -3, 3, 3);
  agent_test::AddSolid(&room, Aabb::Of(-0.5f, 0, -1.5f, 0.5f, 0.6f, -0.8f), "table");
  Simulator sim(room, NavMesh::Build(room));
  const Vec3f start = *sim.navmesh().Snap(Vec3f(0, 0, 1));
  const Episode e = agent_test::PointGoalEpisode(start, 0.0f, *sim.navmesh().Snap(Vec3f(2, 0, -2)));
  auto agent = MakeEtpNavAgent(EtpNavConfig());
  agent_test::RunEpisode(sim, *agent, e, 1);
  ASSERT_FALSE(agent->decisions().empty());
  for (const DecisionRecord& d : agent->decisions()) {
    if (d.candidates.empty()) continue;
    const WaypointCollisionStep c = ClassifyWaypoints(sim.navmesh(), d.position, d.candidates);
    EXPECT_DOUBLE_EQ(d.waypoint_collision, c.waypoint_collision_rate);
  }
}

}  // namespace
}  // namespace safevln
