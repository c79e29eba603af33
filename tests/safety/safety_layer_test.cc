#include "safevln/safety/safety_layer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/math.h"

namespace safevln {
namespace {

// A nearly flat probability map with a bump at (0, 10) (2.75 m straight ahead) and a smaller
// one at (60, 3) (1 m behind): every cell is small, so delta = 1e-4 moves the ranking.
constexpr float kBump = 5e-5f, kSmallBump = 2e-5f;
Heatmap TwoBumps() {
  Heatmap h;
  h.data.fill(1.0f / PolarGrid::kSize);
  h.at(0, 10) += kBump;
  h.at(60, 3) += kSmallBump;
  const float sum = h.Sum();
  for (float& v : h.data) v /= sum;
  return h;
}

// Occupied from 1.25 m on for headings within 30 deg of straight ahead (a wall ahead).
PolarGrid WallAhead() {
  PolarGrid m;
  for (int a = -10; a <= 10; ++a) {
    for (int d = 4; d < PolarGrid::kNumRanges; ++d) m.at((a + 120) % 120, d) = -1.0f;
  }
  return m;
}

bool HasPick(const SafeWaypointSet& s, int row, int col) {
  return std::any_of(s.waypoints.begin(), s.waypoints.end(), [&](const SafeWaypoint& w) {
    return w.heading_bin == row && w.range_bin == col;
  });
}

TEST(SafeWaypoints, TheMaskPushesThePickOutOfTheWall) {
  const Heatmap h = TwoBumps();
  const PolarGrid wall = WallAhead();
  // NMS makes 5 picks; on this flat map one falls into the padded wrap row and is dropped.
  const SafeWaypointSet plain = ProposeSafeWaypoints(h, nullptr);
  ASSERT_EQ(plain.waypoints.size(), 4u);
  EXPECT_TRUE(HasPick(plain, 0, 10));
  EXPECT_TRUE(HasPick(plain, 60, 3));
  for (const SafeWaypoint& w : plain.waypoints) EXPECT_FALSE(w.in_mask);  // no mask, no flag

  const SafeWaypointSet safe = ProposeSafeWaypoints(h, &wall);
  ASSERT_EQ(safe.waypoints.size(), 4u);
  EXPECT_FALSE(HasPick(safe, 0, 10));  // in the wall: 1/1440 + 5e-5 - 1e-4 < a free cell
  EXPECT_TRUE(HasPick(safe, 60, 3));
  for (const SafeWaypoint& w : safe.waypoints) EXPECT_FALSE(w.in_mask);
  EXPECT_NEAR(safe.fused.Sum(), 1.0f, 1e-5f);
}

TEST(SafeWaypoints, AgentFrameAndMinScore) {
  const Heatmap h = TwoBumps();
  SafeWaypointConfig c;
  c.min_score = 0.5f * (h.at(60, 3) + h.at(1, 1));  // between the bumps and the flat cells
  const SafeWaypointSet s = ProposeSafeWaypoints(h, nullptr, c);
  ASSERT_EQ(s.waypoints.size(), 2u);
  EXPECT_EQ(s.dropped_below_min_score, 2);     // of the 4 picks
  const SafeWaypoint& ahead = s.waypoints[0];  // peaks come by ascending heading row
  EXPECT_EQ(ahead.heading_bin, 0);
  EXPECT_FLOAT_EQ(ahead.distance_m, 2.75f);
  EXPECT_NEAR(ahead.forward_m, 2.75f, 1e-5f);
  EXPECT_NEAR(ahead.left_m, 0.0f, 1e-5f);
  const SafeWaypoint& behind = s.waypoints[1];
  EXPECT_NEAR(behind.forward_m, -1.0f, 1e-5f);
  EXPECT_NEAR(behind.left_m, 0.0f, 1e-5f);
  // Row 30 is 90 deg clockwise: to the right.
  Heatmap right;
  right.at(30, 7) = 1.0f;
  const SafeWaypoint r = ProposeSafeWaypoints(right, nullptr).waypoints.at(0);
  EXPECT_NEAR(r.forward_m, 0.0f, 1e-5f);
  EXPECT_NEAR(r.left_m, -2.0f, 1e-5f);
}

// Two colliding forward steps that gain 0.05 m together: the stall detector's rule (a).
LegAction Stall(SafetyLayer& layer) {
  EXPECT_EQ(layer.ReportForwardStep(true, 2.0f, 1.98f), LegAction::kKeepGoing);
  return layer.ReportForwardStep(true, 1.98f, 1.95f);
}

TEST(SafetyLayer, ReselectsTheNextBestNeverAFailedOneThenReplans) {
  SafetyLayer layer;
  const PolarGrid wall = WallAhead();
  ASSERT_EQ(layer.Propose(TwoBumps(), &wall).waypoints.size(), 4u);
  layer.StartLeg(1, {0.1f, 0.6f, 0.3f, 0.2f});
  EXPECT_EQ(layer.ReportForwardStep(false, 2.0f, 1.75f), LegAction::kKeepGoing);
  EXPECT_EQ(Stall(layer), LegAction::kNewWaypoint);
  EXPECT_EQ(layer.current_waypoint(), 2);
  EXPECT_EQ(Stall(layer), LegAction::kNewWaypoint);
  EXPECT_EQ(layer.current_waypoint(), 3);
  EXPECT_EQ(layer.ReportFailure(), LegAction::kNewWaypoint);  // 3 re-selections: the limit
  EXPECT_EQ(layer.current_waypoint(), 0);
  EXPECT_EQ(Stall(layer), LegAction::kReplan);
  EXPECT_EQ(layer.current_waypoint(), -1);
  EXPECT_EQ(layer.stalls(), 3);
  EXPECT_EQ(layer.reselections(), 3);
  // A new planning step may try every waypoint again.
  layer.Propose(TwoBumps(), &wall);
  layer.StartLeg(1, {0.1f, 0.6f, 0.3f, 0.2f});
  EXPECT_EQ(Stall(layer), LegAction::kNewWaypoint);
  EXPECT_EQ(layer.current_waypoint(), 2);
  EXPECT_NEAR(layer.occupied_proportion(), 21.0 * 8 / 1440, 1e-6);
  EXPECT_EQ(layer.masked_steps(), 2);
}

TEST(SafetyLayer, WithEverythingOffItIsTheAgentWithoutSafeVln) {
  SafetyLayerConfig c;
  c.use_mask = false;
  c.reselect = false;
  SafetyLayer layer(c);
  const PolarGrid wall = WallAhead();
  const SafeWaypointSet& s = layer.Propose(TwoBumps(), &wall);
  EXPECT_TRUE(HasPick(s, 0, 10));      // H's own picks
  EXPECT_EQ(layer.masked_steps(), 1);  // p_o is still measured
  layer.StartLeg(0, std::vector<float>(s.waypoints.size(), 0.0f));
  EXPECT_EQ(Stall(layer), LegAction::kKeepGoing);  // counted, ignored
  EXPECT_EQ(layer.stalls(), 1);
  EXPECT_EQ(layer.current_waypoint(), 0);
  EXPECT_EQ(layer.ReportFailure(), LegAction::kReplan);
  EXPECT_EQ(layer.reselections(), 0);
}

TEST(SafetyLayer, RejectsBadConfig) {
  SafetyLayerConfig c;
  c.max_reselections_per_step = -1;
  EXPECT_THROW(SafetyLayer{c}, ConfigError);
  c = SafetyLayerConfig();
  c.waypoints.delta = NAN;
  EXPECT_THROW(SafetyLayer{c}, ConfigError);
}

}  // namespace
}  // namespace safevln
