#include "safevln/eval/episode_runner.h"

#include <gtest/gtest.h>

#include "house_episodes.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/vocab.h"
#include "safevln/eval/interactive_env.h"
#include "safevln/scene/house_generator.h"
#include "safevln/scene/loader.h"
#include "safevln/sim/point_episode.h"

namespace safevln {
namespace {

// Two generated houses saved as PLY with 6 point-goal episodes each.
class RunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(::testing::TempDir() + "/runner_test");
    for (int h = 0; h < 2; ++h) {
      Rng rng(100 + h);
      testing_support::AddHouseWithPointGoals(*dir_, "scenes/h" + std::to_string(h) + ".ply", 6, 4,
                                              15, rng, &file_);
    }
  }
  static RunResult Run(const std::string& agent, int threads) {
    RunConfig cfg;
    cfg.num_threads = threads;
    cfg.progress = false;
    cfg.seed = 3;
    return RunEpisodes(
        file_, nullptr, {*dir_}, [agent] { return MakeBaselineAgent(agent); }, cfg);
  }
  static std::string* dir_;
  static EpisodeFile file_;
};
std::string* RunnerTest::dir_ = nullptr;
EpisodeFile RunnerTest::file_;

TEST_F(RunnerTest, OracleSucceedsRandomDoesNot) {
  const RunResult oracle = Run("oracle", 2);
  ASSERT_EQ(oracle.episodes.size(), 12u);
  EXPECT_GE(oracle.mean.success, 0.95);
  EXPECT_LT(oracle.mean.distance_to_goal, 0.6);
  const RunResult random = Run("random", 2);
  EXPECT_LT(random.mean.success, oracle.mean.success - 0.4);
  for (size_t i = 1; i < oracle.episodes.size(); ++i) {
    EXPECT_LT(oracle.episodes[i - 1].episode_id, oracle.episodes[i].episode_id);
  }
}

TEST_F(RunnerTest, ResultsDoNotDependOnThreadCount) {
  const RunResult a = Run("random", 1), b = Run("random", 2);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].trace.positions, b.episodes[i].trace.positions);
    EXPECT_EQ(EpisodeResultJson(a.episodes[i]), EpisodeResultJson(b.episodes[i]));
  }
}

TEST_F(RunnerTest, ForwardAgentTakesItsStepsThenStops) {
  const RunResult r = Run("forward", 2);
  for (const auto& e : r.episodes) {
    EXPECT_EQ(e.trace.collided.size(), 41u);
    EXPECT_TRUE(e.trace.called_stop);
  }
}

TEST_F(RunnerTest, MissingSceneNamesTheFile) {
  EpisodeFile broken = file_;
  broken.episodes[0].scene_id = "scenes/missing.ply";
  RunConfig cfg;
  cfg.progress = false;
  try {
    RunEpisodes(
        broken, nullptr, {*dir_}, [] { return MakeBaselineAgent("oracle"); }, cfg);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("scenes/missing.ply"), std::string::npos);
  }
}

TEST_F(RunnerTest, OutputsAreWrittenAndComplete) {
  const RunResult r = Run("oracle", 2);
  const std::string out = *dir_ + "/out";
  WriteRunOutputs(out, "oracle", r, {{"seed", 3}});
  const nlohmann::json results = ReadJsonFile(out + "/results.json");
  EXPECT_EQ(results.size(), 12u);
  for (const char* key : {"steps_taken", "distance_to_goal", "success", "oracle_success",
                          "path_length", "collisions", "spl", "ndtw", "sdtw"}) {
    EXPECT_TRUE(results["0"].contains(key)) << key;
  }
  const nlohmann::json m = ReadJsonFile(out + "/metrics.json");
  EXPECT_DOUBLE_EQ(m["aggregate"]["success"].get<double>(), r.mean.success);
}

// Puts a person-sized cylinder 1 m from the start (removing its previous one) and stops.
class ObstacleAgent : public NavigationAgent {
 public:
  void Reset(Simulator& sim, const EpisodeContext&) override {
    if (id_ >= 0) sim.RemoveObstacle(id_);
    id_ =
        sim.AddObstacle(NavObstacle::Cylinder(sim.state().position + Vec3f(1, 0, 0), 0.25f, 1.7f));
  }
  Action Act(Simulator&) override { return Action::kStop; }

 private:
  int id_ = -1;
};

TEST_F(RunnerTest, DynamicObstaclesStandingAtTheEndAreRecorded) {
  RunConfig cfg;
  cfg.num_threads = 1;
  cfg.progress = false;
  const RunResult r = RunEpisodes(
      file_, nullptr, {*dir_}, [] { return std::make_unique<ObstacleAgent>(); }, cfg);
  for (const EpisodeResult& e : r.episodes) {
    ASSERT_EQ(e.trace.obstacles.size(), 1u);  // the previous episode's was removed
    const NavObstacle& o = e.trace.obstacles.back();
    EXPECT_EQ(o.base_center, e.trace.positions.front() + Vec3f(1, 0, 0));
    const nlohmann::json j = EpisodeResultJson(e)["dynamic_obstacles"].back();
    EXPECT_FLOAT_EQ(j["radius"].get<float>(), 0.25f);
    EXPECT_FLOAT_EQ(j["base_center"][0].get<float>(), o.base_center.x());
  }
  // Agents without obstacles add no field.
  EXPECT_FALSE(EpisodeResultJson(Run("oracle", 1).episodes[0]).contains("dynamic_obstacles"));
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// An environment over the fixture's episodes, written to `file` in `dir` (with the vocab an
// R2R-CE file must have).
InteractiveEnvConfig FixtureEnv(const EpisodeFile& episodes, const std::string& dir,
                                const std::string& file) {
  EpisodeFile f = episodes;
  f.vocab = BuildVocab({"walk to the goal"});
  WriteEpisodes(dir + "/" + file, f);
  InteractiveEnvConfig config;
  config.source.episodes = dir + "/" + file;
  config.source.scenes_dir = dir;
  return config;
}

// The step-by-step environment driven with the oracle's actions gives the runner's episodes:
// the same results and trajectories, field for field.
TEST_F(RunnerTest, InteractiveEnvWithOracleActionsEqualsTheRunner) {
  InteractiveEnv env(FixtureEnv(file_, *dir_, "episodes.json.gz"));
  ASSERT_EQ(env.episodes().size(), file_.episodes.size());
  for (size_t i = 0; i < env.episodes().size(); ++i) {
    env.Reset();
    while (!env.episode_over()) env.Step(env.OracleAction());
  }
  const RunResult runner = Run("oracle", 1);
  ASSERT_EQ(env.finished().size(), runner.episodes.size());
  for (const EpisodeResult& r : runner.episodes) {
    const EpisodeResult& e = env.finished().at(r.episode_id);
    EXPECT_EQ(EpisodeResultJson(e), EpisodeResultJson(r)) << r.episode_id;
    EXPECT_EQ(TrajectoryJson(e), TrajectoryJson(r)) << r.episode_id;
  }
}

TEST_F(RunnerTest, InteractiveEnvRefusesStepsOutOfOrder) {
  InteractiveEnv env(FixtureEnv(file_, *dir_, "episodes_order.json.gz"));
  EXPECT_THROW(env.Step(Action::kMoveForward), ConfigError);
  EXPECT_THROW(env.ResetTo(12345), InputError);
  env.ResetTo(file_.episodes[3].episode_id);
  const WaypointStepResult w = env.StepWaypoint(0.0f, 0.6f);  // straight on: two steps
  EXPECT_EQ(w.actions, std::vector<Action>(2, Action::kMoveForward));
  env.Step(Action::kStop);
  EXPECT_TRUE(env.episode_over());
  EXPECT_THROW(env.Step(Action::kMoveForward), ConfigError);
  EXPECT_EQ(env.finished().size(), 1u);
}

}  // namespace
}  // namespace safevln
