// Internal: a uniform-grid hash of ids by point or box, for neighbourhood queries over
// triangles (noise patches, free-space tests). Queries may report an id more than once.
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "safevln/core/math.h"

namespace safevln::scene_internal {

class SpatialHash {
 public:
  explicit SpatialHash(float cell_size) : inv_cell_(1.0f / cell_size) {}

  void InsertPoint(uint32_t id, const Vec3f& p) { cells_[Key(Cell(p))].push_back(id); }

  void InsertBox(uint32_t id, const Aabb& box) {
    ForEachCell(box, [&](uint64_t key) { cells_[key].push_back(id); });
  }

  template <typename F>
  void QueryBox(const Aabb& box, F&& f) const {
    ForEachCell(box, [&](uint64_t key) {
      const auto it = cells_.find(key);
      if (it == cells_.end()) return;
      for (uint32_t id : it->second) f(id);
    });
  }

  template <typename F>
  void QuerySphere(const Vec3f& c, float r, F&& f) const {
    Aabb box;
    box.Extend(c - Vec3f::Constant(r));
    box.Extend(c + Vec3f::Constant(r));
    QueryBox(box, f);
  }

 private:
  Vec3i Cell(const Vec3f& p) const {
    return Vec3i(static_cast<int>(std::floor(p.x() * inv_cell_)),
                 static_cast<int>(std::floor(p.y() * inv_cell_)),
                 static_cast<int>(std::floor(p.z() * inv_cell_)));
  }
  static uint64_t Key(const Vec3i& c) {
    constexpr int64_t kOffset = 1 << 20;
    constexpr uint64_t kMask = (1u << 21) - 1;
    return ((static_cast<uint64_t>(c.x() + kOffset) & kMask) << 42) |
           ((static_cast<uint64_t>(c.y() + kOffset) & kMask) << 21) |
           (static_cast<uint64_t>(c.z() + kOffset) & kMask);
  }
  template <typename F>
  void ForEachCell(const Aabb& box, F&& f) const {
    const Vec3i lo = Cell(box.min), hi = Cell(box.max);
    for (int x = lo.x(); x <= hi.x(); ++x) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int z = lo.z(); z <= hi.z(); ++z) f(Key(Vec3i(x, y, z)));
      }
    }
  }

  float inv_cell_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace safevln::scene_internal
