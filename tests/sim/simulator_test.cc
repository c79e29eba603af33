#include "safevln/sim/simulator.h"

#include <gtest/gtest.h>

#include <cstring>

#include "safevln/core/error.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/greedy_follower.h"
#include "safevln/sim/point_episode.h"

namespace safevln {
namespace {

// A 6 x 4 m room: floor y = 0 spanning x in [0, 6], z in [0, 4], walls 2.5 m high.
Mesh BoxRoom() {
  Mesh m;
  const uint32_t mat = m.AddMaterial("grey", Vec3f(0.6f, 0.6f, 0.6f));
  const TriangleLabel floor{0, m.ClassId("floor"), 0}, wall{1, m.ClassId("wall"), -1};
  m.AddBox(Aabb::Of(-0.2f, -0.1f, -0.2f, 6.2f, 0.0f, 4.2f), mat, floor);
  m.AddBox(Aabb::Of(-0.2f, 0, -0.2f, 0, 2.5f, 4.2f), mat, wall);
  m.AddBox(Aabb::Of(6, 0, -0.2f, 6.2f, 2.5f, 4.2f), mat, wall);
  m.AddBox(Aabb::Of(0, 0, -0.2f, 6, 2.5f, 0), mat, wall);
  m.AddBox(Aabb::Of(0, 0, 4, 6, 2.5f, 4.2f), mat, wall);
  return m;
}

Simulator MakeSim(const Mesh& mesh, SimConfig cfg = SimConfig()) {
  return Simulator(mesh, NavMesh::Build(mesh), cfg);
}

TEST(Simulator, ForwardInOpenSpaceMovesExactlyOneStepWithoutCollision) {
  const Mesh room = BoxRoom();
  Simulator sim = MakeSim(room);
  const Vec3f start = *sim.navmesh().Snap(Vec3f(3, 0, 2));
  sim.Reset(start, QuatFromYaw(0));
  const StepResult r = sim.Step(Action::kMoveForward);
  EXPECT_FALSE(r.collided);
  // yaw 0 faces -z.
  EXPECT_NEAR(r.state.position.z(), start.z() - 0.25f, 1e-4);
  EXPECT_NEAR(r.state.position.x(), start.x(), 1e-4);
}

TEST(Simulator, WalkingIntoAWallCollidesAndSlides) {
  const Mesh room = BoxRoom();
  Simulator sim = MakeSim(room);
  // Facing -z at 45 deg toward the wall z = 0 from close by: the step slides along it.
  const Vec3f start = *sim.navmesh().Snap(Vec3f(3, 0, 0.2f));
  sim.Reset(start, QuatFromYaw(static_cast<float>(DegToRad(45))));
  int collisions = 0;
  for (int i = 0; i < 8; ++i) collisions += sim.Step(Action::kMoveForward).collided;
  EXPECT_GE(collisions, 6);
  // Sliding keeps the agent moving along the wall (toward -x) while z stays at the wall.
  EXPECT_LT(sim.state().position.x(), start.x() - 0.5f);
  EXPECT_GT(sim.state().position.z(), 0.05f);
}

TEST(Simulator, NoSlidingStopsAtTheWall) {
  const Mesh room = BoxRoom();
  SimConfig cfg;
  cfg.allow_sliding = false;
  Simulator sim = MakeSim(room, cfg);
  const Vec3f start = *sim.navmesh().Snap(Vec3f(3, 0, 0.3f));
  sim.Reset(start, QuatFromYaw(static_cast<float>(DegToRad(45))));
  for (int i = 0; i < 6; ++i) sim.Step(Action::kMoveForward);
  const Vec3f stuck = sim.state().position;
  EXPECT_TRUE(sim.Step(Action::kMoveForward).collided);
  EXPECT_LT((sim.state().position - stuck).norm(), 1e-3f);
}

TEST(Simulator, TurnsRotateByFifteenDegreesAndNeverCollide) {
  const Mesh room = BoxRoom();
  Simulator sim = MakeSim(room);
  sim.Reset(*sim.navmesh().Snap(Vec3f(3, 0, 2)), QuatFromYaw(0));
  for (int i = 1; i <= 24; ++i) {
    const StepResult r = sim.Step(Action::kTurnLeft);
    EXPECT_FALSE(r.collided);
    EXPECT_NEAR(WrapAngle(r.state.Yaw() - DegToRad(15.0 * i)), 0.0, 1e-4);
  }
  sim.Step(Action::kTurnRight);
  EXPECT_NEAR(WrapAngle(sim.state().Yaw() - DegToRad(-15.0)), 0.0, 1e-4);
}

TEST(Simulator, EpisodeEndsAtStopOrActionLimit) {
  const Mesh room = BoxRoom();
  SimConfig cfg;
  cfg.max_actions = 7;
  Simulator sim = MakeSim(room, cfg);
  sim.Reset(*sim.navmesh().Snap(Vec3f(3, 0, 2)), QuatFromYaw(0));
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(sim.Step(Action::kTurnLeft).episode_over);
  EXPECT_TRUE(sim.Step(Action::kTurnLeft).episode_over);
  const Vec3f p = sim.state().position;
  sim.Step(Action::kMoveForward);  // ignored
  EXPECT_EQ(sim.state().position, p);
  EXPECT_EQ(sim.num_actions(), 7);
  sim.Reset(p, QuatFromYaw(0));
  EXPECT_TRUE(sim.Step(Action::kStop).episode_over);
}

TEST(Simulator, NonFiniteStartIsAnInputError) {
  const Mesh room = BoxRoom();
  Simulator sim = MakeSim(room);
  EXPECT_THROW(sim.Reset(Vec3f(NAN, 0, 0), QuatFromYaw(0)), InputError);
  EXPECT_THROW(sim.Reset(Vec3f(1, 0, 1), Quatf(0, 0, 0, 0)), InputError);
}

// Every entry point that takes a pose refuses NaN / inf before Embree or Detour sees it, and
// leaves the agent where it was.
TEST(Simulator, NonFinitePoseAtAnyEntryPointIsAnInputError) {
  const Mesh room = BoxRoom();
  Simulator sim = MakeSim(room);
  const Vec3f start = *sim.navmesh().Snap(Vec3f(3, 0, 2));
  sim.Reset(start, QuatFromYaw(0));
  EXPECT_THROW(sim.Reset(Vec3f(1, INFINITY, 1), QuatFromYaw(0)), InputError);
  EXPECT_THROW(sim.Reset(Vec3f(1, 0, 1), QuatFromYaw(NAN)), InputError);
  AgentState bad;
  bad.position = Vec3f(NAN, NAN, NAN);
  EXPECT_THROW(sim.Peek(bad, Action::kMoveForward), InputError);
  EXPECT_THROW(sim.ObserveAt(bad), InputError);
  bad.position = start;
  bad.rotation = Quatf(NAN, 0, 0, 0);
  EXPECT_THROW(sim.ObserveAt(bad), InputError);
  EXPECT_THROW(sim.AddObstacle(NavObstacle::Cylinder(Vec3f(NAN, 0, 2), 0.3f, 1.8f)), InputError);
  EXPECT_THROW(sim.AddObstacle(NavObstacle::Cylinder(Vec3f(2, 0, 2), INFINITY, 1.8f)), InputError);
  EXPECT_EQ(sim.state().position, start);
  EXPECT_EQ(sim.Obstacles().size(), 0u);
  try {
    sim.ObserveAt(AgentState{Vec3f(1, NAN, 2), Quatf::Identity()});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "state.position");
    EXPECT_NE(std::string(e.what()).find("(1, nan, 2)"), std::string::npos) << e.what();
  }
}

// The box room with the agent at (1, 0, 2) facing +x (yaw -90 deg), where a cylinder at
// x = 2.3 stands 1 m ahead (its surface) and the wall at x = 6 is 5 m away.
class ObstacleAhead : public testing::Test {
 protected:
  ObstacleAhead() : room_(BoxRoom()), sim_(MakeSim(room_)) {
    start_ = *sim_.navmesh().Snap(Vec3f(1, 0, 2));
    sim_.Reset(start_, facing_x_);
  }
  static NavObstacle Person() { return NavObstacle::Cylinder(Vec3f(2.3f, 0, 2), 0.3f, 1.8f); }
  float CentreDepth() { return sim_.Observe().depth[0].at(128, 128); }
  // Six forward steps from the current pose; true when any collided.
  bool WalkCollides() {
    bool collided = false;
    for (int i = 0; i < 6; ++i) collided |= sim_.Step(Action::kMoveForward).collided;
    return collided;
  }
  void ResetToStart() { sim_.Reset(start_, facing_x_); }

  const Mesh room_;
  Simulator sim_;
  Vec3f start_;
  const Quatf facing_x_ = QuatFromYaw(static_cast<float>(-kPi / 2));
};

TEST_F(ObstacleAhead, DynamicObstacleBlocksStepsAndAppearsInDepth) {
  const float far_depth = CentreDepth();
  const int id = sim_.AddObstacle(Person());
  ASSERT_EQ(sim_.Obstacles().size(), 1u);
  EXPECT_EQ(sim_.Obstacles()[0].base_center, Vec3f(2.3f, 0, 2));
  EXPECT_EQ(sim_.Obstacles()[0].radius, 0.3f);
  const float near_depth = CentreDepth();
  EXPECT_NEAR(far_depth * 10, 5.0f, 0.02f);
  EXPECT_NEAR(near_depth * 10, 1.0f, 0.02f);
  EXPECT_TRUE(WalkCollides());
  EXPECT_LT(sim_.state().position.x(), 2.3f - 0.3f);
  EXPECT_TRUE(sim_.RemoveObstacle(id));
  EXPECT_FALSE(sim_.RemoveObstacle(id));
  EXPECT_TRUE(sim_.Obstacles().empty());
  ResetToStart();
  EXPECT_NEAR(CentreDepth(), far_depth, 1e-6f);
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(sim_.Step(Action::kMoveForward).collided);
}

TEST_F(ObstacleAhead, InvisibleObstacleBlocksStepsButNotDepth) {
  const float far_depth = CentreDepth();
  const int id = sim_.AddObstacle(Person(), false);
  EXPECT_EQ(sim_.Obstacles().size(), 1u);
  EXPECT_EQ(sim_.ray_scene().NumObstacles(), 0);
  EXPECT_EQ(CentreDepth(), far_depth);  // the wall 5 m away
  EXPECT_TRUE(WalkCollides());
  EXPECT_LT(sim_.state().position.x(), 2.3f - 0.3f);
  EXPECT_TRUE(sim_.RemoveObstacle(id));
  EXPECT_FALSE(sim_.RemoveObstacle(id));
  ResetToStart();
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(sim_.Step(Action::kMoveForward).collided);
}

TEST(Simulator, SameActionsGiveBitIdenticalPosesAndImages) {
  Rng house_rng(5);
  const Mesh house = GenerateHouse(HouseConfig(), house_rng);
  SimConfig cfg;
  cfg.panorama.modalities = kModalityDepth | kModalityRgb;
  cfg.panorama.depth_resolution = 64;
  cfg.panorama.rgb_resolution = 64;
  auto run = [&](std::vector<AgentState>& poses, std::vector<Panorama>& panos) {
    Simulator sim = MakeSim(house, cfg);
    Rng rng(11);
    const auto ep = SamplePointEpisode(sim.navmesh(), rng, 3, 30);
    ASSERT_TRUE(ep);
    sim.Reset(ep->start, QuatFromYaw(ep->start_yaw_rad));
    Rng actions(3);
    for (int i = 0; i < 60; ++i) {
      sim.Step(static_cast<Action>(1 + actions.UniformInt(3)));
      poses.push_back(sim.state());
      if (i % 20 == 0) panos.push_back(sim.Observe());
    }
  };
  std::vector<AgentState> p1, p2;
  std::vector<Panorama> i1, i2;
  run(p1, i1);
  run(p2, i2);
  ASSERT_EQ(p1.size(), p2.size());
  for (size_t i = 0; i < p1.size(); ++i) {
    EXPECT_EQ(0, std::memcmp(p1[i].position.data(), p2[i].position.data(), sizeof(Vec3f)));
    EXPECT_EQ(0, std::memcmp(p1[i].rotation.coeffs().data(), p2[i].rotation.coeffs().data(),
                             4 * sizeof(float)));
  }
  for (size_t i = 0; i < i1.size(); ++i) {
    for (int v = 0; v < 12; ++v) {
      EXPECT_EQ(i1[i].depth[v].data, i2[i].depth[v].data);
      EXPECT_EQ(i1[i].rgb[v].data, i2[i].rgb[v].data);
    }
  }
}

TEST(GreedyFollower, ReachesTheGoalInGeneratedHouses) {
  int reached = 0, total = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Rng house_rng(seed);
    const Mesh house = GenerateHouse(HouseConfig(), house_rng);
    Simulator sim = MakeSim(house);
    for (int e = 0; e < 3; ++e) {
      Rng rng(DeriveSeed(seed, e));
      const auto ep = SamplePointEpisode(sim.navmesh(), rng, 5, 20);
      ASSERT_TRUE(ep);
      sim.Reset(ep->start, QuatFromYaw(ep->start_yaw_rad));
      const std::vector<Action> actions = RunFollower(sim, ep->goal);
      ++total;
      const float d = sim.navmesh().GeodesicDistance(sim.state().position, ep->goal);
      if (actions.back() == Action::kStop && d < 0.5f) ++reached;
    }
  }
  EXPECT_GE(reached, total - 1) << reached << " of " << total;
}

}  // namespace
}  // namespace safevln
