#include "safevln/safety/depth_mask.h"

#include <gtest/gtest.h>

#include "safevln/core/error.h"
#include "synthetic_depth.h"

namespace safevln {
namespace {

int FirstOccupied(const PolarGrid& m, int row) {
  for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
    if (m.at(row, d) != 0.0f) return d;
  }
  return PolarGrid::kNumRanges;
}

// Room of 3.2 x 3.0 m with the camera at the origin: walls 1.6 m ahead (-z), 1.4 m behind,
// 2.0 m right (+x), 1.2 m left. Column d is occupied from the first (d + 1) * 0.25 >= range.
TEST(DepthMask, WallsOfABoxRoomMaskFromTheirDistance) {
  const testing::BoxScene room{Aabb::Of(-1.2f, 0.0f, -1.6f, 2.0f, 2.6f, 1.4f), {}};
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  const auto views = testing::RenderPanorama(room, Vec3f(0.0f, 1.0f, 0.0f), 0.0f, g, 64, 64);
  const DepthMask sensor(g, 64, 64);
  const PolarGrid m = sensor.Mask(views);
  EXPECT_EQ(FirstOccupied(m, 0), 6);   // ahead 1.6 m: 1.75 is the first column beyond
  EXPECT_EQ(FirstOccupied(m, 60), 5);  // behind 1.4 m: 1.5
  EXPECT_EQ(FirstOccupied(m, 90), 4);  // left (90 deg CCW = 270 deg clockwise) 1.2 m: 1.25
  for (float v : m.data) EXPECT_TRUE(v == 0.0f || v == -1.0f);
}

TEST(DepthMask, NeedsOneLidarAndMatchingBeams) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  DepthMaskConfig c;
  c.use_2d = false;
  EXPECT_THROW(DepthMask(g, 32, 32, c), ConfigError);
  c = DepthMaskConfig();
  c.use_3d = true;
  c.lidar3d.num_beams = 720;
  EXPECT_THROW(DepthMask(g, 32, 32, c), ConfigError);
}

}  // namespace
}  // namespace safevln
