// Waypoint metrics, mask specs and figures (torch-free).
#include "safevln/eval/waypoint_eval.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/eval/waypoint_figures.h"
#include "walled_room.h"

namespace safevln {
namespace {

Mesh SquareRoom() { return test_support::WalledRoom(-2.0f, -2.0f, 2.0f, 2.0f); }

WaypointCandidate Cand(const Vec3f& agent, int heading, int range) {
  WaypointCandidate c;
  c.heading_bin = heading;
  c.range_bin = range;
  c.rel_heading_rad = HeadingBinToRelativeYaw(heading);
  c.distance_m = RangeBinToDistance(range);
  c.position = CandidatePosition(agent, 0.0f, c.rel_heading_rad, c.distance_m);
  return c;
}

TEST(ParseMaskSpec, AcceptsThePaperVariants) {
  EXPECT_TRUE(ParseMaskSpec("none").none());
  const MaskSpec a = ParseMaskSpec("2d@1.5");
  EXPECT_TRUE(a.use_2d && !a.use_3d);
  EXPECT_FLOAT_EQ(a.height_2d_m, 1.5f);
  const MaskSpec b = ParseMaskSpec("2d+3d");
  EXPECT_TRUE(b.use_2d && b.use_3d);
  const MaskSpec c = ParseMaskSpec("2d@1.0+3d@1.5");
  EXPECT_FLOAT_EQ(c.height_3d_m, 1.5f);
  EXPECT_THROW(ParseMaskSpec("4d@1"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("2d@x"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("2d+2d"), ConfigError);
}

TEST(ParseMaskSpec, ClearanceSuffix) {
  EXPECT_FLOAT_EQ(ParseMaskSpec("2d@1.0").clearance_m, 0.0f);
  const MaskSpec a = ParseMaskSpec("2d@1.0,c=0.25");
  EXPECT_TRUE(a.use_2d && !a.use_3d);
  EXPECT_FLOAT_EQ(a.height_2d_m, 1.0f);
  EXPECT_FLOAT_EQ(a.clearance_m, 0.25f);
  EXPECT_EQ(a.name, "2d@1.0,c=0.25");
  EXPECT_FLOAT_EQ(ParseMaskSpec("2d+3d,c=0.1").clearance_m, 0.1f);
  EXPECT_THROW(ParseMaskSpec("2d@1.0,c=-1"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("2d@1.0,c="), ConfigError);
  EXPECT_THROW(ParseMaskSpec("2d@1.0,x=0.1"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("none,c=0.1"), ConfigError);
}

TEST(ParseMaskSpec, ReleasedBinningOptions) {
  const MaskSpec paper = ParseMaskSpec("2d@1.0");
  EXPECT_EQ(paper.row_range, MaskConfig::RowRange::kNearest);
  EXPECT_FALSE(paper.block_unseen_rows);
  const MaskSpec r = ParseMaskSpec("2d@0.24,bin=median,unseen=blocked");
  EXPECT_FLOAT_EQ(r.height_2d_m, 0.24f);
  EXPECT_EQ(r.row_range, MaskConfig::RowRange::kMedian);
  EXPECT_TRUE(r.block_unseen_rows);
  const MaskSpec both = ParseMaskSpec("2d@1.0,unseen=blocked,c=0.2");
  EXPECT_TRUE(both.block_unseen_rows);
  EXPECT_FLOAT_EQ(both.clearance_m, 0.2f);
  MaskConfig applied;
  r.ApplyTo(&applied);
  EXPECT_EQ(applied.row_range, MaskConfig::RowRange::kMedian);
  EXPECT_TRUE(applied.block_unseen_rows);
  EXPECT_THROW(ParseMaskSpec("2d@1.0,bin=mean"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("2d@1.0,unseen=maybe"), ConfigError);
  EXPECT_THROW(ParseMaskSpec("none,bin=median"), ConfigError);
}

TEST(ScoreWaypoints, CollisionOpenSpaceAndDistances) {
  const NavMesh nav = NavMesh::Build(SquareRoom());
  const Vec3f c = *nav.Snap(Vec3f(0, 0, 0));
  const auto ranges = HeadingObstacleRanges(nav, c, 0.0f);
  // Ahead 1.0 m (open), right 2.5 m (behind the wall at 2 m: collision, not open).
  const std::vector<WaypointCandidate> cands = {Cand(c, 0, 3), Cand(c, 30, 9)};
  const std::vector<PolarTarget> targets = {{0.0f, 1.5f}};
  const WaypointStepScore s = ScoreWaypoints(nav, c, 0.0f, cands, targets, ranges);
  EXPECT_EQ(s.candidates, 2);
  EXPECT_DOUBLE_EQ(s.waypoint_collision, 0.5);
  EXPECT_DOUBLE_EQ(s.open_space, 0.5);
  ASSERT_EQ(s.target_distances.size(), 1u);
  EXPECT_NEAR(s.target_distances[0], 0.5, 1e-4);
  // Target -> nearest 0.5; candidates -> target: 0.5 and hypot(1.5, 2.5).
  const double far = std::hypot(1.5, 2.5);
  EXPECT_NEAR(s.chamfer_m, 0.5 * (0.5 + 0.5 * (0.5 + far)), 1e-4);
  EXPECT_NEAR(s.hausdorff_m, far, 1e-4);

  WaypointMetricsMeter m;
  PolarGrid mask;
  mask.at(0, 0) = -1;
  m.Add(s, &mask);
  m.Add(ScoreWaypoints(nav, c, 0.0f, {Cand(c, 0, 5)}, targets, ranges), nullptr);
  const WaypointMetrics r = m.Result();
  EXPECT_EQ(r.viewpoints, 2);
  EXPECT_DOUBLE_EQ(r.waypoint_collision, 0.25);
  EXPECT_NEAR(r.target_to_prediction_m, 0.25, 1e-4);
  EXPECT_NEAR(r.candidates, 1.5, 1e-9);
  EXPECT_NEAR(r.p_o, 0.5 / PolarGrid::kSize, 1e-9);
}

// No mask, one rig and a mixed-height fusion (two rigs) side by side on a generated house:
// one row each, and without a mask the heatmap is the predictor's own.
TEST(EvaluateWaypoints, NoMaskOneRigAndTwoRigsSideBySide) {
  GeneratedHousesConfig g;
  g.count = 1;
  const std::vector<WaypointHouse> houses = GenerateWaypointHouses(g);
  GeometricHeatmapPredictor geometric;
  WaypointEvalConfig c;
  c.masks = {ParseMaskSpec("none"), ParseMaskSpec("2d@1.0"), ParseMaskSpec("2d@1.0+3d@1.5")};
  c.max_viewpoints_per_house = 2;
  c.progress = false;
  const std::vector<WaypointEvalRow> rows = EvaluateWaypoints(houses, {{"geo", &geometric}}, c);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].mask, "none");
  EXPECT_EQ(rows[2].mask, "2d@1.0+3d@1.5");
  for (const WaypointEvalRow& r : rows) EXPECT_EQ(r.metrics.viewpoints, 2);
}

TEST(SoftmaxHeatmap, SumsToOneAndKeepsOrder) {
  PolarGrid l;
  l.at(3, 4) = 5.0f;
  l.at(9, 1) = 2.0f;
  const Heatmap h = SoftmaxHeatmap(l);
  EXPECT_NEAR(h.Sum(), 1.0f, 1e-5);
  EXPECT_GT(h.at(3, 4), h.at(9, 1));
  EXPECT_NEAR(h.at(3, 4) / h.at(9, 1), std::exp(3.0f), 1e-2);
}

}  // namespace
}  // namespace safevln
