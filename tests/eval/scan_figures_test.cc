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
  const ImageU8 left = DrawScanWaypoints(hits_only);
  const int w = left.width, h = left.height;
  // The hit at (forward 0, left 2 m) lands 100 px left of the centre at 0.02 m per pixel.
  EXPECT_LT(MeanBrightness(left, w / 2 - 104, w / 2 - 96, h / 2 - 4, h / 2 + 4), 250.0);
  EXPECT_DOUBLE_EQ(MeanBrightness(left, w / 2 + 96, w / 2 + 104, h / 2 - 4, h / 2 + 4), 255.0);
  scan.ranges = {2.0f, INFINITY};  // now the hit is straight ahead: above the centre
  hits_only.hits = ScanHitPoints(scan);
  const ImageU8 ahead = DrawScanWaypoints(hits_only);
  EXPECT_LT(MeanBrightness(ahead, w / 2 - 4, w / 2 + 4, h / 2 - 104, h / 2 - 96), 250.0);
  EXPECT_DOUBLE_EQ(MeanBrightness(ahead, w / 2 - 4, w / 2 + 4, h / 2 + 96, h / 2 + 104), 255.0);
}

TEST(ScanFigures, LogMapPutsWorldPlusYAtTheTop) {
  LoggedWaypoints low, high;
  low.pose = {0.0, 0.0, 0.0};
  high.pose = {0.0, 10.0, 0.0};
  high.hits_world = {Vec2f(5.0f, 10.0f)};  // a hit up and to the right
  const ImageU8 img = DrawLogMap({low, high}, 0.05f);
  // Extent 5 x 10 m plus 0.5 m borders: 120 x 220 px. The hit is 10 px from the top and right.
  ASSERT_EQ(img.width, 120);
  ASSERT_EQ(img.height, 220);
  EXPECT_LT(img.at(110, 10, 0), 200);
  // A huge extent is drawn coarser instead of allocating a giant image.
  high.pose = {0.0, 1e5, 0.0};
  const ImageU8 coarse = DrawLogMap({low, high}, 0.05f, 1000);
  EXPECT_LE(std::max(coarse.width, coarse.height), 1001);
}

}  // namespace
}  // namespace safevln
