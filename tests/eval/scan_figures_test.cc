#include "safevln/eval/scan_figures.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/core/math.h"

namespace safevln {
namespace {

// Mean brightness of a rectangle [x0, x1) x [y0, y1) of an RGB image.
double MeanBrightness(const ImageU8& img, int x0, int x1, int y0, int y1) {
  double sum = 0.0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) sum += img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2);
  }
  return sum / (3.0 * (x1 - x0) * (y1 - y0));
}

TEST(ScanFigures, AHitToTheLeftIsDrawnLeftOfTheRobotAndAheadIsUp) {
  LaserScan scan;  // one beam 90 deg to the left (CCW), one straight ahead
  scan.angle_min = 0.0f;
  scan.angle_increment = static_cast<float>(kPi / 2);
  scan.range_min = 0.1f;
  scan.range_max = 10.0f;
  scan.ranges = {INFINITY, 2.0f};
  ScanWaypoints hits_only;
  hits_only.hits = ScanHitPoints(scan);
  const ImageU8 left = DrawScanWaypoints(hits_only).image;
  const int w = left.width, h = left.height;
  // The hit at (forward 0, left 2 m) lands 100 px left of the centre at 0.02 m per pixel.
  EXPECT_LT(MeanBrightness(left, w / 2 - 104, w / 2 - 96, h / 2 - 4, h / 2 + 4), 250.0);
  EXPECT_DOUBLE_EQ(MeanBrightness(left, w / 2 + 96, w / 2 + 104, h / 2 - 4, h / 2 + 4), 255.0);
  scan.ranges = {2.0f, INFINITY};  // now the hit is straight ahead: above the centre
  hits_only.hits = ScanHitPoints(scan);
  const ImageU8 ahead = DrawScanWaypoints(hits_only).image;
  EXPECT_LT(MeanBrightness(ahead, w / 2 - 4, w / 2 + 4, h / 2 - 104, h / 2 - 96), 250.0);
  EXPECT_DOUBLE_EQ(MeanBrightness(ahead, w / 2 - 4, w / 2 + 4, h / 2 + 96, h / 2 + 104), 255.0);
}

TEST(ScanFigures, LogMapPutsWorldPlusYAtTheTop) {
  LoggedWaypoints low, high;
  low.pose = {0.0, 0.0, 0.0};
  high.pose = {0.0, 10.0, 0.0};
  high.hits_world = {Vec2f(5.0f, 10.0f)};  // a hit up and to the right
  const ImageU8 img = DrawLogMap({low, high}, 0.05f).image;
  // Extent 5 x 10 m plus 0.5 m borders: 120 x 220 px. The hit is 10 px from the top and right.
  ASSERT_EQ(img.width, 120);
  ASSERT_EQ(img.height, 220);
  EXPECT_LT(img.at(110, 10, 0), 200);
  // A huge extent is drawn coarser instead of allocating a giant image.
  high.pose = {0.0, 1e5, 0.0};
  const ImageU8 coarse = DrawLogMap({low, high}, 0.05f, 1000).image;
  EXPECT_LE(std::max(coarse.width, coarse.height), 1001);
}

LoggedWaypoints At(double x, double y) {
  LoggedWaypoints s;
  s.pose = {x, y, 0.0};
  return s;
}

TEST(ScanFigures, TrajectoryBreaksAtPoseJumpsOnly) {
  // Steps of 0.5 m, then a 3 m jump, then 0.9 m: two pieces, none across the jump.
  const std::vector<LoggedWaypoints> log = {At(0, 0), At(0.5, 0), At(1, 0), At(4, 0), At(4, 0.9)};
  const auto pieces = TrajectoryPieces(log, 1.0);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].size(), 3u);
  EXPECT_EQ(pieces[1].size(), 2u);
  for (const auto& piece : pieces) {
    for (size_t i = 1; i < piece.size(); ++i) EXPECT_LE((piece[i] - piece[i - 1]).norm(), 1.0f);
  }
  EXPECT_EQ(TrajectoryPieces(log, 5.0).size(), 1u);
}

TEST(ScanFigures, LogMapLeavesTheGapOfAJumpEmpty) {
  // Two stretches along y = 0 with a 4 m jump between x = 1 and x = 5.
  const std::vector<LoggedWaypoints> log = {At(0, 0), At(0.5, 0), At(1, 0),
                                            At(5, 0), At(5.5, 0), At(6, 0)};
  const TopDownMap map = DrawLogMap(log, 0.05f);
  const int y = static_cast<int>(map.ToPixel(Vec3f(3, 0, 0)).y());
  auto blue = [&](double x_m) {
    const int x = static_cast<int>(map.ToPixel(Vec3f(static_cast<float>(x_m), 0, 0)).x());
    return map.image.at(x, y, 2) > 150 && map.image.at(x, y, 0) < 100;
  };
  EXPECT_TRUE(blue(0.5));
  EXPECT_TRUE(blue(5.5));
  EXPECT_FALSE(blue(3.0));  // inside the jump
}

TEST(ScanFigures, LogMapFigureHasAxesAndCountsTheJumps) {
  const std::vector<LoggedWaypoints> log = {At(0, 0), At(0.5, 0), At(5, 0), At(5.5, 1.5)};
  const std::string svg = LogMapFigure(log, "t").Svg();
  for (const char* s :
       {">x (m)<", ">y (m)<", "not drawn across pose jumps (steps &gt; 2 m): 1<", " m</text>"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace safevln
