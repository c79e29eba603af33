#include "safevln/sensors/depth_lidar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/math.h"
#include "safevln/safety/occupancy_mask.h"
#include "synthetic_depth.h"

namespace safevln {
namespace {

using testing::AnalyticRange;
using testing::BoxScene;
using testing::RenderPanorama;

constexpr double kDeg = kPi / 180.0;

// Room of 3.2 x 3.0 m, agent off-centre so that all four wall distances differ:
// ahead (-z) 1.6 m, behind 1.4 m, right (+x) 2.0 m, left 1.2 m.
BoxScene SmallRoom() { return {Aabb::Of(-1.2f, 0.0f, -1.6f, 2.0f, 2.6f, 1.4f), {}}; }

// Angular distance (rad) from CCW beam angle phi to the nearest vertical room edge.
double DistanceToCorner(const BoxScene& s, const Vec3f& cam, float yaw, double phi) {
  double best = 1e9;
  for (float x : {s.room.min.x(), s.room.max.x()}) {
    for (float z : {s.room.min.z(), s.room.max.z()}) {
      const double corner = std::atan2(-(x - cam.x()), -(z - cam.z())) - yaw;
      best = std::min(best, std::fabs(WrapAngle(corner - phi)));
    }
  }
  return best;
}

// Every beam against the analytic wall distance. Inverse depth is affine in image coordinates
// on a plane and the LiDAR interpolates inverse depth, so on a single wall the only error is
// float rounding (normalised depth has ~1e-7 relative precision: < 1e-5 m here); we allow
// 1e-4 m. Within 1 deg of a room corner the 2 x 2 stencil (at most one pixel, <= 0.45 deg, to
// either side) can straddle two walls; inverse depth is then the maximum of two affine
// functions, which linear interpolation over-estimates, so the range may only come out SHORT,
// by at most |slope difference| / 4 of a pixel (about 1.5 cm for these distances).
void ExpectAnalyticWalls(const BoxScene& room, const Vec3f& cam, float yaw, int w, int h,
                         const PanoramaGeometry& geometry) {
  const auto views = RenderPanorama(room, cam, yaw, geometry, w, h);
  const LaserScan scan = SimulateLidar2D(views, geometry);
  ASSERT_EQ(scan.ranges.size(), 1440u);
  EXPECT_FLOAT_EQ(scan.angle_increment, static_cast<float>(0.25 * kDeg));
  int checked = 0;
  double max_err = 0.0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double phi = scan.AngleOf(i);
    const float expected = AnalyticRange(room, cam, yaw, phi);
    const float r = scan.ranges[i];
    if (expected > 3.0f + 1e-3f) {
      EXPECT_TRUE(std::isinf(r)) << "beam " << i << " expected no return, got " << r;
    } else if (expected < 3.0f - 1e-3f) {
      if (DistanceToCorner(room, cam, yaw, phi) < 1.0 * kDeg) {
        EXPECT_LE(r, expected + 1e-4f) << "beam " << i;
        EXPECT_GE(r, expected - 0.02f) << "beam " << i;
      } else {
        EXPECT_NEAR(r, expected, 1e-4f) << "beam " << i;
        max_err = std::max(max_err, std::fabs(static_cast<double>(r) - expected));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1300);
  ::testing::Test::RecordProperty("max_error_m", std::to_string(max_err));
}

TEST(SimulateLidar2D, BoxRoomMatchesAnalyticWallDistancesAtEveryBeam) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  ExpectAnalyticWalls(SmallRoom(), Vec3f(0.0f, 1.0f, 0.0f), 0.0f, 256, 256, g);
  ExpectAnalyticWalls(SmallRoom(), Vec3f(0.3f, 1.0f, -0.2f), 0.3f, 256, 256, g);
}

TEST(SimulateLidar2D, OddImageSizeAndNonStandardRig) {
  // Odd H puts the horizontal plane on the centre row; the rig here runs CCW with 8 views.
  PanoramaGeometry g;
  g.hfov_rad = static_cast<float>(60.0 * kDeg);
  for (int i = 0; i < 8; ++i) g.view_yaw_rad.push_back(static_cast<float>(i * 45.0 * kDeg));
  ExpectAnalyticWalls(SmallRoom(), Vec3f(0.1f, 1.2f, 0.1f), -0.7f, 255, 201, g);
}

TEST(SimulateLidar2D, LongRoomBeyondMaxRangeIsNoReturnUnlessRangeRaised) {
  const BoxScene room{Aabb::Of(-4.0f, 0.0f, -5.0f, 4.0f, 2.6f, 5.0f), {}};
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  const auto views = RenderPanorama(room, Vec3f(0.0f, 1.0f, 0.0f), 0.0f, g, 128, 128);
  const LaserScan near = SimulateLidar2D(views, g);
  for (float r : near.ranges) EXPECT_TRUE(std::isinf(r));
  Lidar2DConfig far;
  far.max_range_m = 6.0f;
  const LaserScan scan = SimulateLidar2D(views, g, far);
  EXPECT_NEAR(scan.ranges[0], 5.0f, 1e-4f);    // ahead
  EXPECT_NEAR(scan.ranges[360], 4.0f, 1e-4f);  // CCW 90 deg = left (-x)
}

TEST(SimulateLidar2D, ConstantZDepthGivesZOverCosAzimuth) {
  // z = 2 m at every pixel: the horizontal range of a beam at azimuth az inside its view is
  // 2 / cos(az), with az at most 15 deg for the 30 deg rig.
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  std::vector<ImageF> views(12, ImageF(64, 64, 1, 0.2f));
  const LaserScan scan = SimulateLidar2D(views, g);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double az = std::remainder(scan.AngleOf(i), 30.0 * kDeg);
    EXPECT_NEAR(scan.ranges[i], 2.0 / std::cos(az), 1e-5) << i;
  }
  std::vector<ImageF> empty(12, ImageF(64, 64, 1, 0.0f));
  for (float r : SimulateLidar2D(empty, g).ranges) EXPECT_TRUE(std::isinf(r));
}

// Coffee table 0.45 m high in front of a LiDAR at 1.0 m. The lowest ray of the 22.5 deg fan
// (-11.25 deg) drops to 0.45 m at 0.55 / tan(11.25 deg) = 2.765 m, so the table top is inside
// the 3-D LiDAR's fan only from 2.765 m on: the table must be FAR enough (and within the 3 m
// range). Table top from 2.5 to 3.4 m: the near edge (elevation -12.4 deg) is below the fan,
// the top surface is seen from 2.765 m.
BoxScene TableRoom(float near_z, float far_z) {
  return {Aabb::Of(-2.0f, 0.0f, -4.5f, 2.0f, 2.6f, 4.0f),
          {Aabb::Of(-0.4f, 0.0f, -far_z, 0.4f, 0.45f, -near_z)}};
}

TEST(SimulateLidar, CoffeeTableInvisibleIn2DVisibleIn3DAtOneMetre) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  const auto views = RenderPanorama(TableRoom(2.5f, 3.4f), Vec3f(0, 1.0f, 0), 0.0f, g, 256, 256);
  const double fan_edge = 0.55 / std::tan(11.25 * kDeg);
  ASSERT_NEAR(fan_edge, 2.765, 1e-3);

  const LaserScan s2 = SimulateLidar2D(views, g);
  for (int i = -20; i <= 20; ++i) EXPECT_TRUE(std::isinf(s2.ranges[(i + 1440) % 1440])) << i;
  const PolarGrid m2 = OccupancyMask(s2);
  for (int d = 0; d < 12; ++d) EXPECT_EQ(m2.at(0, d), 0.0f);

  // Dense: the lowest pixel row inside the fan is at most one row (0.45 deg) above -11.25 deg,
  // which moves the table-top hit out by at most 0.55 / sin^2(11.25 deg) * 0.0078 = 0.11 m.
  const LaserScan dense = SimulateLidar3D(views, g);
  Lidar3DConfig channels;
  channels.num_channels = 16;
  const LaserScan c16 = SimulateLidar3D(views, g, channels);
  for (int i = -20; i <= 20; ++i) {
    const size_t b = (i + 1440) % 1440;
    EXPECT_GE(dense.ranges[b], fan_edge - 1e-3) << i;
    EXPECT_LE(dense.ranges[b], fan_edge + 0.12) << i;
    // The lowest channel is exactly at -11.25 deg (true elevation, so the drop distance does
    // not depend on the azimuth) and the table top is a plane.
    EXPECT_NEAR(c16.ranges[b], fan_edge, 2e-3) << i;
  }
  for (const LaserScan* s : {&dense, &c16}) {
    const PolarGrid m3 = OccupancyMask(*s);
    for (int d = 0; d < 11; ++d) EXPECT_EQ(m3.at(0, d), 0.0f) << d;  // 2.75 m < 2.765 m
    EXPECT_EQ(m3.at(0, 11), -1.0f);
    const PolarGrid fused = FuseMasks(m2, m3);
    EXPECT_EQ(fused.at(0, 11), -1.0f);
  }
}

TEST(SimulateLidar, CoffeeTableNearerThanTheFanEdgeIsMissedByBoth) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  const auto views = RenderPanorama(TableRoom(1.5f, 2.4f), Vec3f(0, 1.0f, 0), 0.0f, g, 256, 256);
  const LaserScan dense = SimulateLidar3D(views, g);
  for (int i = -10; i <= 10; ++i) EXPECT_TRUE(std::isinf(dense.ranges[(i + 1440) % 1440])) << i;
}

// Wall cabinet 1.3 .. 2.0 m high, 0.4 m deep, hung on the wall 1.6 m ahead.
BoxScene CabinetRoom() {
  return {Aabb::Of(-2.0f, 0.0f, -1.6f, 2.0f, 2.6f, 3.0f),
          {Aabb::Of(-0.5f, 1.3f, -1.6f, 0.5f, 2.0f, -1.2f)}};
}

TEST(SimulateLidar2D, WallCabinetSeenAtOneAndAHalfMetresNotAtOne) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12();
  const auto high = RenderPanorama(CabinetRoom(), Vec3f(0, 1.5f, 0), 0.0f, g, 256, 256);
  const auto low = RenderPanorama(CabinetRoom(), Vec3f(0, 1.0f, 0), 0.0f, g, 256, 256);
  const LaserScan s_high = SimulateLidar2D(high, g);
  const LaserScan s_low = SimulateLidar2D(low, g);
  EXPECT_NEAR(s_high.ranges[0], 1.2f, 1e-4f);
  EXPECT_NEAR(s_low.ranges[0], 1.6f, 1e-4f);
  // Masks: (d + 1) * 0.25 >= 1.2 from d = 4; >= 1.6 from d = 6.
  const PolarGrid m_high = OccupancyMask(s_high), m_low = OccupancyMask(s_low);
  for (int d = 0; d < 12; ++d) {
    EXPECT_EQ(m_high.at(0, d), d >= 4 ? -1.0f : 0.0f) << d;
    EXPECT_EQ(m_low.at(0, d), d >= 6 ? -1.0f : 0.0f) << d;
  }
  // The 3-D fan at 1.0 m reaches the cabinet's underside (0.3 m up) from 0.3 / tan(11.25 deg)
  // = 1.508 m, in front of the wall.
  const LaserScan s3 = SimulateLidar3D(low, g);
  EXPECT_GE(s3.ranges[0], 1.5f);
  EXPECT_LT(s3.ranges[0], 1.6f - 1e-3f);
}

TEST(SimulateLidar2D, MaskOfWallAtOnePointSixAheadAndAsymmetricSides) {
  // Ahead 1.6 -> occupied from column 6 (1.75 m; column 5 is 1.5 m < 1.6 m). Clockwise rows:
  // row 30 = right (+x, 2.0 m) from column 7, row 60 = behind (1.4 m) from column 5,
  // row 90 = left (1.2 m) from column 4.
  const PanoramaGeometry g = PanoramaGeometry::Standard12();
  const auto views = RenderPanorama(SmallRoom(), Vec3f(0, 1.0f, 0), 0.0f, g, 256, 256);
  const PolarGrid m = OccupancyMask(SimulateLidar2D(views, g));
  const int first[4][2] = {{0, 6}, {30, 7}, {60, 5}, {90, 4}};
  for (const auto& rf : first) {
    for (int d = 0; d < 12; ++d) {
      EXPECT_EQ(m.at(rf[0], d), d >= rf[1] ? -1.0f : 0.0f) << "row " << rf[0] << " col " << d;
    }
  }
}

TEST(SimulateLidar3D, ChannelsAreEvenlySpreadOverTheFov) {
  // Constant z-depth: every channel sees z, so the 3-D range equals the 2-D one.
  const PanoramaGeometry g = PanoramaGeometry::Standard12();
  std::vector<ImageF> views(12, ImageF(96, 96, 1, 0.25f));
  Lidar3DConfig c;
  c.num_channels = 16;
  const LaserScan a = SimulateLidar3D(views, g, c), b = SimulateLidar2D(views, g);
  for (size_t i = 0; i < a.ranges.size(); ++i) EXPECT_NEAR(a.ranges[i], b.ranges[i], 1e-5);
}

TEST(SimulateLidar, ConfigValidation) {
  Lidar2DConfig c2;
  c2.max_range_m = 0.0f;
  EXPECT_THROW(c2.Validate(), ConfigError);
  Lidar3DConfig c3;
  c3.num_channels = -1;
  EXPECT_THROW(c3.Validate(), ConfigError);
  PanoramaGeometry g;
  EXPECT_THROW(g.Validate(), ConfigError);
  const PanoramaGeometry s = PanoramaGeometry::Standard12(1.5f);
  ASSERT_EQ(s.view_yaw_rad.size(), 12u);
  EXPECT_NEAR(s.view_yaw_rad[1], -30.0 * kDeg, 1e-6);
  EXPECT_NEAR(s.hfov_rad, 90.0 * kDeg, 1e-6);
  EXPECT_FLOAT_EQ(s.camera_height_m, 1.5f);
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

TEST(DepthLidar, ReusedBeamTableMatchesOneShotScans) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12();
  const DepthLidar lidar(g, 128, 96);
  EXPECT_EQ(lidar.num_beams(), 1440);
  for (float yaw : {0.0f, 1.1f}) {
    const auto views = testing::RenderPanorama(CabinetRoom(), Vec3f(0, 1.5f, 0), yaw, g, 128, 96);
    EXPECT_EQ(lidar.Scan2D(views).ranges, SimulateLidar2D(views, g).ranges);
    EXPECT_EQ(lidar.Scan3D(views).ranges, SimulateLidar3D(views, g).ranges);
  }
}

}  // namespace
}  // namespace safevln
