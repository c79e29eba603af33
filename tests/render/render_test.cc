#include "safevln/render/render.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "safevln/core/error.h"
#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/render/camera.h"
#include "safevln/render/panorama.h"
#include "safevln/render/panorama_io.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"
#include "safevln/scene/mesh.h"

namespace safevln {
namespace {

// Adds quad a-b-c-d (counter-clockwise seen from its front side) as two triangles.
void AddQuad(Mesh* m, const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d,
             const TriangleLabel& label = {}) {
  if (m->materials.empty()) m->AddMaterial("grey", Vec3f(0.5f, 0.5f, 0.5f));
  const uint32_t i = static_cast<uint32_t>(m->vertices.size());
  m->vertices.insert(m->vertices.end(), {a, b, c, d});
  m->triangles.push_back({i, i + 1, i + 2});
  m->triangles.push_back({i, i + 2, i + 3});
  for (int k = 0; k < 2; ++k) {
    m->triangle_material.push_back(0);
    m->triangle_labels.push_back(label);
  }
}

// A square of half-size h in the plane z = z0 facing +z (toward a camera at the origin).
Mesh WallFacingCamera(float z0, float h) {
  Mesh m;
  AddQuad(&m, {-h, -h, z0}, {h, -h, z0}, {h, h, z0}, {-h, h, z0});
  return m;
}

// A closed box [lo, hi] whose faces point inward (a room seen from inside): AddBox's outward
// box with every triangle's winding reversed.
Mesh InwardBox(const Vec3f& lo, const Vec3f& hi) {
  Mesh m;
  m.AddMaterial("grey", Vec3f(0.5f, 0.5f, 0.5f));
  m.AddBox({lo, hi}, 0, {});
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// Ray parameter at which o + t d leaves the box [lo, hi] (o inside).
double ExitT(const Vec3d& o, const Vec3d& d, const Vec3d& lo, const Vec3d& hi) {
  double t = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0) t = std::min(t, (hi[k] - o[k]) / d[k]);
    if (d[k] < 0) t = std::min(t, (lo[k] - o[k]) / d[k]);
  }
  return t;
}

RenderConfig RawDepth() {
  RenderConfig cfg;
  cfg.normalize_depth = false;
  cfg.max_depth_m = 1000.0f;
  return cfg;
}

PinholeCamera Camera(int w, int h, float yaw = 0, float pitch = 0, Vec3f pos = Vec3f::Zero()) {
  PinholeCamera c;
  c.width = w;
  c.height = h;
  c.position = pos;
  c.yaw_rad = yaw;
  c.pitch_rad = pitch;
  return c;
}

TEST(Camera, IntrinsicsAndAxes) {
  PinholeCamera c = Camera(256, 128);
  EXPECT_FLOAT_EQ(c.Focal(), 128.0f);  // (W/2)/tan(45 deg)
  EXPECT_FLOAT_EQ(c.Cx(), 128.0f);
  EXPECT_FLOAT_EQ(c.Cy(), 64.0f);
  // Pixel row 0 is the top: its ray points up; column 0 points left (-x).
  EXPECT_GT(c.PixelRay(128, 0).y(), 0.0f);
  EXPECT_LT(c.PixelRay(0, 64).x(), 0.0f);
  EXPECT_FLOAT_EQ(c.PixelRay(5, 7).z(), -1.0f);
  // Yaw turns CCW: the optical axis equals ForwardFromYaw; pitch looks up.
  for (float yaw : {0.3f, -2.0f, 3.0f}) {
    c.yaw_rad = yaw;
    const Vec3f axis = c.WorldFromCamera() * Vec3f(0, 0, -1);
    EXPECT_LT((axis - ForwardFromYaw(yaw)).norm(), 1e-6f);
  }
  c.pitch_rad = 0.5f;
  EXPECT_NEAR((c.WorldFromCamera() * Vec3f(0, 0, -1)).y(), std::sin(0.5f), 1e-6f);
}

TEST(RenderDepth, PlaneFacingCameraGivesConstantZ) {
  const float d = 3.7f;
  RayScene scene(WallFacingCamera(-d, 50.0f));
  const PinholeCamera cam = Camera(64, 48);
  const RenderedView norm = RenderView(scene, cam, kModalityDepth, RenderConfig{});
  const RenderedView raw = RenderView(scene, cam, kModalityDepth, RawDepth());
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      EXPECT_NEAR(norm.depth.at(x, y), d / 10.0f, 1e-5f);
      EXPECT_NEAR(raw.depth.at(x, y), d, 1e-5f);
    }
  }
}

TEST(RenderDepth, ClipsFarHitsAndMissesAreZero) {
  RayScene far_wall(WallFacingCamera(-25.0f, 100.0f));
  const RenderedView v = RenderView(far_wall, Camera(16, 16), kModalityDepth, RenderConfig{});
  for (float z : v.depth.data) EXPECT_EQ(z, 1.0f);
  RayScene empty(Mesh{});
  const RenderedView e = RenderView(empty, Camera(16, 16), kModalityAll, RenderConfig{});
  for (float z : e.depth.data) EXPECT_EQ(z, 0.0f);
  for (int32_t id : e.instance_id.data) EXPECT_EQ(id, -1);
  for (uint8_t c : e.rgb.data) EXPECT_EQ(c, 0);
}

TEST(RenderDepth, NearPlaneIgnoresCloserHits) {
  RayScene scene(WallFacingCamera(-0.005f, 1.0f));
  const RenderedView v = RenderView(scene, Camera(8, 8), kModalityDepth, RenderConfig{});
  for (float z : v.depth.data) EXPECT_EQ(z, 0.0f);
}

TEST(RenderDepth, TiltedPlaneMatchesAnalyticZ) {
  // Plane through p0 with normal n, camera yawed and pitched, odd image size (partial tiles).
  const Vec3d n = Vec3d(0.3, 0.4, 1.0).normalized();
  const Vec3d p0(0.2, -0.1, -4.0);
  const Vec3d u = n.cross(Vec3d(0, 1, 0)).normalized(), w = n.cross(u);
  Mesh m;
  const double s = 60.0;
  auto P = [&](double a, double b) { return Vec3f((p0 + a * u + b * w).cast<float>()); };
  AddQuad(&m, P(-s, -s), P(-s, s), P(s, s), P(s, -s));
  if ((P(1, 0) - P(0, 0)).cast<double>().cross((P(0, 1) - P(0, 0)).cast<double>()).dot(n) > 0) {
    std::swap(m.triangles[0][1], m.triangles[0][2]);
    std::swap(m.triangles[1][1], m.triangles[1][2]);
  }
  RayScene scene(m);
  const PinholeCamera cam = Camera(37, 29, 0.2f, -0.15f, Vec3f(0.1f, 0.3f, 0.0f));
  const RenderedView v = RenderView(scene, cam, kModalityDepth, RawDepth());
  const Eigen::Matrix3d rot = cam.WorldFromCamera().cast<double>();
  const double f = cam.Focal();
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Vec3d dcam((x + 0.5 - cam.Cx()) / f, (cam.Cy() - y - 0.5) / f, -1.0);
      const Vec3d dir = rot * dcam;
      const double t = n.dot(p0 - cam.position.cast<double>()) / n.dot(dir);
      ASSERT_GT(t, 0.0);
      EXPECT_NEAR(v.depth.at(x, y), t, 1e-5 * t) << x << "," << y;
    }
  }
}

TEST(RenderDepth, InsideClosedBoxMatchesAnalyticExit) {
  // A 2 m closed box like the Cornell box, seen from inside; every pixel hits.
  const Vec3d lo(-1, 0, -1), hi(1, 2, 1);
  RayScene scene(InwardBox(lo.cast<float>(), hi.cast<float>()));
  for (float yaw : {0.0f, 0.7f, -2.5f}) {
    const PinholeCamera cam = Camera(40, 40, yaw, 0.2f, Vec3f(0.2f, 1.0f, -0.3f));
    const RenderedView v = RenderView(scene, cam, kModalityDepth, RawDepth());
    const Eigen::Matrix3d rot = cam.WorldFromCamera().cast<double>();
    const double f = cam.Focal();
    for (int y = 0; y < cam.height; ++y) {
      for (int x = 0; x < cam.width; ++x) {
        const Vec3d dir = rot * Vec3d((x + 0.5 - cam.Cx()) / f, (cam.Cy() - y - 0.5) / f, -1.0);
        const double t = ExitT(cam.position.cast<double>(), dir, lo, hi);
        EXPECT_NEAR(v.depth.at(x, y), t, 1e-5 * t);
      }
    }
  }
}

// Bounds of the triangles of class `name`.
Aabb ClassBounds(const Mesh& m, const std::string& name) {
  Aabb b;
  for (size_t t = 0; t < m.NumTriangles(); ++t) {
    const int32_t c = m.triangle_labels[t].class_id;
    if (c < 0 || m.class_names[c] != name) continue;
    for (uint32_t v : m.triangles[t]) b.Extend(m.vertices[v]);
  }
  return b;
}

TEST(RenderDepth, CornellBoxGlbWallsMatchAnalyticPlanes) {
  // The real Cornell box: thick wall slabs around an interior open toward +z. The interior
  // planes come from the slabs' bounds; seen from the opening every wall pixel must have the
  // depth and the class of the analytic plane its ray exits through.
  const Mesh m = LoadMesh(std::string(SAFEVLN_SHARED_DATA) + "/scenes/cornell-box.glb");
  const double x0 = ClassBounds(m, "RedWall").max.x();
  const double x1 = ClassBounds(m, "GreenWall").min.x();
  const double y0 = ClassBounds(m, "Floor").max.y(), y1 = ClassBounds(m, "Ceiling").min.y();
  const double z0 = ClassBounds(m, "WhiteWall").max.z();
  ASSERT_NEAR(x1 - x0, 2.0, 0.01);
  RayScene scene(m);
  const PinholeCamera cam = Camera(64, 64, 0, 0, Vec3f(0.5f * (x0 + x1), 0.0f, 1.0f));
  const RenderedView v = RenderView(scene, cam, kModalityAll, RawDepth());
  const Eigen::Matrix3d rot = cam.WorldFromCamera().cast<double>();
  const Vec3d o = cam.position.cast<double>();
  int walls = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      ASSERT_GT(v.depth.at(x, y), 0.0f);  // closed on all sides but the camera's
      const std::string cls = m.class_names[v.class_id.at(x, y)];
      if (cls == "Suzanne" || cls == "Light") continue;
      const Vec3d d = rot * (cam.CameraRay(x + 0.5f, y + 0.5f).cast<double>());
      const double tx = d.x() > 0 ? (x1 - o.x()) / d.x() : (x0 - o.x()) / d.x();
      const double ty = d.y() > 0 ? (y1 - o.y()) / d.y() : (y0 - o.y()) / d.y();
      const double tz = (z0 - o.z()) / d.z();
      const double t = std::min({tx, ty, tz});
      std::string want = d.y() > 0 ? "Ceiling" : "Floor";
      double second = std::min(tx, tz);
      if (t == tz) {
        want = "WhiteWall";
        second = std::min(tx, ty);
      } else if (t == tx) {
        want = d.x() > 0 ? "GreenWall" : "RedWall";
        second = std::min(ty, tz);
      }
      if (second - t < 0.02) continue;  // within ~1 cm of a corner seam
      EXPECT_EQ(cls, want) << x << "," << y;
      EXPECT_NEAR(v.depth.at(x, y), t, 2e-3) << x << "," << y << " " << cls;
      ++walls;
    }
  }
  EXPECT_GT(walls, 64 * 64 / 2);
}

TEST(RenderDepth, BackFacesAreCulled) {
  // The wall faces +z; a camera behind it looking at its back (toward +z) sees nothing.
  RayScene scene(WallFacingCamera(-3.0f, 50.0f));
  const PinholeCamera behind = Camera(16, 16, static_cast<float>(kPi), 0, Vec3f(0, 0, -6));
  const RenderedView v = RenderView(scene, behind, kModalityAll, RenderConfig{});
  for (float z : v.depth.data) EXPECT_EQ(z, 0.0f);
  for (int32_t id : v.instance_id.data) EXPECT_EQ(id, -1);
  // Geometric casts can opt out of culling.
  const Vec3f o(0, 0, -6), dir(0, 0, 1);
  EXPECT_FALSE(scene.Cast(o, dir).has_value());
  CastOptions both;
  both.culling = FaceCulling::kNone;
  const auto hit = scene.Cast(o, dir, kInfDistance, both);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 3.0f, 1e-5f);
  EXPECT_FALSE(hit->front_face);
  EXPECT_FALSE(scene.Occluded(o, dir, 10.0f));
  EXPECT_TRUE(scene.Occluded(o, dir, 10.0f, both));
}

TEST(RenderDepth, BackFacesInFrontOfAWallAreSkipped) {
  // The camera sits inside an outward-facing box (only back faces visible from inside) in
  // front of a wall: the box must be invisible and the wall seen through it.
  Mesh m = WallFacingCamera(-5.0f, 50.0f);
  m.AddBox({Vec3f(-1, -1, -1), Vec3f(1, 1, 1)}, 0, {3, 0, 0});
  RayScene scene(m);
  const PinholeCamera cam = Camera(21, 19);
  const RenderedView v = RenderView(scene, cam, kModalityAll, RawDepth());
  for (float z : v.depth.data) EXPECT_NEAR(z, 5.0f, 1e-5f);
  for (int32_t id : v.instance_id.data) EXPECT_EQ(id, -1);
  const auto hit = scene.Cast(Vec3f::Zero(), Vec3f(0.1f, 0.2f, -1.0f));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 5.0f, 1e-5f);
  std::vector<float> dist;
  scene.CastMany({Vec3f::Zero()}, {Vec3f(0, 0, -1), Vec3f(0, 0, 1)}, kInfDistance, &dist);
  EXPECT_NEAR(dist[0], 5.0f, 1e-5f);
  EXPECT_EQ(dist[1], kInfDistance);
  CastOptions both;
  both.culling = FaceCulling::kNone;
  scene.CastMany({Vec3f::Zero()}, {Vec3f(0, 0, -1), Vec3f(0, 0, 1)}, kInfDistance, &dist, nullptr,
                 both);
  EXPECT_NEAR(dist[0], 1.0f, 1e-5f);
  EXPECT_NEAR(dist[1], 1.0f, 1e-5f);
}

TEST(RayCast, HitFieldsAndTmax) {
  Mesh m;
  const uint32_t red = m.AddMaterial("red", Vec3f(0.9f, 0.1f, 0.1f));
  m.AddBox({Vec3f(-1, 0, -6), Vec3f(1, 2, -5)}, red, {7, m.ClassId("table"), 2});
  RayScene scene(m);
  const auto hit = scene.Cast(Vec3f(0, 1, 0), Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 5.0f, 1e-5f);
  EXPECT_EQ(hit->obstacle_id, -1);
  EXPECT_LT((hit->normal - Vec3f(0, 0, 1)).norm(), 1e-6f);
  EXPECT_TRUE(hit->front_face);
  EXPECT_EQ(hit->label.instance_id, 7);
  EXPECT_EQ(hit->label.room_id, 2);
  EXPECT_EQ(hit->albedo, Vec3f(0.9f, 0.1f, 0.1f));
  EXPECT_LT(hit->triangle, 12u);
  EXPECT_FALSE(scene.Cast(Vec3f(0, 1, 0), Vec3f(0, 0, -1), 4.9f).has_value());
  EXPECT_FALSE(scene.Cast(Vec3f(0, 1, 0), Vec3f(0, 0, 1)).has_value());
  // Distance is in ray-parameter units: a direction of length 2 halves it.
  EXPECT_NEAR(scene.Cast(Vec3f(0, 1, 0), Vec3f(0, 0, -2))->distance, 2.5f, 1e-5f);
}

TEST(RayCast, CastManyAgreesWithCast) {
  Mesh m = InwardBox(Vec3f(-3, 0, -2), Vec3f(4, 2.5f, 5));
  m.AddBox({Vec3f(0.5f, 0, 0.5f), Vec3f(1.5f, 1.2f, 1.0f)}, 0, {});
  RayScene scene(m);
  std::vector<Vec3f> dirs;
  for (int i = 0; i < 1443; ++i) {  // not a multiple of 16
    const float a = static_cast<float>(2 * kPi * i / 1443);
    dirs.emplace_back(std::cos(a), 0.1f * std::sin(3 * a), std::sin(a));
  }
  const Vec3f o(0.2f, 1.0f, 0.1f);
  std::vector<float> dist;
  std::vector<int> ids;
  scene.CastMany({o}, dirs, kInfDistance, &dist, &ids);
  ASSERT_EQ(dist.size(), dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    const auto hit = scene.Cast(o, dirs[i]);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(dist[i], hit->distance);
    EXPECT_EQ(ids[i], -1);
  }
  // Per-ray origins and a tmax that cuts some rays short.
  std::vector<Vec3f> origins(dirs.size(), o);
  scene.CastMany(origins, dirs, 2.0f, &dist, &ids);
  for (size_t i = 0; i < dirs.size(); ++i) {
    const auto hit = scene.Cast(o, dirs[i], 2.0f);
    EXPECT_EQ(dist[i], hit ? hit->distance : kInfDistance);
    EXPECT_EQ(ids[i], hit ? -1 : -2);
  }
}

TEST(RenderDepth, PacketsAgreeWithSingleRaysExactly) {
  Mesh m = InwardBox(Vec3f(-3, 0, -2), Vec3f(4, 2.5f, 5));
  m.AddBox({Vec3f(0.5f, 0, -1.5f), Vec3f(1.5f, 1.2f, -1.0f)}, 0, {});
  m.AddCylinder(Vec3f(-1, 0, -1), 0.3f, 1.8f, 24, 0, {});
  RayScene scene(m);
  RenderConfig cfg = RawDepth();
  const PinholeCamera cam = Camera(53, 41, 0.4f, -0.1f, Vec3f(0, 1.25f, 2.0f));
  const RenderedView v = RenderView(scene, cam, kModalityDepth, cfg);
  CastOptions opt;
  opt.tnear = cfg.near_m;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const auto hit = scene.Cast(cam.position, cam.PixelRay(x, y), kInfDistance, opt);
      ASSERT_TRUE(hit.has_value());
      EXPECT_EQ(v.depth.at(x, y), DepthValue(hit->distance, cfg));
    }
  }
}

TEST(RenderSemantic, LabelledBoxGivesItsInstanceAndClass) {
  Mesh m = WallFacingCamera(-8.0f, 50.0f);
  const TriangleLabel box_label{42, m.ClassId("chair"), 0};
  m.AddBox({Vec3f(-0.5f, -0.5f, -3.5f), Vec3f(0.5f, 0.5f, -2.5f)}, 0, box_label);
  RayScene scene(m);
  const PinholeCamera cam = Camera(64, 64);
  const RenderedView v = RenderView(scene, cam, kModalityAll, RenderConfig{});
  EXPECT_EQ(v.instance_id.at(32, 32), 42);
  EXPECT_EQ(v.class_id.at(32, 32), box_label.class_id);
  EXPECT_NEAR(v.depth.at(32, 32), 0.25f, 1e-6f);
  EXPECT_EQ(v.instance_id.at(0, 0), -1);  // the unlabelled wall
  EXPECT_NEAR(v.depth.at(0, 0), 0.8f, 1e-6f);
  // Headlight shading: the box face squarely facing the camera is brighter than the wall at
  // a grazing corner, and both are lit.
  EXPECT_GT(v.rgb.at(32, 32, 0), v.rgb.at(0, 0, 0));
  EXPECT_GT(v.rgb.at(0, 0, 0), 0);
}

TEST(Obstacles, CylinderChangesDepthAndRemovalRestores) {
  RayScene scene(WallFacingCamera(-8.0f, 50.0f));
  const PinholeCamera cam = Camera(256, 64, 0, 0, Vec3f(0, 1.25f, 0));
  const RenderConfig cfg = RawDepth();
  const RenderedView before = RenderView(scene, cam, kModalityAll, cfg);
  Mesh person;
  person.AddMaterial("skin", Vec3f(0.8f, 0.6f, 0.5f));
  const float r = 0.3f, cz = -3.0f;
  person.AddCylinder(Vec3f(0, 0, cz), r, 1.8f, 128, 0, {});
  const int id = scene.AddObstacle(person, TriangleLabel{99, 5, -1});
  EXPECT_EQ(scene.NumObstacles(), 1);
  const RenderedView with = RenderView(scene, cam, kModalityAll, cfg);
  const double f = cam.Focal();
  int checked = 0;
  for (int x = 0; x < cam.width; ++x) {
    const int y = 32;
    const double xn = (x + 0.5 - cam.Cx()) / f;
    // z-depth t solves (t xn)^2 + (t + cz)^2 = r^2 (nearer root); skip silhouette pixels.
    const double a = xn * xn + 1, b = 2.0 * cz, c = cz * cz - r * r, disc = b * b - 4 * a * c;
    if (disc <= 0 || std::abs(xn * 2.7) > 0.8 * r) {
      continue;
    }
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    EXPECT_NEAR(with.depth.at(x, y), t, 2e-3) << x;
    EXPECT_EQ(with.instance_id.at(x, y), 99);
    ++checked;
  }
  EXPECT_GT(checked, 10);
  const auto hit = scene.Cast(cam.position, Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->obstacle_id, id);
  EXPECT_NEAR(hit->distance, -cz - r, 1e-3f);
  EXPECT_TRUE(scene.RemoveObstacle(id));
  EXPECT_FALSE(scene.RemoveObstacle(id));
  EXPECT_EQ(scene.NumObstacles(), 0);
  const RenderedView after = RenderView(scene, cam, kModalityAll, cfg);
  EXPECT_EQ(after.depth.data, before.depth.data);
  EXPECT_EQ(after.rgb.data, before.rgb.data);
  EXPECT_EQ(after.instance_id.data, before.instance_id.data);
  // Ids are not reused.
  EXPECT_NE(scene.AddObstacle(person), id);
}

TEST(Panorama, ViewOrderIsClockwiseFromHeading) {
  PanoramaConfig cfg;
  const float yaw = 0.4f;
  EXPECT_FLOAT_EQ(PanoramaViewYaw(yaw, 0, cfg), yaw);
  EXPECT_NEAR(PanoramaViewYaw(yaw, 1, cfg), yaw - kPi / 6, 1e-6);
  EXPECT_NEAR(PanoramaViewYaw(yaw, 3, cfg), yaw - kPi / 2, 1e-6);
  // View 3 looks 90 deg to the right of the heading: right = forward x up.
  const auto cams = PanoramaCameras(Vec3f(1, 0.5f, 2), yaw, 8, cfg);
  ASSERT_EQ(cams.size(), 12u);
  const Vec3f right = ForwardFromYaw(yaw).cross(Vec3f(0, 1, 0));
  EXPECT_LT((ForwardFromYaw(cams[3].yaw_rad) - right).norm(), 1e-5f);
  EXPECT_FLOAT_EQ(cams[5].position.y(), 1.75f);
  EXPECT_FLOAT_EQ(cams[5].hfov_rad, static_cast<float>(kPi / 2));
}

// Azimuth (CCW, radians) of a world direction.
double Azimuth(const Vec3f& d) { return std::atan2(-d.x(), -d.z()); }

TEST(Panorama, ViewsCoverFullCircleWithoutGaps) {
  // 4 views x 90 deg: the right image edge of view i is the left edge of view i + 1.
  PanoramaConfig four;
  four.num_views = 4;
  four.view_step_deg = 90.0;
  const auto cams = PanoramaCameras(Vec3f::Zero(), 0.3f, 16, four);
  for (int i = 0; i < 4; ++i) {
    const PinholeCamera& a = cams[i];
    const PinholeCamera& b = cams[(i + 1) % 4];
    for (float v : {0.0f, 8.0f, 16.0f}) {
      const Vec3f ra = (a.WorldFromCamera() * a.CameraRay(16.0f, v)).normalized();
      const Vec3f lb = (b.WorldFromCamera() * b.CameraRay(0.0f, v)).normalized();
      EXPECT_LT((ra - lb).norm(), 1e-6f);
    }
  }
  // Default rig: consecutive views overlap (left edge of view i + 1 lies left of the right
  // edge of view i), and inside a room every pixel of every view hits.
  PanoramaConfig cfg;
  cfg.depth_resolution = 32;
  cfg.modalities = kModalityDepth;
  const auto rig = PanoramaCameras(Vec3f::Zero(), 1.0f, 32, cfg);
  for (int i = 0; i < cfg.num_views; ++i) {
    const PinholeCamera& a = rig[i];
    const PinholeCamera& b = rig[(i + 1) % cfg.num_views];
    const double right_a = Azimuth(a.WorldFromCamera() * a.CameraRay(32.0f, 16.0f));
    const double left_b = Azimuth(b.WorldFromCamera() * b.CameraRay(0.0f, 16.0f));
    EXPECT_NEAR(WrapAngle(left_b - right_a), DegToRad(60.0), 1e-5);
  }
  RayScene room(InwardBox(Vec3f(-3, 0, -2), Vec3f(2, 2.6f, 4)));
  const Panorama pano = RenderPanorama(room, Vec3f(0.5f, 0, 0.5f), 1.0f, cfg);
  ASSERT_EQ(pano.depth.size(), 12u);
  for (const auto& view : pano.depth) {
    for (float z : view.data) {
      EXPECT_GT(z, 0.0f);
      EXPECT_LE(z, 1.0f);
    }
  }
}

TEST(Panorama, ModalitiesAndResolutions) {
  Mesh m = InwardBox(Vec3f(-3, 0, -2), Vec3f(2, 2.6f, 4));
  m.AddBox({Vec3f(0.5f, 0, -1.5f), Vec3f(1.5f, 1.2f, -1.0f)}, 0, {3, 1, 0});
  RayScene scene(m);
  PanoramaConfig cfg;
  cfg.depth_resolution = 20;
  cfg.rgb_resolution = 12;
  cfg.modalities = kModalityDepth | kModalityRgb;
  Panorama p = RenderPanorama(scene, Vec3f::Zero(), 0.0f, cfg);
  ASSERT_EQ(p.depth.size(), 12u);
  ASSERT_EQ(p.rgb.size(), 12u);
  EXPECT_TRUE(p.instance_id.empty());
  EXPECT_EQ(p.depth[0].width, 20);
  EXPECT_EQ(p.rgb[0].width, 12);
  EXPECT_EQ(p.rgb[0].channels, 3);
  cfg.modalities = kModalityAll;
  cfg.rgb_resolution = 20;  // one shared pass; must equal separate passes
  p = RenderPanorama(scene, Vec3f::Zero(), 0.0f, cfg);
  ASSERT_EQ(p.instance_id.size(), 12u);
  ASSERT_EQ(p.class_id.size(), 12u);
  cfg.modalities = kModalityDepth;
  const Panorama d = RenderPanorama(scene, Vec3f::Zero(), 0.0f, cfg);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(d.depth[i].data, p.depth[i].data);
  cfg.num_views = 0;
  EXPECT_THROW(cfg.Validate(), ConfigError);
}

TEST(Render, DeterministicAndIndependentOfThreadCount) {
  Mesh m = InwardBox(Vec3f(-3, 0, -2), Vec3f(4, 2.5f, 5));
  for (int i = 0; i < 6; ++i) {
    const Vec3f lo(-2.0f + i, 0, -1.0f + 0.5f * i);
    m.AddBox({lo, lo + Vec3f(0.5f, 0.8f + 0.1f * i, 0.5f)}, 0, {i, i % 3, 0});
  }
  RayScene scene(m);
  PanoramaConfig cfg;
  cfg.depth_resolution = 30;
  cfg.rgb_resolution = 22;
  cfg.modalities = kModalityAll;
  cfg.render.num_threads = 1;
  const Panorama a = RenderPanorama(scene, Vec3f(0.5f, 0, 1.0f), 0.3f, cfg);
  const Panorama b = RenderPanorama(scene, Vec3f(0.5f, 0, 1.0f), 0.3f, cfg);
  cfg.render.num_threads = 2;
  const Panorama c = RenderPanorama(scene, Vec3f(0.5f, 0, 1.0f), 0.3f, cfg);
  cfg.render.num_threads = 5;
  const Panorama e = RenderPanorama(scene, Vec3f(0.5f, 0, 1.0f), 0.3f, cfg);
  for (int i = 0; i < 12; ++i) {
    for (const Panorama* p : {&b, &c, &e}) {
      EXPECT_EQ(a.depth[i].data, p->depth[i].data);
      EXPECT_EQ(a.rgb[i].data, p->rgb[i].data);
      EXPECT_EQ(a.instance_id[i].data, p->instance_id[i].data);
      EXPECT_EQ(a.class_id[i].data, p->class_id[i].data);
    }
  }
}

TEST(Render, ReusedBuffersEqualFreshRenders) {
  // A room with a hole in the floor below the first agent position: the reused panorama must
  // overwrite every pixel (hits become misses and vice versa) and drop unrequested modalities.
  Mesh m = WallFacingCamera(-3.0f, 2.0f);
  m.AddBox({Vec3f(1, 0, 1), Vec3f(2, 1, 2)}, 0, {8, 2, 0});
  RayScene scene(m);
  PanoramaConfig cfg;
  cfg.depth_resolution = 24;
  cfg.rgb_resolution = 16;
  cfg.modalities = kModalityAll;
  Panorama reused;
  RenderPanorama(scene, Vec3f(0, 0, 0), 0.0f, cfg, &reused);
  RenderPanorama(scene, Vec3f(1.5f, -1.0f, 4.0f), 2.0f, cfg, &reused);
  const Panorama fresh = RenderPanorama(scene, Vec3f(1.5f, -1.0f, 4.0f), 2.0f, cfg);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(reused.depth[i].data, fresh.depth[i].data);
    EXPECT_EQ(reused.rgb[i].data, fresh.rgb[i].data);
    EXPECT_EQ(reused.instance_id[i].data, fresh.instance_id[i].data);
    EXPECT_EQ(reused.class_id[i].data, fresh.class_id[i].data);
  }
  cfg.modalities = kModalityDepth;
  RenderPanorama(scene, Vec3f(0, 0, 0), 0.0f, cfg, &reused);
  EXPECT_TRUE(reused.rgb.empty());
  EXPECT_TRUE(reused.instance_id.empty());
  EXPECT_EQ(reused.depth.size(), 12u);
}

TEST(PanoramaIo, StripsOfDifferentResolutionsGetEqualHeights) {
  Panorama p;
  p.depth.assign(12, ImageF(128, 128, 1, 0.5f));
  p.rgb.assign(12, ImageU8(224, 224, 3, 90));
  const PanoramaFigureLayout l = PanoramaLayout(p);
  EXPECT_EQ(l.tile_px, 224);
  PanoramaConfig cfg;
  const Canvas depth =
      PanoramaFigure({p.depth.size(), ColorizeDepth(p.depth[0])}, cfg, l, "d", true);
  const Canvas rgb = PanoramaFigure(p.rgb, cfg, l, "rgb", false);
  EXPECT_EQ(depth.height(), rgb.height());
  EXPECT_EQ(depth.width(), 12 * 224);
  // View labels and the depth bar's metre ticks (normalised depth over [0, 10] m).
  const std::string svg = depth.Svg();
  for (const char* s : {">view 0<", ">view 11<", ">330 deg cw<", ">0<", ">10<", "depth (m)"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
  // A separator between views 0 and 1.
  EXPECT_EQ(rgb.raster().at(224, l.label_h + 50, 0), 255);
  EXPECT_EQ(rgb.raster().at(223, l.label_h + 50, 0), 255);
  EXPECT_EQ(rgb.raster().at(100, l.label_h + 50, 0), 90);
}

TEST(PanoramaIo, WritesStripsOfAllViews) {
  RayScene scene(InwardBox(Vec3f(-3, 0, -2), Vec3f(2, 2.6f, 4)));
  PanoramaConfig cfg;
  cfg.depth_resolution = cfg.rgb_resolution = 16;
  cfg.modalities = kModalityAll;
  const Panorama p = RenderPanorama(scene, Vec3f::Zero(), 0.0f, cfg);
  char dir[] = "/tmp/render_test_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const auto files = WritePanoramaPngs(std::string(dir) + "/pano", p, cfg);
  ASSERT_EQ(files.size(), 3u);
  const PanoramaFigureLayout layout = PanoramaLayout(p);
  EXPECT_EQ(layout.tile_px, 96);  // 16 px views are shown enlarged, with room for labels
  for (const auto& f : files) {
    const ImageU8 img = ReadImage8(f, 3);
    EXPECT_EQ(img.width, 12 * layout.tile_px);
    EXPECT_EQ(img.height, layout.Height());  // every strip equally high
    std::remove(f.c_str());
  }
  rmdir(dir);
}

// Embree aborts the process on a NaN ray; every public entry point refuses one first.
TEST(RenderInput, NonFinitePosesAndRaysAreInputErrors) {
  const Mesh m = InwardBox(Vec3f(-2, -1, -2), Vec3f(2, 2, 2));
  const RayScene scene(m);
  const PanoramaConfig rig;
  EXPECT_THROW(RenderPanorama(scene, Vec3f(NAN, 0, 0), 0.0f, rig), InputError);
  EXPECT_THROW(RenderPanorama(scene, Vec3f(0, 0, 0), INFINITY, rig), InputError);
  EXPECT_THROW(RenderPanorama(scene, Vec3f(0, -INFINITY, 0), 0.0f, rig), InputError);
  EXPECT_THROW(RenderView(scene, Camera(8, 8, NAN), kModalityDepth, RawDepth()), InputError);
  EXPECT_THROW(RenderView(scene, Camera(8, 8, 0, NAN), kModalityDepth, RawDepth()), InputError);
  EXPECT_THROW(RenderView(scene, Camera(8, 8, 0, 0, Vec3f(0, NAN, 0)), kModalityDepth, RawDepth()),
               InputError);
  EXPECT_THROW(scene.Cast(Vec3f(NAN, 0, 0), Vec3f(0, 0, -1)), InputError);
  EXPECT_THROW(scene.Cast(Vec3f(0, 0, 0), Vec3f(0, INFINITY, -1)), InputError);
  EXPECT_THROW(scene.Occluded(Vec3f(0, 0, 0), Vec3f(NAN, 0, -1), 10.0f), InputError);
  std::vector<float> d;
  EXPECT_THROW(scene.CastMany({Vec3f(0, 0, 0)}, {Vec3f(0, 0, -1), Vec3f(0, NAN, 0)}, 10.0f, &d),
               InputError);
  // Finite rays still work: the box wall 2 m ahead.
  ASSERT_TRUE(scene.Cast(Vec3f(0, 0, 0), Vec3f(0, 0, -1)).has_value());
  EXPECT_NEAR(scene.Cast(Vec3f(0, 0, 0), Vec3f(0, 0, -1))->distance, 2.0f, 1e-5f);
}

}  // namespace
}  // namespace safevln
