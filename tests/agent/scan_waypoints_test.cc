#include "safevln/agent/scan_waypoints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "safevln/core/error.h"
#include "safevln/core/math.h"

namespace safevln {
namespace {

const std::string kIntelLog =
    std::string(SAFEVLN_SHARED_DATA) + "/lidar/carmen/intel-corrected.log.gz";

constexpr double kDeg = kPi / 180.0;

// A 360 deg scan of 1440 beams (the paper's 2-D LiDAR) with range(ccw angle) per beam.
LaserScan FullScan(const std::function<float(double)>& range_at) {
  LaserScan s;
  s.angle_min = static_cast<float>(-kPi);
  s.angle_increment = static_cast<float>(2.0 * kPi / 1440);
  s.range_min = 0.05f;
  s.range_max = 3.0f;
  for (int i = 0; i < 1440; ++i) s.ranges.push_back(range_at(s.AngleOf(i)));
  return s;
}

// The CCW angle of a beam wrapped to [0, 2 pi).
double Wrap(double a) { return std::fmod(std::fmod(a, 2 * kPi) + 2 * kPi, 2 * kPi); }

TEST(ScanWaypoints, TheOnlyOpeningToTheLeftGetsEveryWaypoint) {
  // Walls 0.6 m away everywhere except a 60 deg gap centred 90 deg to the LEFT (CCW), where the
  // 3 m scanner sees nothing.
  const LaserScan scan = FullScan([](double a) {
    const double w = Wrap(a);
    return (w > 60 * kDeg && w < 120 * kDeg) ? INFINITY : 0.6f;
  });
  const ScanWaypoints p = ProposeScanWaypoints(scan, {});
  ASSERT_FALSE(p.waypoints.empty());
  EXPECT_EQ(p.covered_rows, PolarGrid::kNumHeadings);
  for (const ScanWaypoint& w : p.waypoints) {
    // A row is open when its +-4 row window lies in the gap: headings 72..108 deg CCW (bins are
    // 3 deg wide, so up to 1.5 deg more). "No return" is free up to the scanner's 3 m, and the
    // geometric predictor stops 0.5 m short: 2.5 m. The 0.6 m walls leave 0.1 m < 0.5 m.
    const double direction_deg = std::atan2(w.left_m, w.forward_m) / kDeg;
    EXPECT_GE(direction_deg, 72.0 - 1.5);
    EXPECT_LE(direction_deg, 108.0 + 1.5);
    EXPECT_NEAR(Wrap(w.rel_heading_rad) / kDeg, direction_deg, 1e-3);
    EXPECT_FLOAT_EQ(w.distance_m, 2.5f);
    EXPECT_NEAR(std::hypot(w.forward_m, w.left_m), 2.5, 1e-5);
    EXPECT_FALSE(w.in_mask);
    // The nearest wall hits are the gap's edges, 0.6 m out at 60 and 120 deg.
    const double edge_deg = direction_deg < 90.0 ? 60.0 : 120.0;
    const Vec2f edge(0.6f * std::cos(edge_deg * kDeg), 0.6f * std::sin(edge_deg * kDeg));
    EXPECT_NEAR(w.clearance_m, (edge - Vec2f(w.forward_m, w.left_m)).norm(), 0.02);
  }
}

TEST(ScanWaypoints, RealScansGiveWaypointsExactlyWhenASectorIsOpen) {
  const std::vector<CarmenLaser> log = ReadCarmenLog(kIntelLog);
  const ScanWaypointConfig config;
  const int window = config.geometric.window_rows;
  const float needed_m = config.geometric.min_distance_m + config.geometric.margin_m;
  size_t open_scans = 0;
  for (const CarmenLaser& l : log) {
    const ScanWaypoints p = ProposeScanWaypoints(l.scan, config);
    const HeadingRanges r = BinScanByHeading(l.scan);
    bool any_open = false;
    for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
      bool open = true;
      for (int k = -window; k <= window; ++k) {
        const int row = (a + k + PolarGrid::kNumHeadings) % PolarGrid::kNumHeadings;
        open = open && r.covered[row] && r.range[row] >= needed_m;
      }
      any_open = any_open || open;
    }
    open_scans += any_open ? 1 : 0;
    ASSERT_EQ(!p.waypoints.empty(), any_open) << "line " << l.line;
    for (const ScanWaypoint& w : p.waypoints) {
      // The paper's mask invariant: strictly closer than what the scan saw in that heading.
      ASSERT_TRUE(r.covered[w.heading_bin]) << "line " << l.line;
      ASSERT_LT(w.distance_m, r.range[w.heading_bin]) << "line " << l.line;
      ASSERT_FALSE(w.in_mask) << "line " << l.line;
      // 180 deg scanner: nothing behind, and the open window keeps waypoints off its edges.
      ASSERT_GT(w.forward_m, 0.0f) << "line " << l.line;
      // NMS picks free cells of H*; only its last picks may come from a Gaussian tail.
      ASSERT_GT(w.score, 0.0f) << "line " << l.line;
      ASSERT_GT(w.clearance_m, 0.0f) << "line " << l.line;
    }
  }
  EXPECT_GT(open_scans, log.size() / 2);  // a lab with corridors: most views are open
}

TEST(ScanWaypoints, DeltaOneIsAHardMaskEvenWithTheClearanceMask) {
  ScanWaypointConfig config;
  config.mask.clearance_m = 0.25f;
  config.delta = 1.0f;
  for (const CarmenLaser& l : ReadCarmenLog(kIntelLog)) {
    // A 180 deg scanner leaves the back rows unmasked, so the fusion never falls back to H.
    for (const ScanWaypoint& w : ProposeScanWaypoints(l.scan, config).waypoints) {
      ASSERT_FALSE(w.in_mask) << "line " << l.line;
    }
  }
}

// With a clearance c, a waypoint outside the mask keeps at least c from EVERY hit of its scan
// (not only from each 3 deg row's nearest one), on every real scan and for clearances up to the
// robot's size.
TEST(ScanWaypoints, ClearanceHoldsAgainstEveryHitOfTheScan) {
  const std::vector<CarmenLaser> log = ReadCarmenLog(kIntelLog);
  for (const float c : {0.1f, 0.25f, 0.4f}) {
    ScanWaypointConfig config;
    config.mask.clearance_m = c;
    size_t checked = 0;
    for (const CarmenLaser& l : log) {
      for (const ScanWaypoint& w : ProposeScanWaypoints(l.scan, config).waypoints) {
        if (w.in_mask) continue;
        ++checked;
        ASSERT_GE(w.clearance_m, c) << "line " << l.line << " clearance " << c;
      }
    }
    EXPECT_GT(checked, log.size()) << c;  // the invariant is not vacuous
  }
}

// The NMS always makes up to 5 picks; the minimum score removes exactly the tail picks.
TEST(ScanWaypoints, MinimumScoreDropsExactlyTheTailPicks) {
  const std::vector<CarmenLaser> log = ReadCarmenLog(kIntelLog);
  ScanWaypointConfig keep_all;
  keep_all.min_score = 0.0f;
  const ScanWaypointConfig by_default;
  size_t tail = 0;
  for (const CarmenLaser& l : log) {
    const ScanWaypoints all = ProposeScanWaypoints(l.scan, keep_all);
    const ScanWaypoints kept = ProposeScanWaypoints(l.scan, by_default);
    std::vector<ScanWaypoint> expected;
    for (const ScanWaypoint& w : all.waypoints) {
      if (w.score >= by_default.min_score) expected.push_back(w);
    }
    tail += all.waypoints.size() - expected.size();
    ASSERT_EQ(kept.waypoints.size(), expected.size()) << "line " << l.line;
    ASSERT_EQ(kept.dropped_below_min_score,
              static_cast<int>(all.waypoints.size() - expected.size()));
    for (size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(kept.waypoints[k].heading_bin, expected[k].heading_bin);
      EXPECT_EQ(kept.waypoints[k].range_bin, expected[k].range_bin);
    }
  }
  EXPECT_GT(tail, 0u);  // the real log has such picks
}

TEST(ScanWaypoints, RejectsBadConfig) {
  ScanWaypointConfig config;
  config.delta = NAN;
  EXPECT_THROW(ProposeScanWaypoints(FullScan([](double) { return 1.0f; }), config), ConfigError);
  config.delta = 1e-4f;
  config.mask.clearance_m = -0.1f;
  EXPECT_THROW(config.Validate(), ConfigError);
}

TEST(ScanWaypoints, ToWorldRotatesCounterClockwiseAndTranslates) {
  const Pose2D sensor{1.0, 2.0, kPi / 2};  // at (1, 2), facing +y
  const Pose2D ahead = ToWorld(sensor, 1.0f, 0.0f);
  EXPECT_NEAR(ahead.x, 1.0, 1e-6);
  EXPECT_NEAR(ahead.y, 3.0, 1e-6);
  EXPECT_NEAR(ahead.theta, kPi / 2, 1e-6);
  // 3 rad + 90 deg leaves (-pi, pi] and wraps to 3 + pi / 2 - 2 pi.
  EXPECT_NEAR(ToWorld({0.0, 0.0, 3.0}, 0.0f, 1.0f).theta, 3.0 + kPi / 2 - 2 * kPi, 1e-6);
  const Pose2D left = ToWorld(sensor, 0.0f, 1.0f);  // left of +y is -x
  EXPECT_NEAR(left.x, 0.0, 1e-6);
  EXPECT_NEAR(left.y, 2.0, 1e-6);
  EXPECT_NEAR(std::abs(left.theta), kPi, 1e-6);  // pi and -pi are one heading
}

TEST(ScanWaypoints, HitPointsFollowTheBeamAngles) {
  LaserScan s;
  s.angle_min = static_cast<float>(-kPi / 2);
  s.angle_increment = static_cast<float>(kPi / 2);
  s.range_min = 0.1f;
  s.range_max = 10.0f;
  s.ranges = {2.0f, INFINITY, 1.0f};  // right: hit, ahead: no return, left: hit
  const std::vector<Vec2f> hits = ScanHitPoints(s);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].x(), 0.0f, 1e-6);
  EXPECT_NEAR(hits[0].y(), -2.0f, 1e-6);
  EXPECT_NEAR(hits[1].y(), 1.0f, 1e-6);
  // A sensor mounted 90 deg to the left of the agent: its "ahead" is the agent's left.
  EXPECT_NEAR(ScanHitPoints(s, static_cast<float>(kPi / 2))[0].x(), 2.0f, 1e-6);
}

}  // namespace
}  // namespace safevln
