#include "safevln/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safevln {
namespace {

Mesh OpenFloor() {
  Mesh m;
  const uint32_t mat = m.AddMaterial("floor", Vec3f(0.5f, 0.5f, 0.5f));
  Aabb b;
  b.Extend({-10, -0.1f, -10});
  b.Extend({10, 0, 10});
  m.AddBox(b, mat, {0, m.ClassId("floor"), 0});
  return m;
}

TEST(Dtw, AnalyticCases) {
  const std::vector<Vec3f> a = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_DOUBLE_EQ(DtwDistance(a, a), 0.0);
  // Shifting every point 1 m sideways costs 1 per matched pair along the diagonal.
  std::vector<Vec3f> b = a;
  for (auto& p : b) p.z() += 1;
  EXPECT_NEAR(DtwDistance(a, b), 3.0, 1e-9);
  // A single point against three: sum of distances.
  EXPECT_NEAR(DtwDistance({{0, 0, 0}}, a), 3.0, 1e-9);
}

TEST(Metrics, StraightSuccessfulEpisode) {
  const NavMesh nav = NavMesh::Build(OpenFloor());
  EpisodeTrace t;
  const Vec3f start = *nav.Snap({0, 0, 0});
  for (int i = 0; i <= 16; ++i) t.positions.push_back(start + Vec3f(0, 0, -0.25f * i));
  t.collided.assign(16, false);
  t.collided[3] = true;
  t.positions.push_back(t.positions.back());  // STOP
  t.collided.push_back(false);
  t.called_stop = true;
  const Vec3f goal = start + Vec3f(0, 0, -5);
  // Dense reference (every 0.25 m to the goal, like the _gt locations): the trajectory matches
  // its first 17 points exactly and the last 4 (at 4.25 .. 5 m) to the final position, so
  // DTW = 0.25 + 0.5 + 0.75 + 1.0 = 2.5 and nDTW = exp(-2.5 / (3 * 21)).
  const std::vector<Vec3f> reference = Densify({start, goal}, 0.25f);
  ASSERT_EQ(reference.size(), 21u);
  const EpisodeMetrics m = ComputeEpisodeMetrics(t, nav, goal, reference);
  EXPECT_NEAR(m.path_length, 4.0, 1e-4);
  EXPECT_NEAR(m.distance_to_goal, 1.0, 1e-3);
  EXPECT_EQ(m.success, 1);
  EXPECT_EQ(m.oracle_success, 1);
  EXPECT_NEAR(m.spl, 1.0, 1e-4);  // d0 = 5 >= TL = 4
  EXPECT_NEAR(m.collision_rate, 1.0 / 17, 1e-9);
  EXPECT_NEAR(m.ndtw, std::exp(-2.5 / 63.0), 1e-5);
  EXPECT_DOUBLE_EQ(m.sdtw, m.ndtw);
}

TEST(Densify, SpacingAndEndpoints) {
  const std::vector<Vec3f> d = Densify({{0, 0, 0}, {1, 0, 0}, {1, 0, 0.5f}}, 0.25f);
  ASSERT_EQ(d.size(), 7u);
  EXPECT_EQ(d.front(), Vec3f(0, 0, 0));
  EXPECT_EQ(d.back(), Vec3f(1, 0, 0.5f));
  for (size_t i = 1; i < d.size(); ++i) EXPECT_NEAR((d[i] - d[i - 1]).norm(), 0.25f, 1e-6f);
}

TEST(Metrics, NoStopMeansNoSuccessButOracleSuccess) {
  const NavMesh nav = NavMesh::Build(OpenFloor());
  EpisodeTrace t;
  const Vec3f start = *nav.Snap({0, 0, 0});
  t.positions = {start, start + Vec3f(0, 0, -0.25f)};
  t.collided = {false};
  const EpisodeMetrics m = ComputeEpisodeMetrics(t, nav, start + Vec3f(0, 0, -2), {});
  EXPECT_EQ(m.success, 0);
  EXPECT_EQ(m.oracle_success, 1);  // 2 m < 3 m already at the start
  EXPECT_EQ(m.spl, 0);
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

TEST(Metrics, DisconnectedFinalPositionFallsBackToEuclideanAndFails) {
  // Two separate floor slabs 4 m apart: no navmesh path between them.
  Mesh m;
  const uint32_t mat = m.AddMaterial("floor", Vec3f(0.5f, 0.5f, 0.5f));
  Aabb a, b;
  a.Extend({0, -0.1f, 0});
  a.Extend({3, 0, 3});
  b.Extend({7, -0.1f, 0});
  b.Extend({10, 0, 3});
  m.AddBox(a, mat, {0, m.ClassId("floor"), 0});
  m.AddBox(b, mat, {1, m.ClassId("floor"), 0});
  const NavMesh nav = NavMesh::Build(m);
  EpisodeTrace t;
  t.positions = {*nav.Snap({1.5f, 0, 1.5f})};
  t.collided = {};
  t.called_stop = true;
  const Vec3f goal = *nav.Snap({8.5f, 0, 1.5f});
  const EpisodeMetrics r = ComputeEpisodeMetrics(t, nav, goal, {});
  EXPECT_NEAR(r.distance_to_goal, 7.0, 1e-3);
  EXPECT_EQ(r.success, 0);
  EXPECT_EQ(r.oracle_success, 0);
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

TEST(Metrics, SplUsesTheResetGeodesicAndIsNeverNan) {
  Mesh m;
  const uint32_t mat = m.AddMaterial("floor", Vec3f(0.5f, 0.5f, 0.5f));
  Aabb b;
  b.Extend({-5, -0.1f, -5});
  b.Extend({5, 0, 5});
  m.AddBox(b, mat, {0, m.ClassId("floor"), 0});
  const NavMesh nav = NavMesh::Build(m);
  EpisodeTrace t;
  const Vec3f start = *nav.Snap({0, 0, 0});
  t.positions = {start, start + Vec3f(0, 0, -0.25f), start + Vec3f(0, 0, -0.25f)};
  t.collided = {false, false};
  t.called_stop = true;
  const Vec3f goal = start + Vec3f(0, 0, -1);
  t.initial_geodesic_m = 2.0;  // e.g. measured before an obstacle lengthened the route
  EXPECT_NEAR(ComputeEpisodeMetrics(t, nav, goal, {}).spl, 1.0, 1e-6);  // 2 / max(2, 0.25)
  t.initial_geodesic_m = INFINITY;
  const EpisodeMetrics r = ComputeEpisodeMetrics(t, nav, goal, {});
  EXPECT_EQ(r.success, 1);
  EXPECT_EQ(r.spl, 0);
}

}  // namespace
}  // namespace safevln
