#include "safevln/eval/scan_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "safevln/eval/topdown.h"

namespace safevln {
namespace {

constexpr uint8_t kHit[3] = {0, 0, 0};
constexpr uint8_t kWallGrey[3] = {120, 120, 120};
constexpr uint8_t kFree[3] = {40, 170, 60};
constexpr uint8_t kInMask[3] = {240, 140, 0};
constexpr uint8_t kRobot[3] = {30, 80, 220};

// Agent frame (x forward, y left) -> the picture's plane (forward up, left to the left).
Vec3f AgentToPicture(float forward_m, float left_m) { return Vec3f(-left_m, 0.0f, -forward_m); }
// World frame (x right, y up) -> the picture's plane.
Vec3f WorldToPicture(const Vec2f& p) { return Vec3f(p.x(), 0.0f, -p.y()); }

TopDownMap BlankMap(float half_width_m, float metres_per_pixel) {
  const int size = static_cast<int>(std::ceil(2.0f * half_width_m / metres_per_pixel));
  TopDownMap map;
  map.image = ImageU8(size, size, 3, 255);
  map.x0 = -half_width_m;
  map.z0 = -half_width_m;
  map.metres_per_pixel = metres_per_pixel;
  return map;
}

void ShadeMaskedCells(const ScanWaypoints& proposal, TopDownMap* map) {
  const float max_m = PolarGrid::RangeOfColumn(PolarGrid::kNumRanges - 1) + 0.125f;
  for (int y = 0; y < map->image.height; ++y) {
    for (int x = 0; x < map->image.width; ++x) {
      const float left = -(map->x0 + (x + 0.5f) * map->metres_per_pixel);
      const float forward = -(map->z0 + (y + 0.5f) * map->metres_per_pixel);
      const float r = std::hypot(forward, left);
      if (r < 0.125f || r >= max_m) continue;
      const int row = HeadingRowOfClockwiseAngle(-std::atan2(left, forward));
      const int col = std::clamp(static_cast<int>(std::lround(r / PolarGrid::kRangeStepM)) - 1, 0,
                                 PolarGrid::kNumRanges - 1);
      if (proposal.mask.at(row, col) >= 0.0f) continue;
      map->image.at(x, y, 0) = 250;
      map->image.at(x, y, 1) = 200;
      map->image.at(x, y, 2) = 200;
    }
  }
}

}  // namespace

TopDownMap DrawScanWaypoints(const ScanWaypoints& proposal, float metres_per_pixel) {
  TopDownMap map = BlankMap(3.5f, metres_per_pixel);
  ShadeMaskedCells(proposal, &map);
  for (const Vec2f& h : proposal.hits) {
    DrawDisc(map, AgentToPicture(h.x(), h.y()), 1.5f, kHit);
  }
  for (const ScanWaypoint& w : proposal.waypoints) {
    DrawPolyline(map, {AgentToPicture(0, 0), AgentToPicture(w.forward_m, w.left_m)},
                 w.in_mask ? kInMask : kFree, 1);
    DrawDisc(map, AgentToPicture(w.forward_m, w.left_m), 6.0f, w.in_mask ? kInMask : kFree);
  }
  DrawDisc(map, AgentToPicture(0, 0), 5.0f, kRobot);
  DrawPolyline(map, {AgentToPicture(0, 0), AgentToPicture(0.3f, 0)}, kRobot, 3);
  return map;
}

Canvas ScanWaypointsFigure(const ScanWaypoints& proposal, const std::string& title) {
  // Picture x = -left = right of the robot; picture z = -forward.
  return MapFigure(DrawScanWaypoints(proposal), title, {"right of the robot (m)", 1.0f},
                   {"forward (m)", -1.0f},
                   {"black: scan hits; pink: occupied cells of the mask M; blue: robot, heading up",
                    "green discs: safe waypoints; orange: waypoints inside the mask"});
}

std::vector<std::vector<Vec2f>> TrajectoryPieces(const std::vector<LoggedWaypoints>& log,
                                                 double max_step_m) {
  std::vector<std::vector<Vec2f>> pieces;
  for (size_t i = 0; i < log.size(); ++i) {
    const Vec2f p(static_cast<float>(log[i].pose.x), static_cast<float>(log[i].pose.y));
    const bool jump = i > 0 && std::hypot(log[i].pose.x - log[i - 1].pose.x,
                                          log[i].pose.y - log[i - 1].pose.y) > max_step_m;
    if (pieces.empty() || jump) pieces.emplace_back();
    pieces.back().push_back(p);
  }
  return pieces;
}

TopDownMap DrawLogMap(const std::vector<LoggedWaypoints>& log, float metres_per_pixel,
                      int max_side_px) {
  float lo_x = std::numeric_limits<float>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  auto grow = [&](const Vec2f& p) {
    lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x());
    lo_y = std::min(lo_y, p.y()), hi_y = std::max(hi_y, p.y());
  };
  for (const LoggedWaypoints& s : log) {
    grow(Vec2f(s.pose.x, s.pose.y));
    for (const Vec2f& h : s.hits_world) grow(h);
    for (const Vec2f& w : s.waypoints_world) grow(w);
  }
  if (!(lo_x <= hi_x)) {
    TopDownMap empty;
    empty.image = ImageU8(1, 1, 3, 255);
    return empty;
  }
  constexpr float kBorderM = 0.5f;
  const float side_m = std::max(hi_x - lo_x, hi_y - lo_y) + 2 * kBorderM;
  metres_per_pixel = std::max(metres_per_pixel, side_m / static_cast<float>(max_side_px));
  TopDownMap map;
  map.metres_per_pixel = metres_per_pixel;
  map.x0 = lo_x - kBorderM;
  map.z0 = -hi_y - kBorderM;
  map.image =
      ImageU8(static_cast<int>(std::ceil((hi_x - lo_x + 2 * kBorderM) / metres_per_pixel)),
              static_cast<int>(std::ceil((hi_y - lo_y + 2 * kBorderM) / metres_per_pixel)), 3, 255);
  for (const LoggedWaypoints& s : log) {
    for (const Vec2f& h : s.hits_world) DrawDisc(map, WorldToPicture(h), 0.5f, kWallGrey);
  }
  for (const std::vector<Vec2f>& piece : TrajectoryPieces(log)) {
    std::vector<Vec3f> trajectory;
    for (const Vec2f& p : piece) trajectory.push_back(WorldToPicture(p));
    if (trajectory.size() == 1) DrawDisc(map, trajectory[0], 1.0f, kRobot);
    DrawPolyline(map, trajectory, kRobot, 2);
  }
  for (const LoggedWaypoints& s : log) {
    for (const Vec2f& w : s.waypoints_world) DrawDisc(map, WorldToPicture(w), 1.5f, kFree);
  }
  return map;
}

Canvas LogMapFigure(const std::vector<LoggedWaypoints>& log, const std::string& title,
                    float metres_per_pixel, int max_side_px) {
  char jumps[160];
  std::snprintf(jumps, sizeof(jumps),
                "blue: robot trajectory, not drawn across pose jumps (steps > %g m): %zu",
                kPoseJumpM, TrajectoryPieces(log).size() - (log.empty() ? 0 : 1));
  return MapFigure(DrawLogMap(log, metres_per_pixel, max_side_px), title, {"x (m)", 1.0f},
                   {"y (m)", -1.0f}, {"grey: scan hits; green: safe waypoints", jumps});
}

}  // namespace safevln
