#include "safevln/eval/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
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

// Clean SR, stuck and collisions per metre on hand-made traces (MetricsConfig's defaults:
// 20-action window, 0.25 m).
TEST(Metrics, CollisionAwareMetrics) {
  const NavMesh nav = NavMesh::Build(OpenFloor());
  const Vec3f start = *nav.Snap({0, 0, 0});
  const Vec3f goal = start + Vec3f(0, 0, -2);
  // 8 forward steps (2 m) to the goal without contact, then STOP: a clean success.
  EpisodeTrace clean;
  for (int i = 0; i <= 8; ++i) clean.positions.push_back(start + Vec3f(0, 0, -0.25f * i));
  clean.collided.assign(8, false);
  clean.called_stop = true;
  EpisodeMetrics m = ComputeEpisodeMetrics(clean, nav, goal, {});
  EXPECT_EQ(m.success, 1);
  EXPECT_EQ(m.clean_success, 1);
  EXPECT_EQ(m.stuck, 0);
  EXPECT_DOUBLE_EQ(m.collisions_per_m, 0.0);
  // The same with one contact (a step cut short to 0.1 m): success, but not clean; 1 / 1.85 m.
  EpisodeTrace bumped = clean;
  for (int i = 3; i <= 8; ++i) bumped.positions[i].z() += 0.15f;
  bumped.collided[2] = true;
  m = ComputeEpisodeMetrics(bumped, nav, goal, {});
  EXPECT_EQ(m.success, 1);
  EXPECT_EQ(m.clean_success, 0);
  EXPECT_NEAR(m.collisions_per_m, 1.0 / 1.85, 1e-5);
  EXPECT_EQ(m.stuck, 0);
  // 2 m forward, then 20 actions against a wall: 0.05 m of progress, 10 contacts: stuck.
  EpisodeTrace wall;
  for (int i = 0; i <= 8; ++i) wall.positions.push_back(start + Vec3f(0, 0, -0.25f * i));
  wall.collided.assign(8, false);
  for (int k = 0; k < 20; ++k) {
    wall.positions.push_back(wall.positions.back() + Vec3f(0, 0, k % 2 ? -0.005f : 0.0f));
    wall.collided.push_back(k % 2 == 1);
  }
  m = ComputeEpisodeMetrics(wall, nav, goal + Vec3f(0, 0, -4), {});
  EXPECT_EQ(m.stuck, 1);
  EXPECT_NEAR(m.collisions_per_m, 10.0 / 2.05, 1e-4);
  // Not stuck: the same 20 actions without contact (turning in place), or with contact but
  // 0.3 m of progress in the window.
  EpisodeTrace turning = wall;
  std::fill(turning.collided.begin(), turning.collided.end(), false);
  EXPECT_EQ(ComputeEpisodeMetrics(turning, nav, goal, {}).stuck, 0);
  EpisodeTrace sliding = wall;
  for (int k = 0; k < 20; ++k) sliding.positions[9 + k].x() += 0.015f * (k + 1);
  EXPECT_EQ(ComputeEpisodeMetrics(sliding, nav, goal, {}).stuck, 0);
  // A short episode uses all of its actions: two bumps in place from the start are stuck; an
  // agent that collides without moving divides by one step (0.25 m).
  EpisodeTrace short_bumps;
  short_bumps.positions.assign(3, start);
  short_bumps.collided = {true, true};
  m = ComputeEpisodeMetrics(short_bumps, nav, goal, {});
  EXPECT_EQ(m.stuck, 1);
  EXPECT_DOUBLE_EQ(m.collisions_per_m, 2 / 0.25);
}

TEST(Metrics, MeanCollisionsPerMetreIsTheRatioOfTheSums) {
  EpisodeMetrics a, b;
  a.collisions = 1;
  a.path_length = 10;
  a.collisions_per_m = 0.1;
  b.collisions = 3;
  b.path_length = 2;
  b.collisions_per_m = 1.5;
  a.clean_success = 1;
  b.stuck = 1;
  const EpisodeMetrics mean = MeanMetrics({a, b});
  EXPECT_DOUBLE_EQ(mean.collisions_per_m, 4.0 / 12.0);  // not (0.1 + 1.5) / 2
  EXPECT_DOUBLE_EQ(mean.clean_success, 0.5);
  EXPECT_DOUBLE_EQ(mean.stuck, 0.5);
  for (const char* name : {"clean_success", "stuck", "collisions_per_m"}) {
    EXPECT_NE(std::find(MetricNames().begin(), MetricNames().end(), name), MetricNames().end());
  }
  EXPECT_TRUE(IsRateMetric("clean_success"));
  EXPECT_FALSE(IsRateMetric("collisions_per_m"));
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
