// Floor-plan extrusion: a 2-D occupancy image (ROS map_server / Stage bitmap) becomes a 3-D scene
// of wall boxes standing on floor quads, in the Habitat frame (y up, metres).
//
// Frame: pixel (column c, row r) covers world x in origin.x + [c, c + 1] * resolution and
// z in origin.z + [r, r + 1] * resolution; image row 0 (the top) is the smallest z, so "up" in
// the picture is Habitat's -z (forward). The floor is at y = origin.y. A ROS map with its
// origin (ox, oy) at the bottom-left pixel corner maps to origin = (ox, 0, -oy - height * res):
// ROS (x, y) = habitat (x, -z).
//
// Pixel classes follow ROS map_server's trinary mode: p = (255 - value) / 255 (or value / 255
// when negated); occupied when p > occupied_thresh, free when p < free_thresh, else unknown.
// Colour images use the mean of their colour channels (alpha is ignored).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/scene/mesh.h"

namespace safevln {

enum class UnknownAs { kWall, kFree, kVoid };  // kVoid: no geometry at all (not walkable)

// Parses "wall", "free" or "void"; throws ConfigError(field "floorplan.treat_unknown_as").
UnknownAs ParseUnknownAs(const std::string& name);

// The free pixels 4-connected to the image border ("outside"):
//   kAuto: void when at least half of the border pixels are free, i.e. the building is drawn
//     on a white surround (Stage bitmaps); kept otherwise, since a ROS map's free space may run
//     off the map edge through a few pixels (willow-full.pgm: 34 of 2220 border pixels), and
//     voiding it would remove the whole building.
//   kVoid: always void (no floor, so no episodes around the building); kFree: always kept.
enum class OutsideAs { kAuto, kVoid, kFree };
// Parses "auto", "void" or "free"; throws ConfigError(field "floorplan.outside").
OutsideAs ParseOutsideAs(const std::string& name);
inline constexpr double kAutoOutsideBorderFreeFraction = 0.5;

struct FloorPlanConfig {
  float resolution_m_per_px = 0.05f;
  float wall_height_m = 2.5f;
  Vec3f origin = Vec3f::Zero();   // world position of the image's top-left corner on the floor
  float occupied_thresh = 0.65f;  // ROS map_server defaults
  float free_thresh = 0.196f;
  bool negate = false;
  UnknownAs treat_unknown_as = UnknownAs::kVoid;
  // Down-facing quads at wall height over the free pixels. Besides looking like a building, a
  // ceiling makes thick wall tops unwalkable (no head room), which matters for plans whose
  // walls are wide enough to hold a navmesh region on top.
  bool ceiling = false;
  // Plans drawn with a white (free) outside would put floor, and so episodes, around the
  // building; see OutsideAs.
  OutsideAs outside = OutsideAs::kAuto;

  // Throws ConfigError naming the first out-of-range field.
  void Validate() const;
};

enum class PlanCell : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

// Per-pixel class (values are PlanCell) before treat_unknown_as is applied.
ImageU8 ClassifyOccupancy(const ImageU8& image, const FloorPlanConfig& config);

struct FloorPlanStats {
  size_t free_px = 0;                 // after treat_unknown_as (what gets a floor)
  size_t occupied_px = 0;             // after treat_unknown_as (what gets a wall)
  size_t void_px = 0;                 // unknown as void, and the outside (outside_px of them)
  size_t outside_px = 0;              // free pixels connected to the border that were made void
  double border_free_fraction = 0.0;  // of the border pixels, after treat_unknown_as
  size_t wall_boxes = 0;              // merged rectangles of occupied pixels (12 triangles each)
  size_t floor_rects = 0;  // merged rectangles of free pixels (2 triangles each, x2 w/ ceiling)
};

// Extrudes the plan. Occupied pixels are merged greedily into maximal rectangles (row- or
// column-first, whichever needs fewer; each becomes one box of 12 triangles whose top faces
// down, so that Recast never finds wide wall tops walkable); free pixels likewise into floor
// quads, so the triangle count grows with the plan's complexity, not its pixel count. Labels: class
// "wall" (instance 0), "floor" (instance 1), "ceiling" (instance 2), room -1. Aborts on an empty
// image; throws ConfigError for a bad config. An image without free or occupied pixels gives an
// empty mesh.
Mesh ExtrudeFloorPlan(const ImageU8& occupancy, const FloorPlanConfig& config,
                      FloorPlanStats* stats = nullptr);

// Reads a binary PGM (P5) or PNG occupancy image with its stored channels (8 bit); throws
// InputError naming the file.
ImageU8 LoadOccupancyImage(const std::string& path);

}  // namespace safevln
