// Top-down pictures of a scene (orthographic, looking down through ceilings, which face down
// and are culled) with the navigable area tinted and trajectories drawn on top.
#pragma once

#include <string>
#include <vector>

#include "safevln/core/canvas.h"
#include "safevln/core/image.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/ray_scene.h"

namespace safevln {

struct TopDownMap {
  ImageU8 image;         // RGB
  float x0 = 0, z0 = 0;  // world coordinates of the image's top-left corner
  float metres_per_pixel = 0.05f;
  // Pixel coordinates of a world point (x right, z down in the image).
  Vec2f ToPixel(const Vec3f& p) const;
};

// Renders the scene within `bounds` at `metres_per_pixel`; navigable floor is tinted green.
// Only geometry below `cut_height_m` above bounds.min.y is shown (walls stay visible).
TopDownMap RenderTopDown(const RayScene& scene, const NavMesh& navmesh, const Aabb& bounds,
                         float metres_per_pixel = 0.04f, float cut_height_m = 2.2f);

void DrawPolyline(TopDownMap& map, const std::vector<Vec3f>& points, const uint8_t rgb[3],
                  int thickness = 1);
void DrawDisc(TopDownMap& map, const Vec3f& centre, float radius_px, const uint8_t rgb[3]);

// A map axis as a figure labels it: tick value = sign x the map's x (horizontal) or z
// (vertical) coordinate, in metres.
struct MapAxis {
  std::string name;
  float sign = 1.0f;
};

// The map as a figure: a title above, axes in metres with round ticks along the bottom and the
// left, a scale bar below the map, and `legend` lines (text) under it.
Canvas MapFigure(const TopDownMap& map, const std::string& title,
                 const MapAxis& horizontal = {"x (m)", 1.0f},
                 const MapAxis& vertical = {"z (m)", 1.0f},
                 const std::vector<std::string>& legend = {});

}  // namespace safevln
