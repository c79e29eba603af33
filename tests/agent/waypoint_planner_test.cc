#include <gtest/gtest.h>

#include <cmath>

#include "agent_fixtures.h"
#include "safevln/agent/planner.h"
#include "safevln/agent/reselection.h"
#include "safevln/agent/waypoint_source.h"

namespace safevln {
namespace {

TEST(GeometricWaypoints, CandidatesSitShortOfTheFreeRangeInTheMostOpenDirection) {
  GeometricHeatmapPredictor pred;
  std::vector<float> free(PolarGrid::kNumHeadings, 0.8f);  // too close everywhere ...
  for (int a = 20; a <= 40; ++a) free[a] = 10.0f;          // ... but an opening at 60-120 deg cw
  for (int a = 80; a <= 95; ++a) free[a] = 2.0f;           // and a shorter one
  const Heatmap h = pred.HeatmapFromRanges(free);
  EXPECT_NEAR(h.Sum(), 1.0f, 1e-5);
  for (int d = 0; d < PolarGrid::kNumRanges; ++d) EXPECT_EQ(h.at(0, d), 0.0f);
  const auto c = ExtractCandidates(h, Vec3f::Zero(), 0.0f);
  ASSERT_FALSE(c.empty());
  // The best pick lies in the wide opening, at max range 3.25 - 0.5 margin = 2.75 m.
  const auto best = std::max_element(
      c.begin(), c.end(), [](const auto& x, const auto& y) { return x.score < y.score; });
  EXPECT_GE(best->heading_bin, 24);
  EXPECT_LE(best->heading_bin, 36);
  EXPECT_FLOAT_EQ(best->distance_m, 2.75f);
  // Every candidate lies in one of the openings, short of its free range.
  for (const auto& w : c) {
    EXPECT_GT(free[w.heading_bin], w.distance_m + 0.49f) << w.heading_bin;
  }
}

TEST(GeometricWaypoints, RenderedRoomGivesNavigableCandidates) {
  const Mesh room = agent_test::Room(-3, -3, 3, 3);
  Simulator sim(room, NavMesh::Build(room));
  const Vec3f start = *sim.navmesh().Snap(Vec3f(0, 0, 0));
  sim.Reset(start, QuatFromYaw(0.3f));
  GeometricHeatmapPredictor pred;
  const Panorama pano = sim.Observe();
  const WaypointProposal p =
      ProposeWaypoints(pred, pano, sim.config().panorama, start, 0.3f, nullptr);
  ASSERT_GE(p.candidates.size(), 3u);
  ASSERT_EQ(p.view_embeddings.size(), 12u);
  EXPECT_EQ(p.view_embeddings[0].size(), 16u);
  for (const auto& c : p.candidates) {
    EXPECT_TRUE(sim.navmesh().IsNavigable(c.position)) << c.position.transpose();
    EXPECT_GE(c.distance_m, 0.5f);
  }
}

TEST(ViewFacing, MapsRelativeHeadingsToClockwiseViews) {
  PanoramaConfig rig;
  EXPECT_EQ(ViewFacing(0.0f, rig), 0);
  EXPECT_EQ(ViewFacing(static_cast<float>(DegToRad(-30)), rig), 1);  // 30 deg right
  EXPECT_EQ(ViewFacing(static_cast<float>(DegToRad(90)), rig), 9);   // left = 270 cw
  EXPECT_EQ(ViewFacing(static_cast<float>(DegToRad(359)), rig), 0);
}

// A room with a wall segment: the goal lies behind it.
class TeacherTest : public ::testing::Test {
 protected:
  TeacherTest() : room_(agent_test::Room(-4, -4, 4, 4)) {
    agent_test::AddSolid(&room_, Aabb::Of(-4, 0, -0.1f, 2, 2.5f, 0.1f), "wall");
    nav_ = std::make_unique<NavMesh>(NavMesh::Build(room_));
    goal_ = *nav_->Snap(Vec3f(-3, 0, -2));
  }
  Mesh room_;
  std::unique_ptr<NavMesh> nav_;
  Vec3f goal_;
};

TEST_F(TeacherTest, RanksGhostsByGeodesicAndStopsNearTheGoal) {
  TopoGraph g;
  const Vec3f start = *nav_->Snap(Vec3f(-3, 0, 2));
  g.UpdateCurrent(start, {}, 0);
  // Ghost 1: right next to the goal in Euclidean terms but behind the wall (long detour);
  // ghost 2: toward the gap at x = 2..4; ghost 3: elsewhere.
  const Vec3f near_euclid = *nav_->Snap(Vec3f(-3, 0, 0.6f));
  const Vec3f gap = *nav_->Snap(Vec3f(2.5f, 0, 1.5f));
  const Vec3f far = *nav_->Snap(Vec3f(-3, 0, 3.5f));
  g.AddCandidates({{near_euclid, {}}, {gap, {}}, {far, {}}}, 0);
  PlannerInput in = BuildPlannerInput(g, start, 0.0f, 0, nullptr);
  const TeacherTargets t = ComputeTeacherTargets(in, *nav_, goal_);
  EXPECT_FALSE(t.stop);
  ASSERT_EQ(in.nodes.size(), 5u);  // STOP, start, 3 ghosts
  for (int i : {2, 3, 4}) {
    const Vec3f p = g.node(in.nodes[i].graph_id).position;
    EXPECT_NEAR(t.ghost_distance_m[i], nav_->GeodesicDistance(*nav_->Snap(p), goal_), 1e-5);
  }
  EXPECT_EQ(t.best, 3);    // the gap ghost: shortest geodesic
  EXPECT_EQ(t.second, 2);  // then the one just behind the wall
  const std::vector<float> logits = TeacherLogits(t, in, goal_);
  EXPECT_EQ(RankSelectable(logits, in), (std::vector<int>{3, 2, 4, 0}));
  // Re-selection after blocking the best: the second.
  EXPECT_EQ(NextBestGhost(logits, in, {in.nodes[3].graph_id}), 2);
  // Blocked ghosts are masked from the teacher too.
  g.BlockGhost(in.nodes[3].graph_id);
  in = BuildPlannerInput(g, start, 0.0f, 0, nullptr);
  EXPECT_EQ(ComputeTeacherTargets(in, *nav_, goal_).best, 2);
  // Within 1.5 m of the goal: STOP, the nearest ghost second.
  const Vec3f close = *nav_->Snap(goal_ + Vec3f(1.0f, 0, 0));
  g.UpdateCurrent(close, {}, 1);
  in = BuildPlannerInput(g, close, 0.0f, 1, nullptr);
  const TeacherTargets s = ComputeTeacherTargets(in, *nav_, goal_);
  EXPECT_TRUE(s.stop);
  EXPECT_EQ(s.best, 0);
  EXPECT_EQ(in.nodes[s.second].kind, PlannerNodeKind::kGhost);
  EXPECT_GT(MaskedSoftmax(TeacherLogits(s, in, goal_), in)[0], 0.99f);
}

}  // namespace
}  // namespace safevln
