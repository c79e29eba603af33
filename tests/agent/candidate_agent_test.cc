#include "safevln/agent/candidate_agent.h"

#include <gtest/gtest.h>

#include "agent_fixtures.h"
#include "safevln/agent/candidate_teacher.h"
#include "safevln/agent/learned_candidate_policy.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

using agent_test::AddSolid;
using agent_test::EpisodeRun;
using agent_test::PointGoalEpisode;
using agent_test::Room;
using agent_test::RunEpisode;
using agent_test::ScriptedPredictor;

// A non-privileged stand-in for a learned policy: candidates by straight-line distance to the
// goal (it walks into walls), STOP within 1 m.
class GreedyPolicy : public CandidatePolicy {
 public:
  void Reset(const Simulator&, const Episode& e) override { goal_ = e.goals.front().position; }
  std::vector<float> Score(const DecisionObservation& obs) override {
    std::vector<float> logits = {PlanarDistance(obs.position, goal_) < 1.0f ? 100.0f : -100.0f};
    for (const auto& c : obs.candidates) logits.push_back(-PlanarDistance(c.position, goal_));
    return logits;
  }
  std::string Name() const override { return "greedy"; }

 private:
  Vec3f goal_ = Vec3f::Zero();
};

// A wall segment between the start and the candidate A nearest the goal; B, C lead around it.
class CandidateAgentTest : public ::testing::Test {
 protected:
  CandidateAgentTest() : room_(Room(-4, -4, 4, 4)) {
    AddSolid(&room_, Aabb::Of(-1, 0, 0.3f, 1, 2.5f, 0.5f), "wall");
    sim_ = std::make_unique<Simulator>(room_, NavMesh::Build(room_));
    start_ = At(0, 2);
    a_ = At(0, -1);
    points_ = {a_, At(-2, 0.8f), At(-2, -1.5f), At(0, -2.5f)};
    episode_ = PointGoalEpisode(start_, 0.0f, At(0, -2.5f));
  }
  Vec3f At(float x, float z) const { return *sim_->navmesh().Snap(Vec3f(x, 0, z)); }
  EpisodeRun Run(SafeVlnMode mode, std::unique_ptr<CandidatePolicy> policy,
                 int max_decisions = 20) {
    CandidateAgentConfig c;
    c.safe_vln = mode;
    c.track_occupancy = false;
    c.max_decisions = max_decisions;
    CandidateAgent agent(c, std::move(policy),
                         std::make_unique<ScriptedPredictor>(sim_.get(), points_));
    return RunEpisode(*sim_, agent, episode_, 7);
  }
  Mesh room_;
  std::unique_ptr<Simulator> sim_;
  Vec3f start_, a_;
  std::vector<Vec3f> points_;
  Episode episode_;
};

TEST_F(CandidateAgentTest, ReselectionLeavesTheWallForTheNextBestCandidate) {
  const EpisodeRun with = Run(SafeVlnMode::kReselect, std::make_unique<GreedyPolicy>());
  const EpisodeRun without = Run(SafeVlnMode::kOff, std::make_unique<GreedyPolicy>());
  EXPECT_GE(with.stats["reselections"].get<int>(), 1);
  EXPECT_EQ(without.stats["reselections"].get<int>(), 0);
  EXPECT_GE(without.stats["stalls"].get<int>(), 1);  // detected, but not acted on
  // Without re-selection every decision picks A again and pushes into the wall.
  EXPECT_GT(without.collisions, 2 * with.collisions);
  EXPECT_TRUE(with.stopped);
  EXPECT_LT(PlanarDistance(with.positions.back(), episode_.goals[0].position), 1.5f);
  EXPECT_EQ(with.stats["navigation_collisions"].get<int>(), with.collisions);
}

TEST_F(CandidateAgentTest, TheTeacherWalksAroundTheWallWithoutCollisions) {
  const EpisodeRun r = Run(SafeVlnMode::kOff, std::make_unique<CandidateTeacher>());
  EXPECT_TRUE(r.stopped);
  EXPECT_LT(PlanarDistance(r.positions.back(), episode_.goals[0].position), 1.5f);
  EXPECT_EQ(r.stats["stalls"].get<int>(), 0);
  EXPECT_EQ(r.stats["planner"], "teacher");
}

TEST_F(CandidateAgentTest, StopsAfterMaxDecisions) {
  class NeverStops : public CandidatePolicy {
   public:
    std::vector<float> Score(const DecisionObservation& obs) override {
      std::vector<float> l(obs.candidates.size() + 1, 0.0f);
      l[0] = obs.candidates.empty() ? 1.0f : -1.0f;
      if (!obs.candidates.empty()) l[1 + obs.step % obs.candidates.size()] = 1.0f;
      return l;
    }
    std::string Name() const override { return "never"; }
  };
  const EpisodeRun r = Run(SafeVlnMode::kOff, std::make_unique<NeverStops>(), 3);
  EXPECT_EQ(r.stats["planning_steps"].get<int>(), 3);
  EXPECT_TRUE(r.stopped);
}

TEST_F(CandidateAgentTest, SimulatedLegEndsWhereTheAgentEnds) {
  // Open line: 3 m straight ahead ends 3 m ahead (12 steps of 0.25 m).
  AgentState s;
  s.position = At(3, 2);
  s.rotation = QuatFromYaw(0.0f);
  const AgentState open = SimulateLeg(*sim_, s, At(3, -1));
  EXPECT_NEAR(open.position.z(), -1.0f, 0.02f);
  EXPECT_NEAR(open.position.x(), 3.0f, 0.02f);
  // Behind the wall: the walk ends at the wall (its face at z = 0.5, the agent radius 0.1).
  s.position = start_;
  const AgentState blocked = SimulateLeg(*sim_, s, a_);
  EXPECT_GT(blocked.position.z(), 0.5f);
  EXPECT_LT(blocked.position.z(), 0.75f);
  // The teacher therefore labels a candidate around the wall, not A; and STOP near the goal.
  DecisionObservation obs;
  obs.position = start_;
  for (const Vec3f& p : {a_, At(-2, 0.8f)}) {
    WaypointCandidate c;
    c.position = p;
    obs.candidates.push_back(c);
  }
  sim_->Reset(start_, QuatFromYaw(0.0f));
  EXPECT_EQ(CandidateTeacherLabel(*sim_, episode_.goals[0].position, obs), 2);
  obs.position = At(0, -2);
  EXPECT_EQ(CandidateTeacherLabel(*sim_, episode_.goals[0].position, obs), 0);
}

TEST(CandidateAgentConfig, RejectsBadSettings) {
  CandidateAgentConfig c;
  c.max_decisions = 0;
  EXPECT_THROW(c.Validate(), ConfigError);
  c = CandidateAgentConfig();
  c.safety.max_reselections_per_step = -1;
  EXPECT_THROW(c.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// A panorama whose every depth pixel is 2 m (normalised 0.2), one no-hit column band in view 5.
DecisionObservation FlatDepthObservation(Panorama* pano, PanoramaConfig* rig) {
  rig->num_views = 12;
  pano->depth.assign(12, ImageF(8, 8, 1));
  for (ImageF& v : pano->depth) std::fill(v.data.begin(), v.data.end(), 0.2f);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 2; ++x) pano->depth[5].at(x, y) = 0.0f;
  }
  DecisionObservation obs;
  obs.position = Vec3f(1.0f, 0.0f, 1.0f);
  obs.yaw_rad = 0.0f;
  obs.panorama = pano;
  obs.rig = rig;
  return obs;
}

TEST(GridMemory, PatchesSitWhereTheDepthPutsThem) {
  Panorama pano;
  PanoramaConfig rig;
  const DecisionObservation obs = FlatDepthObservation(&pano, &rig);
  // View 0 looks along -z; HFOV 90 deg, so column centres at x_ndc -0.75 .. 0.75 lie
  // x_ndc * 2 m to the side at 2 m depth.
  const auto left = PatchPosition(obs, 0, 0, 4);
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR((*left)[0], 1.0f - 1.5f, 1e-5f);
  EXPECT_NEAR((*left)[1], 1.0f - 2.0f, 1e-5f);
  const auto right = PatchPosition(obs, 0, 3, 4);
  EXPECT_NEAR((*right)[0], 1.0f + 1.5f, 1e-5f);
  // View 3 looks 90 deg clockwise, along +x; its right is +z.
  const auto v3 = PatchPosition(obs, 3, 3, 4);
  EXPECT_NEAR((*v3)[0], 1.0f + 2.0f, 1e-5f);
  EXPECT_NEAR((*v3)[1], 1.0f + 1.5f, 1e-5f);
  // A column without hits gives no patch.
  EXPECT_FALSE(PatchPosition(obs, 5, 0, 4).has_value());
  EXPECT_TRUE(PatchPosition(obs, 5, 1, 4).has_value());
}

}  // namespace
}  // namespace safevln
