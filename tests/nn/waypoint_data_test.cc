// Waypoint targets, obstacle ranges and the sample cache (torch-free).
#include "safevln/nn/waypoint_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/navmesh/navmesh.h"
#include "walled_room.h"

namespace safevln {
namespace {

// A 4 m x 4 m room (inner faces of the walls at |x|, |z| = 2) centred on the origin.
Mesh SquareRoom() { return test_support::WalledRoom(-2.0f, -2.0f, 2.0f, 2.0f); }

TEST(TargetHeatmap, GaussianAroundTheTargetCell) {
  std::array<float, PolarGrid::kNumHeadings> free;
  free.fill(3.25f);
  // 90 deg clockwise = row 30; 1.5 m = range column 5.
  const PolarGrid g = TargetHeatmap({{static_cast<float>(kPi / 2), 1.5f}}, free);
  EXPECT_FLOAT_EQ(g.at(30, 5), 10.0f);
  EXPECT_NEAR(g.at(31, 5), 10.0f * std::exp(-0.5f), 1e-5);
  EXPECT_NEAR(g.at(30, 7), 10.0f * std::exp(-0.5f), 1e-5);  // sigma 2 range bins
  EXPECT_NEAR(g.at(29, 3), 10.0f * std::exp(-0.5f * (1 + 1)), 1e-5);
  EXPECT_LT(g.at(90, 5), 1e-6f);
}

TEST(TargetHeatmap, WrapsAroundTheHeadingAxisAndMaxesOverTargets) {
  std::array<float, PolarGrid::kNumHeadings> free;
  free.fill(3.25f);
  const PolarGrid g = TargetHeatmap({{0.0f, 0.25f}, {0.0f, 0.3f}}, free);
  EXPECT_FLOAT_EQ(g.at(0, 0), 10.0f);  // two targets in one cell do not add up
  EXPECT_FLOAT_EQ(g.at(119, 0), g.at(1, 0));
  EXPECT_NEAR(g.at(119, 0), 10.0f * std::exp(-0.5f), 1e-5);
}

TEST(TargetHeatmap, ZeroesCellsBeyondTheFirstObstacle) {
  std::array<float, PolarGrid::kNumHeadings> free;
  free.fill(3.25f);
  free[30] = 1.0f;  // columns 0..3 (0.25 .. 1.0 m) stay
  const PolarGrid g = TargetHeatmap({{static_cast<float>(kPi / 2), 1.5f}}, free);
  EXPECT_GT(g.at(30, 3), 0.0f);
  for (int d = 4; d < PolarGrid::kNumRanges; ++d) EXPECT_EQ(g.at(30, d), 0.0f) << d;
  EXPECT_FLOAT_EQ(g.at(31, 5), 10.0f * std::exp(-0.5f));
}

TEST(HeadingObstacleRanges, SquareRoomFromTheCentre) {
  const NavMesh nav = NavMesh::Build(SquareRoom());
  const Vec3f c = *nav.Snap(Vec3f(0, 0, 0));
  // Walls 2 m away, eroded by the 0.1 m agent radius: 1.75 m is the last reachable 0.25 m step.
  for (float yaw : {0.0f, 0.3f}) {
    const auto r = HeadingObstacleRanges(nav, c, yaw);
    if (yaw == 0.0f) {
      for (int row : {0, 30, 60, 90}) EXPECT_FLOAT_EQ(r[row], 1.75f) << row;
      // Diagonal: the corner of the eroded square is ~1.9 * sqrt(2) = 2.69 m away.
      EXPECT_FLOAT_EQ(r[15], 2.5f);
    }
    for (float v : r) {
      EXPECT_GE(v, 1.75f);
      EXPECT_LE(v, 2.75f);
    }
  }
}

TEST(NeighbourTargets, ClockwiseHeadingConvention) {
  WaypointHouse h;
  h.floor = {Vec3f(0, 0, 0), Vec3f(1.0f, 0, 0), Vec3f(0, 0, -2.0f), Vec3f(5, 0, 0)};
  h.neighbours = {{1, 2, 3}, {0}, {0}, {0}};
  const auto t = NeighbourTargets(h, 0, h.floor[0], 0.0f, WaypointSampleConfig{});
  ASSERT_EQ(t.size(), 2u);  // the node 5 m away is not a target
  // +x is to the right of an agent looking along -z: 90 deg clockwise.
  EXPECT_NEAR(t[0].cw_rad, kPi / 2, 1e-5);
  EXPECT_NEAR(t[0].distance_m, 1.0f, 1e-5);
  EXPECT_NEAR(t[1].cw_rad, 0.0, 1e-5);
  // Turning the agent 90 deg CCW (to face -x) puts +x behind it.
  const auto u = NeighbourTargets(h, 0, h.floor[0], static_cast<float>(kPi / 2), {});
  EXPECT_NEAR(u[0].cw_rad, kPi, 1e-5);
}

TEST(WaypointCache, RoundTripAndRejectsForeignFiles) {
  WaypointDataset d;
  d.resolution = 16;
  d.source = {{"x", 1}};
  d.house_names = {"a", "b"};
  WaypointSample s;
  s.house = 1;
  s.viewpoint = 3;
  s.floor = Vec3f(1, 2, 3);
  s.yaw_rad = 0.5f;
  s.targets = {{0.1f, 1.0f}, {2.0f, 2.5f}};
  for (int i = 0; i < 120; ++i) s.obstacle_range[i] = i * 0.01f;
  s.depth.resize(12 * 16 * 16);
  for (size_t i = 0; i < s.depth.size(); ++i) s.depth[i] = static_cast<uint8_t>(i * 7);
  d.samples = {s, s};
  const std::string path = testing::TempDir() + "/wp_cache.bin";
  SaveWaypointCache(path, d);
  const WaypointDataset e = LoadWaypointCache(path);
  EXPECT_EQ(e.source, d.source);
  EXPECT_EQ(e.house_names, d.house_names);
  ASSERT_EQ(e.samples.size(), 2u);
  EXPECT_EQ(e.samples[1].depth, s.depth);
  EXPECT_EQ(e.samples[1].obstacle_range, s.obstacle_range);
  EXPECT_EQ(e.samples[1].targets[1].distance_m, 2.5f);
  EXPECT_EQ(e.samples[1].floor, s.floor);
  const auto views = SampleDepthViews(e, e.samples[0]);
  ASSERT_EQ(views.size(), 12u);
  EXPECT_FLOAT_EQ(views[0].data[1], 7 / 255.0f);

  WriteFileAtomic(path + ".bad", "not a cache");
  EXPECT_THROW(LoadWaypointCache(path + ".bad"), InputError);
  const std::string bytes = ReadFileBytes(path);
  WriteFileAtomic(path + ".trunc", bytes.substr(0, bytes.size() - 10));
  EXPECT_THROW(LoadWaypointCache(path + ".trunc"), InputError);
}

TEST(WaypointData, GeneratedHouseSamplesAreConsistent) {
  GeneratedHousesConfig g;
  g.count = 1;
  g.seed = 3;
  const auto houses = GenerateWaypointHouses(g);
  ASSERT_EQ(houses.size(), 1u);
  const WaypointHouse& h = houses[0];
  ASSERT_GT(h.floor.size(), 5u);
  for (size_t i = 0; i < h.floor.size(); ++i) {
    EXPECT_TRUE(h.navmesh->IsNavigable(h.floor[i]));
    for (int j : h.neighbours[i]) {
      const auto& n = h.neighbours[static_cast<size_t>(j)];
      EXPECT_TRUE(std::find(n.begin(), n.end(), static_cast<int>(i)) != n.end());  // symmetric
    }
  }
  WaypointSampleConfig c;
  c.resolution = 16;
  c.max_viewpoints_per_house = 3;
  const WaypointDataset d = BuildWaypointDataset(houses, c, 1, false);
  ASSERT_EQ(d.samples.size(), 6u);  // 3 viewpoints x 2 yaws
  for (const auto& s : d.samples) {
    EXPECT_EQ(s.depth.size(), 12u * 16 * 16);
    // A neighbour is reachable along the straight line: its cell is inside the free range.
    if (s.floor != h.floor[static_cast<size_t>(s.viewpoint)]) continue;  // jittered
    for (const auto& t : s.targets) {
      const int row = HeadingRowOfClockwiseAngle(t.cw_rad);
      EXPECT_GE(s.obstacle_range[row] + 0.35f, t.distance_m);
    }
  }
  // Same seed, same samples.
  const WaypointDataset e = BuildWaypointDataset(houses, c, 2, false);
  EXPECT_EQ(e.samples[5].depth, d.samples[5].depth);
  EXPECT_EQ(e.samples[5].yaw_rad, d.samples[5].yaw_rad);
}

}  // namespace
}  // namespace safevln
