// Dynamic obstacles carved into a navmesh built from a mesh.
#include <gtest/gtest.h>

#include <limits>

#include "navmesh_fixtures.h"
#include "safevln/navmesh/collision_rule.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(NavMeshObstacleTest, CylinderBlocksCorridorAndRemovalRestores) {
  NavMesh nav = NavMesh::Build(testing_fixtures::CorridorRooms());
  const Vec3f a(-3, 0, -1.5f), b(3, 0, 1.5f);
  const float before = nav.GeodesicDistance(a, b);
  ASSERT_LT(before, kInf);
  ASSERT_TRUE(nav.IsNavigable(Vec3f(0, 0, 0)));

  // Radius 0.35 + agent radius 0.1 covers the corridor's 0.8 m walkable width.
  const int id = nav.AddObstacle(NavObstacle::Cylinder(Vec3f(0, 0, 0), 0.35f, 1.0f));
  ASSERT_GE(id, 0);
  EXPECT_EQ(nav.NumObstacles(), 1);
  EXPECT_EQ(nav.GeodesicDistance(a, b), kInf);
  EXPECT_FALSE(nav.IsNavigable(Vec3f(0, 0, 0)));
  EXPECT_EQ(nav.NumIslands(), 2);
  // Walking into it from the corridor collides and stops before it.
  const Vec3f p = *nav.Snap(Vec3f(-0.8f, 0, 0));
  const Vec3f e = p + Vec3f(0.5f, 0, 0);
  const Vec3f f = nav.TryStep(p, e);
  EXPECT_TRUE(StepCollided(p, e, f));
  EXPECT_LT(f.x(), -0.45f + 0.03f);

  EXPECT_TRUE(nav.RemoveObstacle(id));
  EXPECT_FALSE(nav.RemoveObstacle(id));
  EXPECT_EQ(nav.NumObstacles(), 0);
  EXPECT_EQ(nav.GeodesicDistance(a, b), before);  // the rebuild is deterministic
  EXPECT_TRUE(nav.IsNavigable(Vec3f(0, 0, 0)));
}

TEST(NavMeshObstacleTest, BoxMakesDetourAndRemovalRestores) {
  NavMesh nav = NavMesh::Build(testing_fixtures::PillarRoom());
  const Vec3f a(-3, 0, -3), b(3, 0, -3);
  ASSERT_NEAR(nav.GeodesicDistance(a, b), 6.0f, 1e-4f);
  Aabb box = Aabb::Of(-0.25f, 0, -4.0f, 0.25f, 1.0f, -2.0f);
  const int id = nav.AddObstacle(NavObstacle::Box(box));
  // Around the inflated box (corners (+-0.35, -4.1) / (+-0.35, -1.9)): via the z = -1.9 side.
  const float detour = 2.0f * std::hypot(2.65f, 1.1f) + 0.7f;
  EXPECT_NEAR(nav.GeodesicDistance(a, b), detour, 0.06f);
  EXPECT_FALSE(nav.IsNavigable(Vec3f(0, 0, -3)));
  EXPECT_TRUE(nav.RemoveObstacle(id));
  EXPECT_NEAR(nav.GeodesicDistance(a, b), 6.0f, 1e-4f);
}

}  // namespace
}  // namespace safevln
