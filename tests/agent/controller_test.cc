#include "safevln/agent/controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "agent_fixtures.h"
#include "safevln/agent/jps_navigator.h"

namespace safevln {
namespace {

using agent_test::AddSolid;
using agent_test::Room;

std::vector<Action> Drive(Simulator& sim, PathController& c, Rng& rng, int limit = 200) {
  std::vector<Action> out;
  while (static_cast<int>(out.size()) < limit) {
    const std::optional<Action> a = c.Next(sim.state(), rng);
    if (!a) break;
    out.push_back(*a);
    sim.Step(*a);
  }
  return out;
}

int Count(const std::vector<Action>& v, Action a) {
  return static_cast<int>(std::count(v.begin(), v.end(), a));
}

TEST(PathController, ReachesAGhostInAnOpenRoomWithTheExpectedPrimitives) {
  const Mesh room = Room(-5, -5, 5, 5);
  Simulator sim(room, NavMesh::Build(room));
  const Vec3f start = *sim.navmesh().Snap(Vec3f(0, 0, 3));
  sim.Reset(start, QuatFromYaw(0));
  // 50 deg left, 2.1 m away: 3 left turns (45 deg) and floor(2.1 / 0.25) = 8 forward steps.
  const float rel = static_cast<float>(DegToRad(50));
  const Vec3f ghost = start + 2.1f * ForwardFromYaw(rel);
  PathController c;
  c.Start({ghost});
  Rng rng(1);
  const std::vector<Action> a = Drive(sim, c, rng);
  std::vector<Action> expected(3, Action::kTurnLeft);
  expected.insert(expected.end(), 8, Action::kMoveForward);
  EXPECT_EQ(a, expected);
  EXPECT_FALSE(c.active());
  // The agent stands 2.0 m along the rounded heading: the 0.1 m remainder is dropped.
  const Vec3f end = start + 2.0f * ForwardFromYaw(static_cast<float>(DegToRad(45)));
  EXPECT_NEAR(sim.state().position.x(), end.x(), 1e-3);
  EXPECT_NEAR(sim.state().position.z(), end.z(), 1e-3);
}

TEST(PathController, FollowsLegsThroughNodesAndTurnsRight) {
  const Mesh room = Room(-5, -5, 5, 5);
  Simulator sim(room, NavMesh::Build(room));
  const Vec3f start = *sim.navmesh().Snap(Vec3f(0, 0, 3));
  sim.Reset(start, QuatFromYaw(0));
  // Leg 1: 1.5 m straight ahead (6 forwards). Leg 2: 90 deg right, 1.0 m (6 turns, 4 fwd).
  const Vec3f node = start + Vec3f(0, 0, -1.5f);
  const Vec3f ghost = node + Vec3f(1.0f, 0, 0);
  PathController c;
  c.Start({node, ghost});
  Rng rng(1);
  const std::vector<Action> a = Drive(sim, c, rng);
  std::vector<Action> expected(6, Action::kMoveForward);
  expected.insert(expected.end(), 6, Action::kTurnRight);
  expected.insert(expected.end(), 4, Action::kMoveForward);
  EXPECT_EQ(a, expected);
  EXPECT_NEAR((sim.state().position - ghost).norm(), 0.0f, 1e-3);
  ASSERT_TRUE(c.last_feedback());
  EXPECT_FALSE(c.last_feedback()->collided);
}

// A thin pillar on the straight line to the target, in a room without sliding.
class TryoutTest : public ::testing::Test {
 protected:
  TryoutTest() : room_(Room(-3, -3, 3, 3)) {
    AddSolid(&room_, Aabb::Of(-0.05f, 0, -0.05f, 0.05f, 2.5f, 0.05f), "pillar");
    SimConfig cfg;
    cfg.allow_sliding = false;
    sim_ = std::make_unique<Simulator>(room_, NavMesh::Build(room_), cfg);
    start_ = *sim_->navmesh().Snap(Vec3f(0, 0, 2));
    target_ = start_ + Vec3f(0, 0, -4);
  }
  std::vector<Action> Run(TryoutMode mode, uint64_t seed, int* tryouts) {
    sim_->Reset(start_, QuatFromYaw(0));
    ControllerConfig cfg;
    cfg.tryout = mode;
    PathController c(cfg, mode == TryoutMode::kOn);
    c.Start({target_});
    Rng rng(seed);
    std::vector<Action> a = Drive(*sim_, c, rng);
    *tryouts = c.tryouts();
    return a;
  }
  Mesh room_;
  std::unique_ptr<Simulator> sim_;
  Vec3f start_, target_;
};

TEST_F(TryoutTest, WithoutTryoutTheAgentStaysBehindThePillar) {
  int tryouts = 0;
  const std::vector<Action> a = Run(TryoutMode::kOff, 1, &tryouts);
  EXPECT_EQ(a, std::vector<Action>(16, Action::kMoveForward));
  EXPECT_EQ(tryouts, 0);
  EXPECT_GT(sim_->state().position.z(), 0.1f);  // stopped at the pillar (z = 0.05 + radius)
}

TEST_F(TryoutTest, TryoutSidestepsAndContinuesPastThePillar) {
  bool saw_left = false, saw_right = false;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    int tryouts = 0;
    const std::vector<Action> a = Run(TryoutMode::kOn, seed, &tryouts);
    EXPECT_EQ(tryouts, 1);
    // 7 free steps, the colliding 8th, 6 turns to the side, one probe, 6 turns back, the
    // remaining 8 steps.
    ASSERT_EQ(a.size(), 29u);
    EXPECT_EQ(Count(a, Action::kMoveForward), 17);
    const Action side = a[8];
    EXPECT_EQ(std::vector<Action>(a.begin() + 8, a.begin() + 14), std::vector<Action>(6, side));
    EXPECT_EQ(a[14], Action::kMoveForward);
    const Action back = side == Action::kTurnLeft ? Action::kTurnRight : Action::kTurnLeft;
    EXPECT_EQ(std::vector<Action>(a.begin() + 15, a.begin() + 21), std::vector<Action>(6, back));
    (side == Action::kTurnLeft ? saw_left : saw_right) = true;
    const Vec3f p = sim_->state().position;
    EXPECT_LT(p.z(), -1.5f);  // got around
    EXPECT_NEAR(std::fabs(p.x()), 0.25f, 1e-2);
    EXPECT_NEAR(sim_->state().Yaw(), 0.0f, 1e-4);
  }
  EXPECT_TRUE(saw_left && saw_right);  // the side is random
}

// Local-planner mode with the real JPS planner on the egocentric depth grid: it steers around
// the pillar that stops the straight controller, in replanned pieces of at most 2 steps.
TEST_F(TryoutTest, JpsLocalPlannerGoesAroundThePillarWithoutCollisions) {
  sim_->Reset(start_, QuatFromYaw(0));
  PanoramaConfig rig = sim_->config().panorama;
  rig.modalities = kModalityDepth;
  JpsLocalPlanner jps(rig);
  Panorama pano;
  int plans = 0;
  PathController c({}, false);
  c.SetLocalPlanner([&](const AgentState& now, const Vec3f& target) {
    ++plans;
    RenderPanorama(sim_->ray_scene(), now.position, now.Yaw(), rig, &pano);
    return jps.AimPoint(pano.depth, WorldToEgocentric(now.position, now.Yaw(), target), 0.5f);
  });
  c.Start({target_});
  Rng rng(1);
  int collisions = 0;
  std::vector<Action> a;
  while (a.size() < 200) {
    const std::optional<Action> next = c.Next(sim_->state(), rng);
    if (!next) break;
    a.push_back(*next);
    collisions += sim_->Step(*next).collided;
  }
  EXPECT_FALSE(c.active());
  EXPECT_LT(PlanarDistance(sim_->state().position, target_), 0.25f);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(c.tryouts(), 0);
  // 4 m in pieces of <= 2 forward steps: at least 8 plans.
  EXPECT_GE(plans, 8);
  EXPECT_GE(Count(a, Action::kTurnLeft) + Count(a, Action::kTurnRight), 2);  // a detour
}

// A local planner given to one Start() walks that path only; the next Start() returns to
// the mode SetLocalPlanner chose (the re-selection detour relies on this).
TEST_F(TryoutTest, ALocalPlannerForOnePathOnly) {
  int one_path_plans = 0, default_plans = 0;
  // Aims 0.5 m ahead and 0.5 m left: a piece turns left (3 x 15 deg) and steps forward.
  const LocalAimFn left = [&](const AgentState&, const Vec3f&) -> std::optional<Vec2f> {
    ++one_path_plans;
    return Vec2f(-0.5f, 0.5f);
  };
  LocalPlannerConfig local;
  local.goal_radius_m = 0.3f;
  local.max_actions_per_leg = 8;
  const Vec3f ahead = start_ + Vec3f(0, 0, -1.0f);
  Rng rng(1);
  auto walk = [&](PathController& c, bool override) {
    sim_->Reset(start_, QuatFromYaw(0));
    override ? c.Start({ahead}, left, local) : c.Start({ahead});
    return Drive(*sim_, c, rng, 20);
  };
  const std::vector<Action> turn_then_step = {Action::kTurnLeft, Action::kTurnLeft,
                                              Action::kTurnLeft, Action::kMoveForward};
  const std::vector<Action> straight(4, Action::kMoveForward);  // 1 m ahead, no planner

  PathController plain({}, false);
  std::vector<Action> a = walk(plain, true);
  ASSERT_GE(a.size(), 4u);
  EXPECT_EQ(std::vector<Action>(a.begin(), a.begin() + 4), turn_then_step);
  EXPECT_GE(one_path_plans, 1);
  one_path_plans = 0;
  EXPECT_EQ(walk(plain, false), straight);
  EXPECT_EQ(one_path_plans, 0);

  // With a default local planner (straight ahead), the override is used for its path only.
  PathController jps({}, false);
  jps.SetLocalPlanner([&](const AgentState& now, const Vec3f& target) -> std::optional<Vec2f> {
    ++default_plans;
    return WorldToEgocentric(now.position, now.Yaw(), target);
  });
  a = walk(jps, true);
  EXPECT_EQ(std::vector<Action>(a.begin(), a.begin() + 4), turn_then_step);
  EXPECT_EQ(default_plans, 0);
  one_path_plans = 0;
  a = walk(jps, false);
  EXPECT_GE(default_plans, 1);
  EXPECT_EQ(one_path_plans, 0);
  EXPECT_EQ(a, straight);
}

// A wide wall across the way, with sliding on (the reference's default simulator).
class SlidingWallTest : public ::testing::Test {
 protected:
  SlidingWallTest() : room_(Room(-4, -4, 4, 4)) {
    AddSolid(&room_, Aabb::Of(-2, 0, 0.3f, 2, 2.5f, 0.5f), "wall");
    sim_ = std::make_unique<Simulator>(room_, NavMesh::Build(room_));
    start_ = *sim_->navmesh().Snap(Vec3f(0, 0, 2));
  }
  // Walks toward `target` from the start facing it; returns how many feedbacks were trapped.
  int Walk(TryoutMode mode, const Vec3f& target, PathController* c) {
    sim_->Reset(start_, QuatFromYaw(static_cast<float>(YawTowards(start_, target))));
    ControllerConfig cfg;
    cfg.tryout = mode;
    *c = PathController(cfg, TryoutEnabled(mode, sim_->config().allow_sliding));
    c->Start({target});
    Rng rng(3);
    int trapped = 0;
    for (int i = 0; i < 200; ++i) {
      const std::optional<Action> a = c->Next(sim_->state(), rng);
      trapped += c->last_feedback() && c->last_feedback()->trapped;
      if (!a) break;
      sim_->Step(*a);
    }
    return trapped;
  }
  Mesh room_;
  std::unique_ptr<Simulator> sim_;
  Vec3f start_;
};

TEST_F(SlidingWallTest, MotionTryoutIgnoresASlideButCollisionTryoutDoesNot) {
  ASSERT_TRUE(sim_->config().allow_sliding);
  // 45 deg into the wall: each blocked step slides ~0.18 m along it, a collision by the
  // reference rule but more than half a step of motion.
  const Vec3f target = start_ + Vec3f(-3.0f, 0, -3.0f);
  PathController c;
  Walk(TryoutMode::kMotion, target, &c);
  EXPECT_EQ(c.tryouts(), 0);
  Walk(TryoutMode::kOn, target, &c);
  EXPECT_EQ(c.tryouts(), 1);
  Walk(TryoutMode::kAuto, target, &c);  // the reference: off with sliding
  EXPECT_EQ(c.tryouts(), 0);
}

TEST_F(SlidingWallTest, MotionTryoutHeadOnIntoTheWallConfirmsTheAgentTrapped) {
  // Straight into the wall: the step does not move, a sideways probe does, and the first
  // step back on the heading does not: trapped, reported once, and the leg carries on.
  const Vec3f target = start_ + Vec3f(0, 0, -3.0f);
  PathController c;
  const int trapped = Walk(TryoutMode::kMotion, target, &c);
  EXPECT_EQ(c.tryouts(), 1);
  EXPECT_EQ(c.trapped(), 1);
  EXPECT_EQ(trapped, 1);
  EXPECT_FALSE(c.active());
  EXPECT_GT(sim_->state().position.z(), 0.3f);  // still on the start side of the wall
  // Past a pillar (the tryout fixture) the same rule finds a way on and nothing is trapped:
  // see TryoutTest; here a free path gives no tryout at all.
  Walk(TryoutMode::kMotion, start_ + Vec3f(0, 0, 1.5f), &c);
  EXPECT_EQ(c.tryouts(), 0);
  EXPECT_EQ(c.trapped(), 0);
}

TEST(TryoutMode, ParsesItsNames) {
  for (TryoutMode m : {TryoutMode::kAuto, TryoutMode::kOn, TryoutMode::kMotion, TryoutMode::kOff}) {
    EXPECT_EQ(ParseTryoutMode(TryoutModeName(m)), m);
  }
  EXPECT_FALSE(ParseTryoutMode("on"));
  EXPECT_TRUE(TryoutEnabled(TryoutMode::kMotion, true));
  EXPECT_FALSE(TryoutEnabled(TryoutMode::kAuto, true));
  EXPECT_TRUE(TryoutEnabled(TryoutMode::kAuto, false));
}

TEST(ForwardCollided, MatchesTheReferenceRule) {
  EXPECT_FALSE(ForwardCollided(Vec3f(0, 0, 0), Vec3f(0, 0, -0.25f), 0.25f));
  EXPECT_TRUE(ForwardCollided(Vec3f(0, 0, 0), Vec3f(0, 0, -0.2f), 0.25f));
  EXPECT_TRUE(ForwardCollided(Vec3f(0, 0, 0), Vec3f(0, 0, 0), 0.25f));
}

}  // namespace
}  // namespace safevln
