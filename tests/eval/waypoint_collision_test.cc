#include "safevln/eval/waypoint_collision.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"
#include "walled_room.h"

namespace safevln {
namespace {

// 6 x 4 m room (x [0, 6], z [0, 4]) with a 1 m tall table-like box at x [2.6, 3.4],
// z [1.4, 2.6]; the agent stands at (1, 2) facing +x (yaw -90 deg), the box 1.6 m ahead.
struct Fixture {
  Mesh mesh;
  NavMesh nav;
  Vec3f agent;
  float yaw = static_cast<float>(-kPi / 2);

  static Mesh MakeMesh() {
    Mesh m = test_support::WalledRoom(0.0f, 0.0f, 6.0f, 4.0f);
    m.AddBox(Aabb::Of(2.6f, 0.0f, 1.4f, 3.4f, 1.0f, 2.6f), 0, TriangleLabel{});
    return m;
  }
  Fixture() : mesh(MakeMesh()), nav(NavMesh::Build(mesh)) {
    agent = *nav.Snap(Vec3f(1.0f, 0.0f, 2.0f));
  }
  // A candidate at the agent's floor height.
  Vec3f At(float x, float z) const { return Vec3f(x, agent.y(), z); }
  // A candidate the way the heatmap produces it: relative heading (CCW) and distance.
  WaypointCandidate Polar(float rel_deg, float distance) const {
    WaypointCandidate c;
    c.rel_heading_rad = static_cast<float>(DegToRad(rel_deg));
    c.distance_m = distance;
    c.position = CandidatePosition(agent, yaw, c.rel_heading_rad, distance);
    return c;
  }
};

TEST(ClassifyWaypoints, WallFurnitureAndOpenFloor) {
  const Fixture f;
  const std::vector<Vec3f> candidates = {
      f.At(1.5f, 1.0f),   // open floor
      f.At(2.0f, 3.3f),   // open floor
      f.At(-0.1f, 2.0f),  // inside the west wall
      f.At(1.0f, 0.05f),  // closer to the south wall than the agent radius
      f.At(3.0f, 2.0f),   // inside the box
      f.At(4.0f, 2.0f),   // open floor behind the box
  };
  const WaypointCollisionStep s = ClassifyWaypoints(f.nav, f.agent, candidates);
  ASSERT_EQ(s.candidates.size(), 6u);
  const bool area[] = {false, false, true, true, true, false};
  const bool blocked[] = {false, false, true, true, true, true};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(s.candidates[i].in_collision_area, area[i]) << i;
    EXPECT_EQ(s.candidates[i].move_collides, blocked[i]) << i;
    EXPECT_EQ(s.candidates[i].position, candidates[i]);
  }
  EXPECT_EQ(s.num_in_collision_area, 3);
  EXPECT_EQ(s.num_blocked_moves, 4);
  EXPECT_DOUBLE_EQ(s.waypoint_collision_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.blocked_move_rate, 4.0 / 6.0);
}

TEST(ClassifyWaypoints, ForwardStepsModeAgreesOnReachableAndBlockedMoves) {
  const Fixture f;
  WaypointCollisionConfig cfg;
  cfg.move_check = StraightMoveCheck::kForwardSteps;
  const WaypointCollisionStep s =
      ClassifyWaypoints(f.nav, f.agent, {f.At(1.5f, 1.0f), f.At(4.0f, 2.0f)}, cfg);
  EXPECT_FALSE(s.candidates[0].move_collides);
  EXPECT_TRUE(s.candidates[1].move_collides);
  EXPECT_EQ(s.num_in_collision_area, 0);
}

TEST(ClassifyWaypoints, HeatmapCandidatesUseTheirWorldPositions) {
  const Fixture f;
  // Straight ahead 2 m is the box centre; 90 deg to the left (CCW, toward -z) 1.5 m is open.
  const std::vector<WaypointCandidate> c = {f.Polar(0.0f, 2.0f), f.Polar(90.0f, 1.5f)};
  EXPECT_NEAR(c[0].position.x(), 3.0f, 1e-4f);
  EXPECT_NEAR(c[1].position.z(), 0.5f, 1e-4f);
  const WaypointCollisionStep s = ClassifyWaypoints(f.nav, f.agent, c);
  EXPECT_TRUE(s.candidates[0].in_collision_area);
  EXPECT_FALSE(s.candidates[1].in_collision_area);
  EXPECT_DOUBLE_EQ(s.waypoint_collision_rate, 0.5);
}

TEST(WaypointCollisionMeter, MeanOverStepsWithCandidates) {
  const Fixture f;
  WaypointCollisionMeter meter;
  EXPECT_EQ(meter.Mean(), 0.0);
  meter.Add(ClassifyWaypoints(f.nav, f.agent, {f.At(3.0f, 2.0f), f.At(1.5f, 1.0f)}));  // 0.5
  meter.Add(ClassifyWaypoints(f.nav, f.agent, {f.At(1.5f, 1.0f)}));                    // 0
  meter.Add(ClassifyWaypoints(f.nav, f.agent, std::vector<Vec3f>{}));                  // skipped
  EXPECT_EQ(meter.steps(), 2);
  EXPECT_EQ(meter.candidates(), 3);
  EXPECT_DOUBLE_EQ(meter.Mean(), 0.25);
  EXPECT_DOUBLE_EQ(meter.MeanBlockedMoves(), 0.25);
}

TEST(WaypointCollisionConfig, Validate) {
  WaypointCollisionConfig cfg;
  EXPECT_NO_THROW(cfg.Validate());
  cfg.forward_step_m = 0.0f;
  EXPECT_THROW(cfg.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
