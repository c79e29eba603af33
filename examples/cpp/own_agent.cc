// Safe-VLN in your own agent: your predictor's heatmap and your LiDAR scan in, safe waypoints
// out; your robot's step feedback in, a re-selected waypoint out. Build: part of the project
// (build/bin/own_agent). Replace the three "yours" functions with your agent and robot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safety_layer.h"

using namespace safevln;

// Yours: a 360 deg LiDAR, 0.25 deg beams. Here a wall 1.2 m ahead, open elsewhere.
LaserScan YourScan() {
  LaserScan scan;
  scan.angle_min = static_cast<float>(-M_PI);
  scan.angle_increment = static_cast<float>(M_PI / 720);
  scan.range_max = 5.0f;
  for (int i = 0; i < 1440; ++i) {
    const double angle = scan.AngleOf(i);  // CCW from the heading
    const bool ahead = std::fabs(angle) < M_PI / 4;
    scan.ranges.push_back(ahead ? static_cast<float>(1.2 / std::cos(angle)) : INFINITY);
  }
  return scan;
}

// Yours: the waypoint predictor's probability map (120 headings x 12 ranges; row a is a * 3 deg
// clockwise, column d is (d + 1) * 0.25 m). Here three soft peaks: 2.5 m straight ahead
// (behind the wall), 1.5 m to the left and 2 m to the right.
Heatmap YourHeatmap() {
  const struct {
    int row, column;
    float weight;
  } peaks[] = {{0, 9, 0.08f}, {90, 5, 0.05f}, {30, 7, 0.04f}};
  Heatmap h;
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      float v = 1.0f;
      for (const auto& p : peaks) {
        const int da = std::min((a - p.row + 120) % 120, (p.row - a + 120) % 120);
        v += p.weight * std::exp(-0.5f * (da * da / 9.0f + (d - p.column) * (d - p.column)));
      }
      h.at(a, d) = v;
    }
  }
  const float sum = h.Sum();
  for (float& v : h.data) v /= sum;
  return h;
}

// Yours: the planner's score for each waypoint (here: the fused heatmap value).
std::vector<float> YourPlannerScores(const SafeWaypointSet& set) {
  std::vector<float> scores;
  for (const SafeWaypoint& w : set.waypoints) scores.push_back(w.score);
  return scores;
}

int main() {
  SafetyLayer layer;  // occupancy mask + re-selection with the paper's settings
  const PolarGrid mask = OccupancyMask(YourScan());
  const SafeWaypointSet& set = layer.Propose(YourHeatmap(), &mask);
  for (size_t k = 0; k < set.waypoints.size(); ++k) {
    const SafeWaypoint& w = set.waypoints[k];
    std::printf("waypoint %zu: %.2f m forward, %.2f m left, in the wall: %s\n", k, w.forward_m,
                w.left_m, w.in_mask ? "yes" : "no");
  }
  const std::vector<float> scores = YourPlannerScores(set);
  int best = 0;
  for (size_t k = 1; k < scores.size(); ++k) best = scores[k] > scores[best] ? k : best;
  layer.StartLeg(best, scores);
  std::printf("walking to waypoint %d\n", best);
  // Yours: the robot's forward steps. Here something unseen blocks it after 0.5 m.
  float distance_m = 1.5f;
  for (int step = 0; step < 8; ++step) {
    const bool collided = step >= 2;
    const float after_m = collided ? distance_m - 0.01f : distance_m - 0.25f;
    const LegAction action = layer.ReportForwardStep(collided, distance_m, after_m);
    distance_m = after_m;
    if (action == LegAction::kNewWaypoint) {
      std::printf("stalled after %d steps: re-selected waypoint %d\n", step + 1,
                  layer.current_waypoint());
      break;
    }
    if (action == LegAction::kReplan) std::printf("stalled: plan again\n");
  }
  std::printf("occupied proportion p_o = %.3f\n", layer.occupied_proportion());
  return 0;
}
