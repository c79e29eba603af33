#include "safevln/agent/topo_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/agent/planner.h"

namespace safevln {
namespace {

CandidateObservation Cand(float x, float z, std::vector<float> emb = {}) {
  return {Vec3f(x, 0, z), std::move(emb)};
}

TEST(TopoGraph, CandidatesMergeIntoGhostsByRunningMean) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {1.0f}, 0);
  const auto u = g.AddCandidates({Cand(2, 0, {2.0f}), Cand(2.3f, 0, {4.0f})}, 0);
  ASSERT_EQ(u.size(), 2u);
  EXPECT_EQ(u[0].outcome, CandidateOutcome::kGhostNew);
  EXPECT_EQ(u[1].outcome, CandidateOutcome::kGhostMerged);
  EXPECT_EQ(u[1].node_id, u[0].node_id);
  const GraphNode& ghost = g.node(u[0].node_id);
  EXPECT_NEAR(ghost.position.x(), 2.15f, 1e-6);
  EXPECT_EQ(ghost.num_observations, 2);
  ASSERT_EQ(ghost.embedding.size(), 1u);
  EXPECT_FLOAT_EQ(ghost.embedding[0], 3.0f);
  EXPECT_EQ(ghost.front_nodes, std::vector<int>{a});
  // 0.6 m from the merged mean: a new ghost. The third estimate 0.45 m away merges again.
  const auto v = g.AddCandidates({Cand(2.75f, 0), Cand(2.15f, 0.45f, {6.0f})}, 0);
  EXPECT_EQ(v[0].outcome, CandidateOutcome::kGhostNew);
  EXPECT_EQ(v[1].outcome, CandidateOutcome::kGhostMerged);
  EXPECT_EQ(v[1].node_id, u[0].node_id);
  EXPECT_NEAR(g.node(u[0].node_id).position.z(), 0.15f, 1e-6);
  EXPECT_FLOAT_EQ(g.node(u[0].node_id).embedding[0], 4.0f);
  EXPECT_EQ(g.GhostIds().size(), 2u);
}

TEST(TopoGraph, MergingAddsTheFrontNode) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int ghost = g.AddCandidates({Cand(2, 2)}, 0)[0].node_id;
  const int b = g.UpdateCurrent(Vec3f(2, 0, 0), {}, 1);
  EXPECT_EQ(g.AddCandidates({Cand(2.2f, 2)}, 1)[0].node_id, ghost);
  EXPECT_EQ(g.node(ghost).front_nodes, (std::vector<int>{a, b}));
}

TEST(TopoGraph, PoseLocalisesOntoVisitedNodesWithinHalfAMetre) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {2.0f, 0.0f}, 0);
  const int b = g.UpdateCurrent(Vec3f(3, 0, 0), {0.0f, 0.0f}, 1);
  EXPECT_NE(a, b);
  // Back near the start: localised onto node a, its embedding averaged, edge b-a kept.
  const int c = g.UpdateCurrent(Vec3f(0.4f, 0, 0.2f), {4.0f, 2.0f}, 2);
  EXPECT_EQ(c, a);
  EXPECT_EQ(g.current(), a);
  EXPECT_EQ(g.node(a).num_observations, 2);
  EXPECT_FLOAT_EQ(g.node(a).embedding[0], 3.0f);
  EXPECT_FLOAT_EQ(g.node(a).embedding[1], 1.0f);
  EXPECT_EQ(g.node(a).position, Vec3f(0, 0, 0));  // the node keeps its creation pose
  EXPECT_EQ(g.VisitedIds().size(), 2u);
  // 0.51 m away: a new node.
  EXPECT_NE(g.UpdateCurrent(Vec3f(0, 0, 0.51f), {1.0f, 1.0f}, 3), a);
}

TEST(TopoGraph, CandidateNearAVisitedNodeBecomesAnEdge) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  g.UpdateCurrent(Vec3f(2, 0, 0), {}, 1);
  const int c = g.UpdateCurrent(Vec3f(2, 0, 2), {}, 2);
  const auto u = g.AddCandidates({Cand(0.3f, 0.1f)}, 2);
  EXPECT_EQ(u[0].outcome, CandidateOutcome::kVisitedEdge);
  EXPECT_EQ(u[0].node_id, a);
  EXPECT_TRUE(g.GhostIds().empty());
  const auto edges = g.Edges(c);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].first, a);
  EXPECT_NEAR(edges[0].second, std::sqrt(8.0f), 1e-5);  // edge to the node, not the estimate
}

TEST(TopoGraph, ShortestPathsOverVisitedNodesAndThroughFronts) {
  TopoGraph g;
  // Square A(0,0) - B(2,0) - C(2,2) - D(0,2) walked in order, with a 1 m step up at D.
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int b = g.UpdateCurrent(Vec3f(2, 0, 0), {}, 1);
  const int c = g.UpdateCurrent(Vec3f(2, 0, 2), {}, 2);
  const int d = g.UpdateCurrent(Vec3f(0, 1, 2), {}, 3);
  EXPECT_NEAR(g.PathDistance(a, d), 4.0f + std::sqrt(5.0f), 1e-5);
  EXPECT_EQ(g.PathSteps(a, d), 3);
  EXPECT_EQ(g.Path(a, d), (std::vector<int>{a, b, c, d}));
  // D sees a candidate at A: edge D-A (3-D length sqrt(5)) shortcuts the loop.
  g.AddCandidates({Cand(0.1f, 0.1f)}, 3);
  EXPECT_NEAR(g.PathDistance(a, d), std::sqrt(5.0f), 1e-5);
  EXPECT_EQ(g.PathSteps(a, d), 1);
  EXPECT_EQ(g.Path(d, a), (std::vector<int>{d, a}));
  EXPECT_NEAR(g.PathDistance(b, d), 2.0f + std::sqrt(5.0f), 1e-5);  // B-A-D = B-C-D
  // A ghost seen from B and from D: the path runs through the nearer front.
  g.UpdateCurrent(Vec3f(2, 0, 0), {}, 4);  // back at B
  const int ghost = g.AddCandidates({Cand(3, 0)}, 4)[0].node_id;
  EXPECT_EQ(g.NearestFront(a, ghost), b);
  EXPECT_NEAR(g.PathDistance(a, ghost), 3.0f, 1e-5);
  EXPECT_EQ(g.PathSteps(a, ghost), 2);
  EXPECT_EQ(g.Path(a, ghost), (std::vector<int>{a, b, ghost}));
  // Localising back at B joined D and B directly (3-D length 3).
  EXPECT_NEAR(g.PathDistance(d, ghost), 3.0f + 1.0f, 1e-5);
}

TEST(TopoGraph, NewVisitedNodeAbsorbsNearbyGhosts) {
  TopoGraph g;
  g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int ghost = g.AddCandidates({Cand(2, 0)}, 0)[0].node_id;
  g.UpdateCurrent(Vec3f(2.2f, 0, 0), {}, 1);
  EXPECT_TRUE(g.node(ghost).removed);
  EXPECT_TRUE(g.GhostIds().empty());
}

TEST(TopoGraph, PositionFeaturesFollowTheLayout) {
  TopoGraph g;
  g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  g.UpdateCurrent(Vec3f(0, 0, -2), {}, 1);  // 2 m ahead at yaw 0
  const int left = g.AddCandidates({Cand(-3, -2)}, 1)[0].node_id;
  const int up = g.AddCandidates({{Vec3f(0, 1, -3), {}}}, 1)[0].node_id;
  const Vec3f pose(0, 0, -2);
  // 3 m to the left (-x) of an agent facing -z: +90 deg CCW.
  const PositionFeatures f = g.Features(left, pose, 0.0f);
  EXPECT_NEAR(f[kFeatSinHeading], 1.0f, 1e-6);
  EXPECT_NEAR(f[kFeatCosHeading], 0.0f, 1e-6);
  EXPECT_NEAR(f[kFeatSinElevation], 0.0f, 1e-6);
  EXPECT_NEAR(f[kFeatCosElevation], 1.0f, 1e-6);
  EXPECT_NEAR(f[kFeatEuclidean], 3.0f / 30, 1e-6);
  EXPECT_NEAR(f[kFeatPathDistance], 3.0f / 30, 1e-6);
  EXPECT_NEAR(f[kFeatPathSteps], 0.1f, 1e-6);
  // Turning the agent 90 deg left puts the node straight ahead.
  const PositionFeatures f90 = g.Features(left, pose, static_cast<float>(kPi / 2));
  EXPECT_NEAR(f90[kFeatSinHeading], 0.0f, 1e-6);
  EXPECT_NEAR(f90[kFeatCosHeading], 1.0f, 1e-6);
  // 1 m ahead and 1 m up: elevation 45 deg.
  const PositionFeatures fu = g.Features(up, pose, 0.0f);
  EXPECT_NEAR(fu[kFeatSinElevation], std::sqrt(0.5f), 1e-6);
  EXPECT_NEAR(fu[kFeatEuclidean], std::sqrt(2.0f) / 30, 1e-6);
  // The start node: 2 m behind, path 2 m in one step.
  const PositionFeatures fs = g.Features(0, pose, 0.0f);
  EXPECT_NEAR(fs[kFeatCosHeading], -1.0f, 1e-6);
  EXPECT_NEAR(fs[kFeatPathDistance], 2.0f / 30, 1e-6);
  EXPECT_NEAR(fs[kFeatPathSteps], 0.1f, 1e-6);
  // The current node itself: zero offset.
  const PositionFeatures fc = g.Features(1, pose, 0.0f);
  EXPECT_NEAR(fc[kFeatCosHeading], 1.0f, 1e-6);
  EXPECT_EQ(fc[kFeatEuclidean], 0.0f);
  EXPECT_EQ(fc[kFeatPathSteps], 0.0f);
}

// Re-selection rule 1: a stall blocks the (ghost, front) pair; the ghost stays selectable and
// is routed through its other front until every front is blocked.
TEST(TopoGraph, PairBlockingSkipsTheBlockedFrontUntilAllAreBlocked) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int ghost = g.AddCandidates({Cand(2, 0)}, 0)[0].node_id;
  const int b = g.UpdateCurrent(Vec3f(0, 0, 1.5f), {}, 1);
  g.AddCandidates({Cand(2, 0.2f)}, 1);  // merges: fronts {a, b}
  ASSERT_EQ(g.node(ghost).front_nodes, (std::vector<int>{a, b}));
  EXPECT_EQ(g.NearestFront(b, ghost), b);
  g.BlockGhostFrom(ghost, b);
  EXPECT_FALSE(g.node(ghost).blocked);
  EXPECT_EQ(g.NearestFront(b, ghost), a);  // the route avoids the stalled leg
  EXPECT_EQ(g.Path(b, ghost), (std::vector<int>{b, a, ghost}));
  g.BlockGhostFrom(ghost, a);
  EXPECT_TRUE(g.node(ghost).blocked);
  EXPECT_EQ(g.NearestFront(b, ghost), b);  // all blocked: the plain nearest again
}

// Rule 2: a sighting from a visited node that is not a blocked front reopens the ghost; one
// from a blocked front, or a global (dynamic) block, does not.
TEST(TopoGraph, BlockedGhostReopensWhenSeenFromANewVisitedNode) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int ghost = g.AddCandidates({Cand(2, 0)}, 0)[0].node_id;
  g.BlockGhostFrom(ghost, a);
  EXPECT_TRUE(g.node(ghost).blocked);
  g.AddCandidates({Cand(2.1f, 0)}, 0);  // same front again
  EXPECT_TRUE(g.node(ghost).blocked);
  const int b = g.UpdateCurrent(Vec3f(0, 0, 1.5f), {}, 1);
  EXPECT_EQ(g.AddCandidates({Cand(2, 0.1f)}, 1)[0].node_id, ghost);
  EXPECT_FALSE(g.node(ghost).blocked);
  EXPECT_EQ(g.NearestFront(b, ghost), b);

  TopoGraphConfig off;
  off.unblock_on_new_front = false;
  TopoGraph h(off);
  const int c = h.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const int k = h.AddCandidates({Cand(2, 0)}, 0)[0].node_id;
  h.BlockGhostFrom(k, c);
  h.UpdateCurrent(Vec3f(0, 0, 1.5f), {}, 1);
  h.AddCandidates({Cand(2, 0.1f)}, 1);
  EXPECT_TRUE(h.node(k).blocked);

  g.BlockGhost(ghost);  // a dynamic obstacle: blocked for every route
  g.UpdateCurrent(Vec3f(1.5f, 0, 1.5f), {}, 2);
  g.AddCandidates({Cand(2, 0)}, 2);
  EXPECT_TRUE(g.node(ghost).blocked);
}

// Rule 3: the fallback drops the per-front blocks only.
TEST(TopoGraph, ClearFrontBlocksKeepsGlobalBlocks) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const auto u = g.AddCandidates({Cand(2, 0), Cand(-2, 0)}, 0);
  g.BlockGhostFrom(u[0].node_id, a);
  g.BlockGhost(u[1].node_id);
  EXPECT_TRUE(g.GhostIds(false).empty());
  EXPECT_EQ(g.ClearFrontBlocks(), 1);
  EXPECT_EQ(g.GhostIds(false), std::vector<int>{u[0].node_id});
  EXPECT_TRUE(g.node(u[0].node_id).blocked_fronts.empty());
  EXPECT_EQ(g.ClearFrontBlocks(), 0);
}

TEST(PlannerInput, ListsStopVisitedAndGhostsWithMaskAndPairDistances) {
  TopoGraph g;
  const int a = g.UpdateCurrent(Vec3f(0, 0, 0), {}, 0);
  const auto u = g.AddCandidates({Cand(0, -2), Cand(2, 0)}, 0);
  const int b = g.UpdateCurrent(Vec3f(0, 0, -4), {}, 1);
  g.BlockGhost(u[1].node_id);
  const PlannerInput in = BuildPlannerInput(g, Vec3f(0, 0, -4), 0.0f, 1, nullptr);
  ASSERT_EQ(in.nodes.size(), 5u);  // STOP, a, b, 2 ghosts
  EXPECT_EQ(in.nodes[0].kind, PlannerNodeKind::kStop);
  EXPECT_TRUE(in.nodes[0].selectable);
  EXPECT_EQ(in.nodes[1].graph_id, a);
  EXPECT_EQ(in.nodes[1].step_id, 1);
  EXPECT_FALSE(in.nodes[1].selectable);
  EXPECT_EQ(in.nodes[2].graph_id, b);
  EXPECT_EQ(in.nodes[3].kind, PlannerNodeKind::kGhost);
  EXPECT_TRUE(in.nodes[3].selectable);
  EXPECT_FALSE(in.nodes[4].selectable);  // blocked
  const size_t n = in.nodes.size();
  EXPECT_FLOAT_EQ(in.pair_distances[1 * n + 2], 4.0f);
  EXPECT_FLOAT_EQ(in.pair_distances[2 * n + 3], 6.0f);  // b -> a -> ghost
  EXPECT_FLOAT_EQ(in.pair_distances[3 * n + 4], 4.0f);  // ghost -> a -> ghost
  EXPECT_FLOAT_EQ(in.pair_distances[0 * n + 3], 0.0f);
  const std::vector<float> logits = {0.0f, 9.0f, 9.0f, 1.0f, 5.0f};
  EXPECT_EQ(RankSelectable(logits, in), (std::vector<int>{3, 0}));
  const std::vector<float> p = MaskedSoftmax(logits, in);
  EXPECT_EQ(p[1], 0.0f);
  EXPECT_NEAR(p[3], std::exp(1.0f) / (1.0f + std::exp(1.0f)), 1e-6);
}

}  // namespace
}  // namespace safevln
