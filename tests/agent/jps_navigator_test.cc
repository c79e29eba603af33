#include "safevln/agent/jps_navigator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/agent/controller.h"
#include "safevln/core/error.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/house_generator.h"
#include "walled_room.h"

namespace safevln {
namespace {

// A 6 x 4 m room (x in [0, 6], z in [0, 4], walls 2.5 m) with a 1 m tall, 1.2 m wide box
// at x [2.6, 3.4], z [1.4, 2.6]: right on the line from (1, 2) to (5, 2).
const Aabb kObstacle = Aabb::Of(2.6f, 0.0f, 1.4f, 3.4f, 1.0f, 2.6f);

Mesh RoomWithBox() {
  Mesh m = test_support::WalledRoom(0.0f, 0.0f, 6.0f, 4.0f);
  m.AddBox(kObstacle, 0, TriangleLabel{});
  return m;
}

struct Fixture {
  Mesh mesh = RoomWithBox();
  Simulator sim{mesh, NavMesh::Build(mesh)};
  Vec3f start, target;
  Fixture() {
    start = *sim.navmesh().Snap(Vec3f(1.0f, 0.0f, 2.0f));
    target = *sim.navmesh().Snap(Vec3f(5.0f, 0.0f, 2.0f));
    // Facing +x (forward = (-sin t, 0, -cos t)), i.e. yaw -90 deg: the box is dead ahead.
    sim.Reset(start, QuatFromYaw(static_cast<float>(-kPi / 2)));
  }
};

bool InsideObstacle(const Vec3f& p) {
  return p.x() > kObstacle.min.x() && p.x() < kObstacle.max.x() && p.z() > kObstacle.min.z() &&
         p.z() < kObstacle.max.z();
}

TEST(NavigateStraight, RunsIntoTheBoxBetweenAgentAndTarget) {
  Fixture f;
  const NavigationResult r = NavigateStraight(f.sim, f.target);
  RecordProperty("collisions", r.collisions);
  EXPECT_EQ(r.action_log.size(), 16u);  // already facing the target: floor(4 / 0.25) steps
  EXPECT_GE(r.collisions, 5);
  EXPECT_FALSE(r.reached);
  // It stopped in front of the box (the navmesh keeps it 0.1 m away).
  EXPECT_LT(f.sim.state().position.x(), kObstacle.min.x());
}

TEST(NavigateTo, JpsGoesAroundTheBoxWithoutCollisions) {
  Fixture f;
  const NavigationResult r = NavigateTo(f.sim, f.target);
  RecordProperty("actions", r.actions);
  RecordProperty("collisions", r.collisions);
  RecordProperty("decisions", r.decisions);
  RecordProperty("jps_us_per_plan", std::to_string(r.planning_time_us / r.decisions));
  EXPECT_TRUE(r.reached) << "final distance " << r.final_distance_m;
  EXPECT_LE(r.collisions, 1);
  EXPECT_LT(r.actions, 60);
  EXPECT_GT(r.decisions, 2);
  EXPECT_EQ(r.failed_plans, 0);
  EXPECT_GT(r.planning_time_us, 0.0);
  EXPECT_EQ(r.positions.size(), r.action_log.size() + 1);
  for (const Vec3f& p : r.positions) EXPECT_FALSE(InsideObstacle(p)) << p.transpose();
  // The detour is real: some position passes beside the box.
  bool beside = false;
  for (const Vec3f& p : r.positions) {
    beside |= p.x() > kObstacle.min.x() && p.x() < kObstacle.max.x();
  }
  EXPECT_TRUE(beside);
}

// Real furniture (low tables, legs, overhangs) in the standard seed-1 house: over targets
// 1..5 m away (geodesic), JPS must reach most and collide far less than rotate-then-forward.
TEST(NavigateTo, HouseTargetsReachedWithFewerCollisionsThanStraight) {
  Rng house_rng(DeriveSeed(1, 0));
  const Mesh house = GenerateHouse(HouseConfig(), house_rng);
  Simulator sim(house, NavMesh::Build(house));
  Rng rng(7);
  int episodes = 0, jps_reached = 0, straight_reached = 0;
  int jps_collisions = 0, straight_collisions = 0;
  while (episodes < 8) {
    const Vec3f a = sim.navmesh().RandomNavigablePoint(rng, 0);
    const Vec3f b = sim.navmesh().RandomNavigablePoint(rng, 0);
    const float g = sim.navmesh().GeodesicDistance(a, b);
    if (!(g > 1.0f && g < 5.0f)) continue;
    ++episodes;
    const Quatf q = QuatFromYaw(static_cast<float>(rng.Uniform(-kPi, kPi)));
    sim.Reset(a, q);
    const NavigationResult s = NavigateStraight(sim, b);
    sim.Reset(a, q);
    const NavigationResult j = NavigateTo(sim, b);
    straight_reached += s.reached;
    straight_collisions += s.collisions;
    jps_reached += j.reached;
    jps_collisions += j.collisions;
  }
  RecordProperty("jps_reached", jps_reached);
  RecordProperty("jps_collisions", jps_collisions);
  RecordProperty("straight_reached", straight_reached);
  RecordProperty("straight_collisions", straight_collisions);
  EXPECT_GE(jps_reached, 6);
  EXPECT_GE(jps_reached, straight_reached);
  EXPECT_LT(2 * jps_collisions, straight_collisions);
}

TEST(NavigateTo, StopsImmediatelyWhenAlreadyAtTheTarget) {
  Fixture f;
  const NavigationResult r = NavigateTo(f.sim, f.start + Vec3f(0.1f, 0.0f, 0.0f));
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(r.actions, 0);
  EXPECT_EQ(r.decisions, 0);
}

TEST(NavigateTo, BudgetBoundsTheActions) {
  Fixture f;
  JpsNavigatorConfig cfg;
  cfg.max_actions = 5;
  const NavigationResult r = NavigateTo(f.sim, f.target, cfg);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.actions, 5);
  cfg.max_actions = 0;
  EXPECT_THROW(cfg.Validate(), ConfigError);
}

TEST(JpsLocalPlanner, TargetInsideTheObstacleIsReplacedByTheNearestFreeCell) {
  Fixture f;
  PanoramaConfig pano_cfg;
  JpsLocalPlanner planner(pano_cfg);
  const AgentState s = f.sim.state();
  const Panorama pano = RenderPanorama(f.sim.ray_scene(), s.position, s.Yaw(), pano_cfg);
  // 0.2 m into the box through its front face (1.6 m ahead; the back face is at 2.4 m).
  const Vec2f inside = WorldToEgocentric(s.position, s.Yaw(), Vec3f(2.8f, 0.0f, 2.0f));
  const auto plan = planner.PlanTo(pano.depth, inside);
  ASSERT_TRUE(plan.has_value());
  EXPECT_TRUE(plan->goal_substituted);
  EXPECT_TRUE(planner.grid().Passable(plan->goal_cell));
  // The nearest free cell is in front of the box face (1.6 m ahead, minus the inflation).
  const Vec2f goal = plan->waypoints.back();
  EXPECT_NEAR(goal.x(), 0.0f, 0.2f);
  EXPECT_GT(goal.y(), 1.2f);
  EXPECT_LT(goal.y(), 1.6f);
}

// An agent pressed against a person-sized cylinder (as after a stall) stands inside its
// inflated cells: with only its own cell free there is no plan, with the 3 x 3 around it free
// the plan goes around the person to the far side.
TEST(JpsLocalPlanner, FreeCellsLetAnAgentTouchingAPersonPlanPastIt) {
  Mesh mesh = test_support::WalledRoom(0.0f, 0.0f, 6.0f, 4.0f);
  const Vec3f person(3.0f, 0.0f, 2.0f);
  mesh.AddCylinder(person, 0.25f, 1.7f, 24, 0, TriangleLabel{});
  Simulator sim(mesh, NavMesh::Build(mesh));
  sim.Reset(*sim.navmesh().Snap(Vec3f(1.0f, 0.0f, 2.0f)),
            QuatFromYaw(static_cast<float>(-kPi / 2)));
  NavigateStraight(sim, *sim.navmesh().Snap(Vec3f(5.0f, 0.0f, 2.0f)));  // stops at the person
  const AgentState s = sim.state();
  ASSERT_LT(PlanarDistance(s.position, person), 0.4f);
  PanoramaConfig pano_cfg;
  JpsLocalPlanner planner(pano_cfg);
  const Panorama pano = RenderPanorama(sim.ray_scene(), s.position, s.Yaw(), pano_cfg);
  const Vec2f beyond = WorldToEgocentric(s.position, s.Yaw(), Vec3f(3.6f, 0.0f, 2.0f));
  EXPECT_FALSE(planner.PlanTo(pano.depth, beyond).has_value());
  const auto plan = planner.PlanTo(pano.depth, beyond, 1);
  ASSERT_TRUE(plan.has_value());
  EXPECT_FALSE(plan->goal_substituted);
  EXPECT_EQ(plan->waypoints.back(), beyond);
  for (const Vec2f& w : plan->waypoints) {
    EXPECT_GT(PlanarDistance(EgocentricToWorld(s.position, s.Yaw(), w), person), 0.25f);
  }
}

TEST(TurnActions, RoundsToTheTurnAngle) {
  EXPECT_EQ(TurnActions(static_cast<float>(DegToRad(40)), 15.0),
            std::vector<Action>(3, Action::kTurnLeft));
  EXPECT_EQ(TurnActions(static_cast<float>(DegToRad(-97)), 15.0),
            std::vector<Action>(6, Action::kTurnRight));
  EXPECT_TRUE(TurnActions(static_cast<float>(DegToRad(7)), 15.0).empty());
  // Wrapped: 350 deg CCW is 10 deg clockwise.
  EXPECT_EQ(TurnActions(static_cast<float>(DegToRad(350)), 15.0),
            std::vector<Action>(1, Action::kTurnRight));
}

TEST(GeometryOfPanorama, MatchesTheStandardRig) {
  const PanoramaGeometry g = GeometryOfPanorama(PanoramaConfig());
  const PanoramaGeometry s = PanoramaGeometry::Standard12(1.25f);
  ASSERT_EQ(g.view_yaw_rad.size(), s.view_yaw_rad.size());
  EXPECT_FLOAT_EQ(g.hfov_rad, s.hfov_rad);
  EXPECT_FLOAT_EQ(g.camera_height_m, 1.25f);
  for (size_t i = 0; i < g.view_yaw_rad.size(); ++i) {
    EXPECT_NEAR(WrapAngle(g.view_yaw_rad[i] - s.view_yaw_rad[i]), 0.0, 1e-6) << i;
  }
}

}  // namespace
}  // namespace safevln
