#include "safevln/scene/floorplan.h"

#include <cmath>
#include <utility>
#include <vector>

#include "pgm_reader.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct PixelRect {
  int x0, y0, x1, y1;
};

void RequirePositiveFinite(const char* field, float v) {
  if (!(std::isfinite(v) && v > 0.0f)) throw ConfigError(field, "must be a finite number > 0");
}

// Greedy maximal-rectangle cover of the pixels equal to `want`: grow a run to the right, then
// grow it down while the whole run below is still `want` and unclaimed. Not minimal, but on
// floor plans (long axis-aligned walls, open rooms) it is within a small factor of it.
std::vector<PixelRect> MergeRectsRowFirst(const ImageU8& cells, uint8_t want) {
  const int w = cells.width, h = cells.height;
  std::vector<uint8_t> used(static_cast<size_t>(w) * h, 0);
  auto free_cell = [&](int x, int y) {
    return cells.at(x, y) == want && !used[static_cast<size_t>(y) * w + x];
  };
  std::vector<PixelRect> rects;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!free_cell(x, y)) continue;
      int x1 = x + 1;
      while (x1 < w && free_cell(x1, y)) ++x1;
      int y1 = y + 1;
      for (; y1 < h; ++y1) {
        bool full = true;
        for (int i = x; i < x1 && full; ++i) full = free_cell(i, y1);
        if (!full) break;
      }
      for (int j = y; j < y1; ++j) {
        for (int i = x; i < x1; ++i) used[static_cast<size_t>(j) * w + i] = 1;
      }
      rects.push_back({x, y, x1, y1});
    }
  }
  return rects;
}

ImageU8 Transposed(const ImageU8& img) {
  ImageU8 t(img.height, img.width, 1);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) t.at(y, x) = img.at(x, y);
  }
  return t;
}

// Plans dominated by vertical walls merge better column first; keep the smaller cover.
std::vector<PixelRect> MergeRects(const ImageU8& cells, uint8_t want) {
  std::vector<PixelRect> rows = MergeRectsRowFirst(cells, want);
  std::vector<PixelRect> cols = MergeRectsRowFirst(Transposed(cells), want);
  if (rows.size() <= cols.size()) return rows;
  for (PixelRect& r : cols) r = {r.y0, r.x0, r.y1, r.x1};
  return cols;
}

// Horizontal quad over `r` at height y; up = true faces +y (counter-clockwise seen from above).
void AddHorizontalQuad(Mesh& m, const PixelRect& r, const FloorPlanConfig& c, float y, bool up,
                       uint32_t material, const TriangleLabel& label) {
  const float s = c.resolution_m_per_px;
  const float x0 = c.origin.x() + r.x0 * s, x1 = c.origin.x() + r.x1 * s;
  const float z0 = c.origin.z() + r.y0 * s, z1 = c.origin.z() + r.y1 * s;
  const uint32_t b = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(x0, y, z0);
  m.vertices.emplace_back(x0, y, z1);
  m.vertices.emplace_back(x1, y, z1);
  m.vertices.emplace_back(x1, y, z0);
  if (up) {
    m.triangles.push_back({b, b + 1, b + 2});
    m.triangles.push_back({b, b + 2, b + 3});
  } else {
    m.triangles.push_back({b, b + 2, b + 1});
    m.triangles.push_back({b, b + 3, b + 2});
  }
  for (int k = 0; k < 2; ++k) {
    m.triangle_material.push_back(material);
    m.triangle_labels.push_back(label);
  }
}

Aabb WallBox(const PixelRect& r, const FloorPlanConfig& c) {
  const float s = c.resolution_m_per_px;
  Aabb box;
  box.Extend(Vec3f(c.origin.x() + r.x0 * s, c.origin.y(), c.origin.z() + r.y0 * s));
  box.Extend(
      Vec3f(c.origin.x() + r.x1 * s, c.origin.y() + c.wall_height_m, c.origin.z() + r.y1 * s));
  return box;
}

// A box whose top faces down. Recast marks triangles walkable by their normal, so an up-facing
// top would turn every wall wider than two agent radii into a navmesh island at wall height
// (the Stage plans have 0.2-0.8 m walls); facing down it is an obstacle only, like a wall
// under a ceiling. Renderers that cull back faces see the top as open from above.
void AddWall(Mesh& m, const Aabb& box, uint32_t material, const TriangleLabel& label) {
  const size_t first = m.triangles.size();
  m.AddBox(box, material, label);
  for (size_t t = first; t < m.triangles.size(); ++t) {
    auto& tri = m.triangles[t];
    const Vec3f& a = m.vertices[tri[0]];
    const Vec3f n = (m.vertices[tri[1]] - a).cross(m.vertices[tri[2]] - a);
    if (n.y() > 0.0f) std::swap(tri[1], tri[2]);
  }
}

// Cell classes after treat_unknown_as: kFree, kOccupied, or kUnknown meaning void.
ImageU8 ResolveUnknown(ImageU8 cells, UnknownAs as) {
  const uint8_t unknown = static_cast<uint8_t>(PlanCell::kUnknown);
  const uint8_t to = as == UnknownAs::kWall   ? static_cast<uint8_t>(PlanCell::kOccupied)
                     : as == UnknownAs::kFree ? static_cast<uint8_t>(PlanCell::kFree)
                                              : unknown;
  for (uint8_t& v : cells.data) {
    if (v == unknown) v = to;
  }
  return cells;
}

double BorderFreeFraction(const ImageU8& cells) {
  const uint8_t free = static_cast<uint8_t>(PlanCell::kFree);
  size_t n = 0, border = 0;
  for (int y = 0; y < cells.height; ++y) {
    for (int x = 0; x < cells.width; ++x) {
      if (x > 0 && y > 0 && x + 1 < cells.width && y + 1 < cells.height) continue;
      ++border;
      n += cells.at(x, y) == free ? 1 : 0;
    }
  }
  return static_cast<double>(n) / static_cast<double>(border);
}

// Free pixels reachable from the image border through free pixels (4-neighbourhood) become
// void; returns how many.
size_t VoidTheOutside(ImageU8* cells) {
  const uint8_t free = static_cast<uint8_t>(PlanCell::kFree);
  const uint8_t outside = static_cast<uint8_t>(PlanCell::kUnknown);
  const int w = cells->width, h = cells->height;
  std::vector<std::pair<int, int>> stack;
  size_t count = 0;
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h || cells->at(x, y) != free) return;
    cells->at(x, y) = outside;
    ++count;
    stack.emplace_back(x, y);
  };
  for (int x = 0; x < w; ++x) {
    visit(x, 0);
    visit(x, h - 1);
  }
  for (int y = 0; y < h; ++y) {
    visit(0, y);
    visit(w - 1, y);
  }
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    visit(x + 1, y);
    visit(x - 1, y);
    visit(x, y + 1);
    visit(x, y - 1);
  }
  return count;
}

}  // namespace

UnknownAs ParseUnknownAs(const std::string& name) {
  if (name == "wall") return UnknownAs::kWall;
  if (name == "free") return UnknownAs::kFree;
  if (name == "void") return UnknownAs::kVoid;
  throw ConfigError("floorplan.treat_unknown_as",
                    "expected wall, free or void, got '" + name + "'");
}

OutsideAs ParseOutsideAs(const std::string& name) {
  if (name == "auto") return OutsideAs::kAuto;
  if (name == "void") return OutsideAs::kVoid;
  if (name == "free") return OutsideAs::kFree;
  throw ConfigError("floorplan.outside", "expected auto, void or free, got '" + name + "'");
}

void FloorPlanConfig::Validate() const {
  RequirePositiveFinite("floorplan.resolution_m_per_px", resolution_m_per_px);
  RequirePositiveFinite("floorplan.wall_height_m", wall_height_m);
  if (!AllFinite(origin)) throw ConfigError("floorplan.origin", "must be finite");
  if (!(free_thresh >= 0.0f && free_thresh <= occupied_thresh && occupied_thresh <= 1.0f)) {
    throw ConfigError("floorplan.free_thresh",
                      "need 0 <= free_thresh <= occupied_thresh <= 1 (ROS defaults 0.196, 0.65)");
  }
}

ImageU8 ClassifyOccupancy(const ImageU8& image, const FloorPlanConfig& config) {
  SAFEVLN_CHECK(image.width > 0 && image.height > 0 && image.channels >= 1);
  // Grey + alpha and RGB + alpha: alpha (the last channel) does not count, as in map_server.
  const int colour =
      image.channels == 2 || image.channels == 4 ? image.channels - 1 : image.channels;
  ImageU8 cells(image.width, image.height, 1);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      double sum = 0;
      for (int c = 0; c < colour; ++c) sum += image.at(x, y, c);
      const double value = sum / colour;
      const double p = config.negate ? value / 255.0 : (255.0 - value) / 255.0;
      const PlanCell cell = p > config.occupied_thresh ? PlanCell::kOccupied
                            : p < config.free_thresh   ? PlanCell::kFree
                                                       : PlanCell::kUnknown;
      cells.at(x, y) = static_cast<uint8_t>(cell);
    }
  }
  return cells;
}

Mesh ExtrudeFloorPlan(const ImageU8& occupancy, const FloorPlanConfig& config,
                      FloorPlanStats* stats) {
  config.Validate();
  ImageU8 cells = ResolveUnknown(ClassifyOccupancy(occupancy, config), config.treat_unknown_as);
  const double border_free = BorderFreeFraction(cells);
  const bool void_outside =
      config.outside == OutsideAs::kVoid ||
      (config.outside == OutsideAs::kAuto && border_free >= kAutoOutsideBorderFreeFraction);
  const size_t outside_px = void_outside ? VoidTheOutside(&cells) : 0;
  const std::vector<PixelRect> walls = MergeRects(cells, static_cast<uint8_t>(PlanCell::kOccupied));
  const std::vector<PixelRect> floors = MergeRects(cells, static_cast<uint8_t>(PlanCell::kFree));

  Mesh m;
  const uint32_t wall_mat = m.AddMaterial("wall", Vec3f(0.85f, 0.83f, 0.78f));
  const uint32_t floor_mat = m.AddMaterial("floor", Vec3f(0.55f, 0.45f, 0.35f));
  const TriangleLabel wall_label{0, m.ClassId("wall"), -1};
  const TriangleLabel floor_label{1, m.ClassId("floor"), -1};
  for (const PixelRect& r : walls) AddWall(m, WallBox(r, config), wall_mat, wall_label);
  for (const PixelRect& r : floors) {
    AddHorizontalQuad(m, r, config, config.origin.y(), true, floor_mat, floor_label);
  }
  if (config.ceiling) {
    const uint32_t ceiling_mat = m.AddMaterial("ceiling", Vec3f(0.95f, 0.95f, 0.95f));
    const TriangleLabel ceiling_label{2, m.ClassId("ceiling"), -1};
    const float y = config.origin.y() + config.wall_height_m;
    for (const PixelRect& r : floors) {
      AddHorizontalQuad(m, r, config, y, false, ceiling_mat, ceiling_label);
    }
  }
  if (stats) {
    *stats = FloorPlanStats();
    for (uint8_t v : cells.data) {
      if (v == static_cast<uint8_t>(PlanCell::kFree))
        ++stats->free_px;
      else if (v == static_cast<uint8_t>(PlanCell::kOccupied))
        ++stats->occupied_px;
      else
        ++stats->void_px;
    }
    stats->outside_px = outside_px;
    stats->border_free_fraction = border_free;
    stats->wall_boxes = walls.size();
    stats->floor_rects = floors.size();
  }
  return m;
}

ImageU8 LoadOccupancyImage(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  // PGM ourselves (strict about truncation); anything else through stb, channels as stored
  // since ClassifyOccupancy averages colours like map_server.
  ImageU8 img = scene_internal::LooksLikePgm(bytes) ? scene_internal::DecodePgm(path, bytes)
                                                    : ReadImage8(path, 0);
  if (img.width <= 0 || img.height <= 0) ThrowInput(path, "image", "empty image");
  return img;
}

}  // namespace safevln
