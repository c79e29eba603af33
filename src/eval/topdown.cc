#include "safevln/eval/topdown.h"

#include <algorithm>
#include <cmath>

namespace safevln {

Vec2f TopDownMap::ToPixel(const Vec3f& p) const {
  return Vec2f((p.x() - x0) / metres_per_pixel, (p.z() - z0) / metres_per_pixel);
}

TopDownMap RenderTopDown(const RayScene& scene, const NavMesh& navmesh, const Aabb& bounds,
                         float metres_per_pixel, float cut_height_m) {
  TopDownMap map;
  map.metres_per_pixel = metres_per_pixel;
  map.x0 = bounds.min.x();
  map.z0 = bounds.min.z();
  const int w = std::max(1, static_cast<int>(std::ceil(bounds.Size().x() / metres_per_pixel)));
  const int h = std::max(1, static_cast<int>(std::ceil(bounds.Size().z() / metres_per_pixel)));
  map.image = ImageU8(w, h, 3, 255);
  const float top = bounds.min.y() + cut_height_m;
  const float depth_span = std::max(0.5f, cut_height_m + 1.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Vec3f o(map.x0 + (x + 0.5f) * metres_per_pixel, top, map.z0 + (y + 0.5f) * metres_per_pixel);
      const auto hit = scene.Cast(o, Vec3f(0, -1, 0), depth_span + 2.0f);
      uint8_t* px = &map.image.at(x, y);
      if (!hit) continue;
      // Brighter = higher; albedo keeps objects recognisable.
      const float shade = 0.55f + 0.45f * std::clamp(1.0f - hit->distance / depth_span, 0.0f, 1.0f);
      Vec3f c = hit->albedo * shade;
      const Vec3f floor_point = o - Vec3f(0, hit->distance, 0);
      if (navmesh.IsNavigable(floor_point)) c = 0.6f * c + 0.4f * Vec3f(0.55f, 0.85f, 0.55f);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::clamp(c[k], 0.0f, 1.0f) * 255);
    }
  }
  return map;
}

void DrawDisc(TopDownMap& map, const Vec3f& centre, float radius_px, const uint8_t rgb[3]) {
  const Vec2f c = map.ToPixel(centre);
  const int r = static_cast<int>(std::ceil(radius_px));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy > radius_px * radius_px) continue;
      const int x = static_cast<int>(c.x()) + dx, y = static_cast<int>(c.y()) + dy;
      if (x < 0 || y < 0 || x >= map.image.width || y >= map.image.height) continue;
      for (int k = 0; k < 3; ++k) map.image.at(x, y, k) = rgb[k];
    }
  }
}

void DrawPolyline(TopDownMap& map, const std::vector<Vec3f>& points, const uint8_t rgb[3],
                  int thickness) {
  for (size_t i = 1; i < points.size(); ++i) {
    const Vec2f a = map.ToPixel(points[i - 1]), b = map.ToPixel(points[i]);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int s = 0; s <= n; ++s) {
      const Vec2f p = a + (b - a) * (static_cast<float>(s) / n);
      const Vec3f world(map.x0 + p.x() * map.metres_per_pixel, 0, map.z0 + p.y() * map.metres_per_pixel);
      DrawDisc(map, world, 0.5f * thickness, rgb);
    }
  }
}

}  // namespace safevln
