// Integration of the real Embree renderer with the simulated LiDAR: ranges from rendered depth
// panoramas against analytic distances in a room built from Mesh::AddBox.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/mesh.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {
namespace {

constexpr double kDeg = kPi / 180.0;

// Interior x [-2, 2], z [-3.6, 3.6], walls 2.6 m tall (no ceiling). Optional furniture:
//  - a coffee table 0.45 m tall at x [-0.3, 0.3], z [-3.5, -2.92]: its front face is 2.92 m
//    straight ahead of the origin, inside the band 2.765 .. 3 m where a 3-D LiDAR at 1.0 m
//    with +-11.25 deg reaches down to 0.45 m (0.55 / tan(11.25 deg) = 2.765 m);
//  - a wall cabinet from 1.3 m to 2.0 m at x [1.6, 2.0], z [-0.5, 0.5] on the +x wall.
struct Room {
  std::vector<Aabb> solids;  // everything the horizontal beams can hit (floor excluded)
  Mesh mesh;

  explicit Room(bool table, bool cabinet) {
    const float t = 0.2f, h = 2.6f;
    solids = {Aabb::Of(-2 - t, 0, -3.6f - t, -2, h, 3.6f + t),
              Aabb::Of(2, 0, -3.6f - t, 2 + t, h, 3.6f + t),
              Aabb::Of(-2, 0, -3.6f - t, 2, h, -3.6f), Aabb::Of(-2, 0, 3.6f, 2, h, 3.6f + t)};
    if (table) solids.push_back(Aabb::Of(-0.3f, 0.0f, -3.5f, 0.3f, 0.45f, -2.92f));
    if (cabinet) solids.push_back(Aabb::Of(1.6f, 1.3f, -0.5f, 2.0f, 2.0f, 0.5f));
    const uint32_t mat = mesh.AddMaterial("grey", Vec3f(0.6f, 0.6f, 0.6f));
    mesh.AddBox(Aabb::Of(-2 - t, -0.1f, -3.6f - t, 2 + t, 0.0f, 3.6f + t), mat, TriangleLabel{});
    for (const Aabb& b : solids) mesh.AddBox(b, mat, TriangleLabel{});
  }

  // Horizontal distance along the beam at CCW angle phi (relative to yaw) from `eye` to the
  // first solid crossing the plane y = eye.y (2-D slab test); +inf when none. *face receives
  // an id of the face hit (solid and axis), -1 for none.
  float AnalyticRange(const Vec3f& eye, float yaw, double phi, int* face = nullptr) const {
    const Vec3f d = ForwardFromYaw(static_cast<float>(yaw + phi));
    float best = INFINITY;
    int best_face = -1;
    for (size_t k = 0; k < solids.size(); ++k) {
      const Aabb& b = solids[k];
      if (eye.y() < b.min.y() || eye.y() > b.max.y()) continue;
      float t0 = 0.0f, t1 = INFINITY;
      int entry_axis = -1;
      for (int axis : {0, 2}) {
        if (std::fabs(d[axis]) < 1e-9f) {
          if (eye[axis] < b.min[axis] || eye[axis] > b.max[axis]) t0 = INFINITY;
          continue;
        }
        float a = (b.min[axis] - eye[axis]) / d[axis], c = (b.max[axis] - eye[axis]) / d[axis];
        if (a > c) std::swap(a, c);
        if (a > t0) {
          t0 = a;
          entry_axis = axis;
        }
        t1 = std::min(t1, c);
      }
      if (t0 <= t1 && t0 < best) {
        best = t0;
        best_face = static_cast<int>(3 * k) + entry_axis;
      }
    }
    if (face != nullptr) *face = best_face;
    return best;
  }
};

std::vector<ImageF> Render(const Room& room, const Vec3f& feet, float yaw, float height) {
  const RayScene scene(room.mesh);
  PanoramaConfig cfg;
  cfg.camera_height_m = height;
  return RenderPanorama(scene, feet, yaw, cfg).depth;
}

// 2-D ranges against the analytic distances: exact on walls (inverse-depth interpolation is
// exact on planes), except within 1 deg of a vertical edge where the stencil may straddle two
// surfaces (range only short, by < 2 cm) or a depth discontinuity.
void ExpectAnalytic2D(const Room& room, const Vec3f& feet, float yaw, float height) {
  const LaserScan scan =
      SimulateLidar2D(Render(room, feet, yaw, height), PanoramaGeometry::Standard12(height));
  ASSERT_EQ(scan.ranges.size(), 1440u);
  const Vec3f eye = feet + Vec3f(0.0f, height, 0.0f);
  int exact = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double phi = scan.AngleOf(i);
    int face = 0, face_a = 0, face_b = 0;
    const float expected = room.AnalyticRange(eye, yaw, phi, &face);
    const float ra = room.AnalyticRange(eye, yaw, phi - kDeg, &face_a);
    const float rb = room.AnalyticRange(eye, yaw, phi + kDeg, &face_b);
    const float lo = std::min({expected, ra, rb}), hi = std::max({expected, ra, rb});
    const float r = scan.ranges[i];
    if (face != face_a || face != face_b) {  // within 1 deg of an edge
      if (std::isfinite(r)) {
        EXPECT_GE(r, lo - 0.02f) << "beam " << i;
        EXPECT_LE(r, hi + 1e-3f) << "beam " << i;
      }
    } else if (expected > 3.0f + 1e-3f) {
      EXPECT_TRUE(std::isinf(r)) << "beam " << i << " expected no return, got " << r;
    } else if (expected < 3.0f - 1e-3f) {
      EXPECT_NEAR(r, expected, 1e-3f) << "beam " << i;
      ++exact;
    }
  }
  EXPECT_GT(exact, 700);
}

TEST(LidarFromRenderedDepth, TwoDRangesMatchAnalyticWallDistances) {
  const Room room(false, false);
  ExpectAnalytic2D(room, Vec3f(0.0f, 0.0f, 0.0f), 0.0f, 1.0f);
  ExpectAnalytic2D(room, Vec3f(0.4f, 0.0f, -0.7f), 0.3f, 1.0f);
}

TEST(LidarFromRenderedDepth, FurnitureAtTheRightHeightsOnly) {
  const Room room(true, true);
  ExpectAnalytic2D(room, Vec3f::Zero(), 0.0f, 1.0f);  // the table is below the 1 m plane
  ExpectAnalytic2D(room, Vec3f::Zero(), 0.0f, 1.5f);  // the cabinet is in the 1.5 m plane
}

// Beam index of CCW angle `deg`.
size_t BeamAt(double deg) {
  return static_cast<size_t>((std::lround(deg * 4.0) % 1440 + 1440) % 1440);
}

TEST(LidarFromRenderedDepth, CoffeeTableIsSeenByThe3DLidarOnly) {
  const Room room(true, false);
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.0f);
  const auto views = Render(room, Vec3f::Zero(), 0.0f, 1.0f);
  const LaserScan s2 = SimulateLidar2D(views, g);
  const LaserScan s3 = SimulateLidar3D(views, g);
  // Straight ahead the back wall is 3.6 m away (no 2-D return); the table face is at 2.92 m.
  for (double deg = -5.0; deg <= 5.0; deg += 0.25) {
    const size_t i = BeamAt(deg);
    EXPECT_TRUE(std::isinf(s2.ranges[i])) << deg << " deg: " << s2.ranges[i];
    EXPECT_NEAR(s3.ranges[i], 2.92f / std::cos(deg * kDeg), 0.01f) << deg << " deg";
  }
  // Beside the table both see the same walls (the table spans +-5.9 deg).
  for (double deg : {-30.0, 30.0, 90.0, 180.0, -90.0}) {
    const size_t i = BeamAt(deg);
    if (std::isinf(s2.ranges[i])) {
      EXPECT_TRUE(std::isinf(s3.ranges[i])) << deg;
    } else {
      EXPECT_NEAR(s3.ranges[i], s2.ranges[i], 1e-3f) << deg;
    }
  }
  // Without the table the 3-D LiDAR sees nothing ahead either: the floor is 5 m away.
  const Room empty(false, false);
  const LaserScan e3 = SimulateLidar3D(Render(empty, Vec3f::Zero(), 0.0f, 1.0f), g);
  EXPECT_TRUE(std::isinf(e3.ranges[BeamAt(0.0)]));
}

TEST(LidarFromRenderedDepth, WallCabinetIsSeenAt1_5mAndNotAt1_0m) {
  const Room room(false, true);
  // The cabinet face x = 1.6 is to the right (-90 deg CCW); the wall behind it is at x = 2.
  const LaserScan high =
      SimulateLidar2D(Render(room, Vec3f::Zero(), 0.0f, 1.5f), PanoramaGeometry::Standard12(1.5f));
  const LaserScan low =
      SimulateLidar2D(Render(room, Vec3f::Zero(), 0.0f, 1.0f), PanoramaGeometry::Standard12(1.0f));
  for (double deg = -105.0; deg <= -75.0; deg += 0.25) {  // cabinet spans -90 +- 17.4 deg
    const size_t i = BeamAt(deg);
    const double c = std::cos((deg + 90.0) * kDeg);
    EXPECT_NEAR(high.ranges[i], 1.6 / c, 1e-3) << deg;
    EXPECT_NEAR(low.ranges[i], 2.0 / c, 1e-3) << deg;
  }
}

}  // namespace
}  // namespace safevln
