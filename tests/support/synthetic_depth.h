// Test helper: analytic depth panoramas of an axis-aligned box room with optional solid boxes,
// rendered per pixel by ray-box intersection in the safevln depth convention (camera-space z,
// min(z, 10) / 10, 0 = no hit; row 0 top; camera looks along -z, x right, y up).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln::testing {

struct BoxScene {
  Aabb room;                // the walls, floor and ceiling are its inner faces
  std::vector<Aabb> boxes;  // solid obstacles inside the room
};

// Ray parameter of the first surface hit along o + t d (t > 0), +inf for none.
inline float RayHit(const BoxScene& scene, const Vec3f& o, const Vec3f& d) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float best = kInf;
  for (int a = 0; a < 3; ++a) {  // leaving the room through its inner faces
    if (d[a] > 0.0f) best = std::min(best, (scene.room.max[a] - o[a]) / d[a]);
    if (d[a] < 0.0f) best = std::min(best, (scene.room.min[a] - o[a]) / d[a]);
  }
  for (const Aabb& b : scene.boxes) {  // slab test, entering from outside only
    float t_in = -kInf, t_out = kInf;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0f) {
        if (o[a] < b.min[a] || o[a] > b.max[a]) t_in = kInf;
        continue;
      }
      const float t1 = (b.min[a] - o[a]) / d[a], t2 = (b.max[a] - o[a]) / d[a];
      t_in = std::max(t_in, std::min(t1, t2));
      t_out = std::min(t_out, std::max(t1, t2));
    }
    if (t_in <= t_out && t_in > 0.0f) best = std::min(best, t_in);
  }
  return best;
}

// One depth view from `cam` with world yaw `yaw` (CCW, forward (-sin, 0, -cos)).
inline ImageF RenderDepthView(const BoxScene& scene, const Vec3f& cam, float yaw, float hfov,
                              int width, int height) {
  ImageF img(width, height, 1, 0.0f);
  const float f = (width / 2.0f) / std::tan(hfov / 2.0f);
  const float c = std::cos(yaw), s = std::sin(yaw);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float xn = (u + 0.5f - width / 2.0f) / f;
      const float yn = -(v + 0.5f - height / 2.0f) / f;
      // Camera ray (xn, yn, -1) rotated by yaw about +y; its parameter t is the z-depth.
      const Vec3f d(xn * c - s, yn, -xn * s - c);
      const float z = RayHit(scene, cam, d);
      img.at(u, v) = std::isfinite(z) ? std::min(z, 10.0f) / 10.0f : 0.0f;
    }
  }
  return img;
}

inline std::vector<ImageF> RenderPanorama(const BoxScene& scene, const Vec3f& cam, float agent_yaw,
                                          const PanoramaGeometry& g, int width, int height) {
  std::vector<ImageF> views;
  for (float vy : g.view_yaw_rad) {
    views.push_back(RenderDepthView(scene, cam, agent_yaw + vy, g.hfov_rad, width, height));
  }
  return views;
}

// Analytic horizontal range from `cam` at CCW angle `phi` from the agent heading `agent_yaw`.
inline float AnalyticRange(const BoxScene& scene, const Vec3f& cam, float agent_yaw, double phi) {
  const double t = agent_yaw + phi;
  return RayHit(scene, cam, Vec3f(-std::sin(t), 0.0f, -std::cos(t)));
}

}  // namespace safevln::testing
