// Private to the render module: the Embree state behind RayScene.
#pragma once

#include <embree3/rtcore.h>

#include <map>
#include <memory>
#include <vector>

#include "safevln/render/ray_scene.h"

namespace safevln {

// Per-geometry data the hit lookup needs, indexed by Embree geometry id.
struct GeometryData {
  RTCGeometry geometry = nullptr;
  int obstacle_id = -1;
  std::vector<Vec3f> normals;  // unit CCW normals (zero for degenerate triangles)
  std::vector<Vec3f> albedo;
  std::vector<TriangleLabel> labels;
};

// Two levels: the static mesh lives in its own scene, instanced (identity transform) into the
// top-level scene next to the obstacles. Embree rebuilds every acceleration structure of a
// scene on commit, so this keeps AddObstacle/RemoveObstacle at ~0.1 ms instead of rebuilding
// the whole static BVH (~170 ms for 200k triangles).
struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;         // top level: the static instance + obstacles
  RTCScene static_scene = nullptr;  // the static mesh
  std::unique_ptr<GeometryData> static_data;
  std::vector<std::unique_ptr<GeometryData>> obstacles;  // by top-level Embree geometry id
  std::map<int, unsigned> obstacle_geometry;            // obstacle id -> geometry id
  int next_obstacle_id = 0;
  size_t num_static_triangles = 0;

  ~Impl();
  // Builds the Embree geometry of `mesh` and attaches it to `target`; returns its data and id.
  std::unique_ptr<GeometryData> Attach(RTCScene target, const Mesh& mesh, int obstacle_id,
                                       const TriangleLabel* label_override, unsigned* geom_id);
  // The data of a hit: inst_id is hit.instID[0] (valid for the static instance only).
  const GeometryData& Geometry(unsigned inst_id, unsigned geom_id) const {
    return inst_id != RTC_INVALID_GEOMETRY_ID ? *static_data : *obstacles[geom_id];
  }
};

// An intersect context whose filter culls back faces when asked.
void InitContext(FaceCulling culling, RTCIntersectContext* ctx);

// Closest hits of the valid lanes (valid[i] == -1) of `packet`, which holds rays with
// tfar set and geomID invalid. With kBack the result is that of full back-face culling.
void Intersect16(const int* valid, RTCScene scene, FaceCulling culling, RTCRayHit16* packet);
void Intersect1(RTCScene scene, FaceCulling culling, RTCRayHit* rayhit);

}  // namespace safevln
