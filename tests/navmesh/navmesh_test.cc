// Behaviour of NavMesh on inline box scenes with analytic answers.
#include "safevln/navmesh/navmesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "navmesh_fixtures.h"
#include "safevln/core/error.h"
#include "safevln/navmesh/collision_rule.h"

namespace safevln {
namespace {

using testing_fixtures::CorridorRooms;
using testing_fixtures::PillarRoom;
using testing_fixtures::TwoRooms;

constexpr float kInf = std::numeric_limits<float>::infinity();

const NavMesh& PillarNav() {
  static const NavMesh nav = NavMesh::Build(PillarRoom());
  return nav;
}

float Hypot(float a, float b) { return std::sqrt(a * a + b * b); }

TEST(NavMeshSettingsTest, HabitatDefaultsValidate) {
  NavMeshSettings s;
  EXPECT_FLOAT_EQ(s.cell_size, 0.05f);
  EXPECT_FLOAT_EQ(s.cell_height, 0.2f);
  EXPECT_FLOAT_EQ(s.agent_height, 1.5f);
  EXPECT_FLOAT_EQ(s.agent_radius, 0.1f);
  EXPECT_EQ(s.verts_per_poly, 6);
  EXPECT_EQ(s.walkable_flag, 0x01);
  EXPECT_NO_THROW(s.Validate());
  s.cell_size = 0.0f;
  EXPECT_THROW(s.Validate(), ConfigError);
  s = NavMeshSettings();
  s.verts_per_poly = 7;
  EXPECT_THROW(s.Validate(), ConfigError);
  s = NavMeshSettings();
  s.agent_max_slope_deg = NAN;
  EXPECT_THROW(s.Validate(), ConfigError);
}

TEST(CollisionRuleTest, MatchesHabitatInequality) {
  const Vec3f p(1, 0, 1), e(1, 0, 0.75f);
  EXPECT_FALSE(StepCollided(p, e, e));
  EXPECT_FALSE(StepCollided(p, p, p));  // turning: no motion, no collision
  // |f-p|^2 = 0.0624500 -> +1e-5 < 0.0625: collided.
  EXPECT_TRUE(StepCollided(p, e, Vec3f(1, 0, 1 - 0.2499f)));
  // |f-p|^2 = 0.0624950 -> +1e-5 > 0.0625: within the slack, not a collision.
  EXPECT_FALSE(StepCollided(p, e, Vec3f(1, 0, 1 - 0.24999f)));
  EXPECT_TRUE(StepCollided(p, e, p));  // blocked completely
  // 3-D lengths: a height change alone does not shorten the step.
  EXPECT_FALSE(StepCollided(p, e, Vec3f(1, 0.1f, 0.75f)));
}

TEST(NavMeshTest, OpenSpaceGeodesicIsEuclidean) {
  const NavMesh& nav = PillarNav();
  ASSERT_EQ(nav.NumIslands(), 1);
  const Vec3f a(-3, 0, -3), b(3, 0, -3), c(-4, 0, 4), d(-1.5f, 0, 2);
  EXPECT_NEAR(nav.GeodesicDistance(a, b), 6.0f, 1e-4f);
  EXPECT_NEAR(nav.GeodesicDistance(c, d), (c - d).norm(), 1e-4f);
  EXPECT_NEAR(nav.GeodesicDistance(a, a), 0.0f, 1e-6f);
  EXPECT_EQ(nav.StraightPath(a, b).size(), 2u);
}

// Shortest path from (-3, 0) to (3, 0) around the pillar [-0.5, 0.5]^2 inflated by the agent
// radius: corners at (+-0.6, +-0.6), length 2 * hypot(2.4, 0.6) + 1.2 = 6.1477 m.
// Tolerance 0.06 m: Recast erodes in whole cells (radius 0.1 m = 2 cells, so the inflated
// square is exact to the 0.05 m grid) and then simplifies contours with edge_max_error 1.3
// cells (0.065 m), which may cut or push each corner by up to ~0.065 m; two corners displaced
// along the path normal change the length by well under one such displacement.
TEST(NavMeshTest, GeodesicAroundPillarMatchesPolyline) {
  const NavMesh& nav = PillarNav();
  const Vec3f a(-3, 0, 0), b(3, 0, 0);
  const float expected = 2.0f * Hypot(2.4f, 0.6f) + 1.2f;
  const float geo = nav.GeodesicDistance(a, b);
  EXPECT_NEAR(geo, expected, 0.06f);
  EXPECT_GT(geo, 6.0f + 0.1f);  // strictly longer than the blocked straight line
  const std::vector<Vec3f> path = nav.StraightPath(a, b);
  ASSERT_GE(path.size(), 4u);
  for (const Vec3f& q : path) {  // every vertex stays outside the inflated pillar
    EXPECT_GT(std::max(std::abs(q.x()), std::abs(q.z())), 0.55f);
  }
  EXPECT_NEAR(nav.GeodesicDistance(b, a), geo, 1e-4f);  // symmetric
}

TEST(NavMeshTest, NavigableAreaIsErodedFloorMinusPillar) {
  const NavMesh& nav = PillarNav();
  // 9.8^2 eroded floor minus the 1.2^2 inflated pillar; ~one cell of slack on each boundary.
  const double expected = 9.8 * 9.8 - 1.2 * 1.2;
  EXPECT_NEAR(nav.NavigableArea(), expected, 0.05 * (4 * 9.8 + 4 * 1.2));
  EXPECT_DOUBLE_EQ(nav.IslandArea(0), nav.NavigableArea());
}

TEST(NavMeshTest, SnapAndIsNavigable) {
  const NavMesh& nav = PillarNav();
  const Vec3f floor(2, 0, 2);
  ASSERT_TRUE(nav.Snap(floor).has_value());
  EXPECT_NEAR(nav.Snap(floor)->x(), 2.0f, 1e-5f);
  EXPECT_NEAR(nav.Snap(floor)->z(), 2.0f, 1e-5f);
  EXPECT_LE(std::abs(nav.Snap(floor)->y()), 0.2f + 1e-4f);  // at most one cell height above
  EXPECT_TRUE(nav.IsNavigable(floor));
  EXPECT_FALSE(nav.IsNavigable(Vec3f(2, 1.0f, 2)));      // 1 m above the floor
  EXPECT_FALSE(nav.IsNavigable(Vec3f(0, 0, 0)));         // inside the pillar
  EXPECT_FALSE(nav.IsNavigable(Vec3f(4.97f, 0, 0)));     // within the agent radius of a wall
  EXPECT_FALSE(nav.Snap(Vec3f(30, 0, 30)).has_value());  // beyond the search box
  EXPECT_EQ(nav.IslandOf(Vec3f(30, 0, 30)), -1);
}

TEST(NavMeshTest, DistanceToClosestObstacle) {
  const NavMesh& nav = PillarNav();
  // Wall interior at x = 5, navmesh boundary 0.1 m in front of it.
  EXPECT_NEAR(nav.DistanceToClosestObstacle(Vec3f(4.0f, 0, 2.5f)), 0.9f, 0.06f);
  EXPECT_NEAR(nav.DistanceToClosestObstacle(Vec3f(1.5f, 0, 0)), 0.9f, 0.06f);  // pillar side
  // Quadrant centre: nearest boundary (wall 2.4 m, pillar corner 2.69 m) beyond 2 m.
  EXPECT_FLOAT_EQ(nav.DistanceToClosestObstacle(Vec3f(2.5f, 0, 2.5f)), 2.0f);
  EXPECT_NEAR(nav.DistanceToClosestObstacle(Vec3f(2.5f, 0, 2.5f), 3.0f), 2.4f, 0.06f);
}

TEST(NavMeshTest, FurnitureIsNotNavigableFloorIs) {
  Mesh mesh = PillarRoom(false);
  testing_fixtures::AddSolid(&mesh, Aabb::Of(1.5f, 0, 1.5f, 2.5f, 0.8f, 2.1f), "table");
  const NavMesh nav = NavMesh::Build(mesh);
  EXPECT_FALSE(nav.IsNavigable(Vec3f(2.0f, 0.0f, 1.8f)));  // inside, at floor level
  EXPECT_FALSE(nav.IsNavigable(Vec3f(2.0f, 0.4f, 1.8f)));  // inside, mid-height
  EXPECT_FALSE(nav.IsNavigable(Vec3f(2.0f, 0.8f, 1.8f)));  // top smaller than min region
  EXPECT_TRUE(nav.IsNavigable(Vec3f(2.0f, 0.0f, -2.0f)));
  EXPECT_TRUE(nav.IsNavigable(Vec3f(2.0f, 0.0f, 2.4f)));  // 0.3 m beside it
  EXPECT_EQ(nav.NumIslands(), 1);
}

TEST(NavMeshTest, TryStepOpenSpaceDoesNotCollide) {
  const NavMesh& nav = PillarNav();
  const Vec3f p = *nav.Snap(Vec3f(-3, 0, -3));
  const Vec3f e = p + Vec3f(0, 0, -0.25f);
  const Vec3f f = nav.TryStep(p, e);
  EXPECT_NEAR((f - e).norm(), 0.0f, 1e-4f);
  EXPECT_FALSE(StepCollided(p, e, f));
  const Vec3f g = nav.TryStep(p, e, false);
  EXPECT_NEAR((g - e).norm(), 0.0f, 1e-4f);
  EXPECT_FALSE(StepCollided(p, e, g));
  // Turning in place re-snaps the height and never collides.
  const Vec3f raw(-3, 0.15f, -3);
  const Vec3f h = nav.TryStep(raw, raw);
  EXPECT_NEAR(h.y(), p.y(), 1e-4f);
  EXPECT_FALSE(StepCollided(raw, raw, h));
}

TEST(NavMeshTest, TryStepIntoWallSlides) {
  const NavMesh& nav = PillarNav();
  const Vec3f p = *nav.Snap(Vec3f(4.7f, 0, 0));
  const Vec3f e = p + Vec3f(0.4f, 0, -0.3f);  // diagonally into the wall at x = 5
  const Vec3f f = nav.TryStep(p, e);
  EXPECT_NEAR(f.x(), 4.9f, 0.03f);   // stopped at the eroded boundary
  EXPECT_NEAR(f.z(), e.z(), 1e-3f);  // kept the tangential motion: sliding
  EXPECT_TRUE(StepCollided(p, e, f));
  EXPECT_TRUE(nav.IsNavigable(f));
}

TEST(NavMeshTest, TryStepWithoutSlidingStopsAtWall) {
  const NavMesh& nav = PillarNav();
  const Vec3f p = *nav.Snap(Vec3f(4.7f, 0, 0));
  const Vec3f e = p + Vec3f(0.4f, 0, -0.3f);
  const Vec3f f = nav.TryStep(p, e, false);
  EXPECT_TRUE(StepCollided(p, e, f));
  EXPECT_NEAR(f.x(), 4.9f, 0.03f);
  // Stayed on the segment p -> e (no tangential slide), i.e. z/x ratio of the motion kept.
  const float s = (f.x() - p.x()) / 0.4f;
  EXPECT_GT(s, 0.2f);
  EXPECT_NEAR(f.z() - p.z(), -0.3f * s, 2e-3f);
  EXPECT_LT(f.z(), p.z());
  const Vec3f slid = nav.TryStep(p, e, true);
  EXPECT_LT(slid.z(), f.z() - 0.05f);  // sliding got further along the wall
}

TEST(NavMeshTest, TwoRoomsAreTwoIslands) {
  const NavMesh nav = NavMesh::Build(TwoRooms());
  ASSERT_EQ(nav.NumIslands(), 2);
  const Vec3f a(-3, 0, 0), b(3, 0, 0);
  EXPECT_NE(nav.IslandOf(a), nav.IslandOf(b));
  EXPECT_GE(nav.IslandOf(a), 0);
  EXPECT_GE(nav.IslandOf(b), 0);
  EXPECT_EQ(nav.GeodesicDistance(a, b), kInf);
  EXPECT_TRUE(nav.StraightPath(a, b).empty());
  EXPECT_LT(nav.GeodesicDistance(a, Vec3f(-2, 0, 1)), kInf);
  EXPECT_EQ(nav.TryStep(a, b), a);  // different islands: stay
  // Each room: 3.8 x 3.8 m after erosion, one cell of slack per boundary.
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(nav.IslandArea(i), 3.8 * 3.8, 0.05 * 4 * 3.8);
  EXPECT_NEAR(nav.NavigableArea(), nav.IslandArea(0) + nav.IslandArea(1), 1e-9);
  EXPECT_EQ(nav.IslandArea(2), 0.0);
}

TEST(NavMeshTest, NoFloorThrowsInputError) {
  Mesh wall;
  testing_fixtures::AddSolid(&wall, Aabb::Of(0, 0, 0, 0, 2.5f, 4), "wall");  // zero-thickness wall
  try {
    NavMesh::Build(wall);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "navmesh");
    EXPECT_NE(e.problem().find("no navigable area"), std::string::npos);
  }
  EXPECT_THROW(NavMesh::Build(Mesh()), InputError);
  Mesh bad = PillarRoom();
  bad.vertices[0].x() = NAN;
  EXPECT_THROW(NavMesh::Build(bad), InputError);
}

TEST(NavMeshTest, NanQueriesAreHandled) {
  const NavMesh& nav = PillarNav();
  const Vec3f nan(NAN, 0, 0), ok(2, 0, 2);
  EXPECT_FALSE(nav.Snap(nan).has_value());
  EXPECT_FALSE(nav.IsNavigable(nan));
  EXPECT_EQ(nav.IslandOf(nan), -1);
  EXPECT_EQ(nav.GeodesicDistance(nan, ok), kInf);
  EXPECT_EQ(nav.GeodesicDistance(ok, nan), kInf);
  EXPECT_TRUE(nav.StraightPath(ok, nan).empty());
  EXPECT_EQ(nav.DistanceToClosestObstacle(nan), kInf);
  EXPECT_EQ(nav.TryStep(ok, nan), ok);
  EXPECT_TRUE(std::isnan(nav.TryStep(nan, ok).x()));  // stays at the given start
  EXPECT_EQ(nav.TryStep(ok, Vec3f(INFINITY, 0, 0), false), ok);
}

TEST(NavMeshTest, RandomPointsDeterministicNavigableAndUniform) {
  const NavMesh& nav = PillarNav();
  Rng r1(7), r2(7);
  int left = 0;
  constexpr int kN = 2000;
  for (int i = 0; i < kN; ++i) {
    const Vec3f p = nav.RandomNavigablePoint(r1);
    EXPECT_EQ(p, nav.RandomNavigablePoint(r2));
    if (i < 200) {
      EXPECT_TRUE(nav.IsNavigable(p)) << p.transpose();
    }
    left += p.x() < 0.0f;
  }
  // The room is mirror-symmetric in x: binomial sd 0.011, allow 4.5 sd.
  EXPECT_NEAR(static_cast<double>(left) / kN, 0.5, 0.05);
}

TEST(NavMeshTest, RandomPointsOnChosenIsland) {
  const NavMesh nav = NavMesh::Build(TwoRooms());
  Rng rng(3);
  for (int island = 0; island < 2; ++island) {
    for (int i = 0; i < 50; ++i) {
      EXPECT_EQ(nav.IslandOf(nav.RandomNavigablePoint(rng, island)), island);
    }
  }
}

TEST(NavMeshTest, CorridorConnectsRooms) {
  const NavMesh nav = NavMesh::Build(CorridorRooms());
  EXPECT_EQ(nav.NumIslands(), 1);
  const Vec3f a(-3, 0, -1.5f), b(3, 0, 1.5f);
  // The inflated doorway corners are (-1.1, -0.4) and (1.1, 0.4); the path bends at both.
  const float geo = nav.GeodesicDistance(a, b);
  EXPECT_NEAR(geo, 2.0f * Hypot(1.9f, 1.1f) + Hypot(2.2f, 0.8f), 0.06f);
}

}  // namespace
}  // namespace safevln
