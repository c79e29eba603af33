// Recast voxelisation -> Detour tile, following habitat-sim's PathFinder::build step by step so
// that the navigable area matches the reference simulator's.
#include <DetourNavMeshBuilder.h>
#include <Recast.h>

#include <cmath>

#include "navmesh_state.h"

namespace safevln {
namespace navmesh_internal {
namespace {

template <typename T, void (*Free)(T*)>
struct RcDeleter {
  void operator()(T* p) const { Free(p); }
};
using HeightfieldPtr = std::unique_ptr<rcHeightfield, RcDeleter<rcHeightfield, rcFreeHeightField>>;
using CompactPtr =
    std::unique_ptr<rcCompactHeightfield,
                    RcDeleter<rcCompactHeightfield, rcFreeCompactHeightfield>>;
using ContoursPtr = std::unique_ptr<rcContourSet, RcDeleter<rcContourSet, rcFreeContourSet>>;
using PolyMeshPtr = std::unique_ptr<rcPolyMesh, RcDeleter<rcPolyMesh, rcFreePolyMesh>>;
using DetailPtr =
    std::unique_ptr<rcPolyMeshDetail, RcDeleter<rcPolyMeshDetail, rcFreePolyMeshDetail>>;

rcConfig MakeConfig(const NavMeshSettings& s, const Aabb& bounds) {
  rcConfig cfg{};
  cfg.cs = s.cell_size;
  cfg.ch = s.cell_height;
  cfg.walkableSlopeAngle = s.agent_max_slope_deg;
  cfg.walkableHeight = static_cast<int>(std::ceil(s.agent_height / cfg.ch));
  cfg.walkableClimb = static_cast<int>(std::floor(s.agent_max_climb / cfg.ch));
  cfg.walkableRadius = static_cast<int>(std::ceil(s.agent_radius / cfg.cs));
  cfg.maxEdgeLen = static_cast<int>(s.edge_max_len / s.cell_size);
  cfg.maxSimplificationError = s.edge_max_error;
  cfg.minRegionArea = static_cast<int>(s.region_min_size * s.region_min_size);
  cfg.mergeRegionArea = static_cast<int>(s.region_merge_size * s.region_merge_size);
  cfg.maxVertsPerPoly = s.verts_per_poly;
  cfg.detailSampleDist = s.detail_sample_dist < 0.9f ? 0.0f : s.cell_size * s.detail_sample_dist;
  cfg.detailSampleMaxError = s.cell_height * s.detail_sample_max_error;
  for (int k = 0; k < 3; ++k) {
    cfg.bmin[k] = bounds.min[k];
    cfg.bmax[k] = bounds.max[k];
  }
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  return cfg;
}

// Marks obstacle cells unwalkable. The marked slab starts one cell height below the base so
// that the floor span under an obstacle standing on the floor is always caught.
void CarveObstacles(rcContext* ctx, const std::map<int, NavObstacle>& obstacles, float ch,
                    rcCompactHeightfield* chf) {
  for (const auto& [id, o] : obstacles) {
    if (o.shape == NavObstacle::Shape::kCylinder) {
      const float pos[3] = {o.base_center.x(), o.base_center.y() - ch, o.base_center.z()};
      rcMarkCylinderArea(ctx, pos, o.radius, o.height + ch, RC_NULL_AREA, *chf);
    } else {
      const float bmin[3] = {o.box.min.x(), o.box.min.y() - ch, o.box.min.z()};
      const float bmax[3] = {o.box.max.x(), o.box.max.y(), o.box.max.z()};
      rcMarkBoxArea(ctx, bmin, bmax, RC_NULL_AREA, *chf);
    }
  }
}

// Voxelises, filters, carves and builds the compact heightfield with regions.
CompactPtr BuildRegions(rcContext* ctx, const rcConfig& cfg, const NavMeshSettings& s,
                        const Mesh& mesh, const std::map<int, NavObstacle>& obstacles) {
  std::vector<float> verts;
  verts.reserve(mesh.vertices.size() * 3);
  for (const Vec3f& v : mesh.vertices) verts.insert(verts.end(), {v.x(), v.y(), v.z()});
  std::vector<int> tris;
  tris.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    for (uint32_t i : t) tris.push_back(static_cast<int>(i));
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  const int nt = static_cast<int>(mesh.triangles.size());

  HeightfieldPtr solid(rcAllocHeightfield());
  if (!solid || !rcCreateHeightfield(ctx, *solid, cfg.width, cfg.height, cfg.bmin, cfg.bmax,
                                     cfg.cs, cfg.ch)) {
    return nullptr;
  }
  std::vector<unsigned char> areas(nt, 0);
  rcMarkWalkableTriangles(ctx, cfg.walkableSlopeAngle, verts.data(), nv, tris.data(), nt,
                          areas.data());
  if (!rcRasterizeTriangles(ctx, verts.data(), nv, tris.data(), areas.data(), nt, *solid,
                            cfg.walkableClimb)) {
    return nullptr;
  }
  if (s.filter_low_hanging_obstacles) {
    rcFilterLowHangingWalkableObstacles(ctx, cfg.walkableClimb, *solid);
  }
  if (s.filter_ledge_spans) rcFilterLedgeSpans(ctx, cfg.walkableHeight, cfg.walkableClimb, *solid);
  if (s.filter_walkable_low_height_spans) {
    rcFilterWalkableLowHeightSpans(ctx, cfg.walkableHeight, *solid);
  }
  CompactPtr chf(rcAllocCompactHeightfield());
  if (!chf ||
      !rcBuildCompactHeightfield(ctx, cfg.walkableHeight, cfg.walkableClimb, *solid, *chf)) {
    return nullptr;
  }
  solid.reset();
  CarveObstacles(ctx, obstacles, cfg.ch, chf.get());
  if (!rcErodeWalkableArea(ctx, cfg.walkableRadius, *chf)) return nullptr;
  // Watershed partitioning, as habitat-sim uses.
  if (!rcBuildDistanceField(ctx, *chf)) return nullptr;
  if (!rcBuildRegions(ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) return nullptr;
  return chf;
}

DtNavMeshPtr MakeDetourMesh(const rcConfig& cfg, const NavMeshSettings& s, rcPolyMesh* pmesh,
                            const rcPolyMeshDetail& dmesh, std::string* why) {
  for (int i = 0; i < pmesh->npolys; ++i) {
    if (pmesh->areas[i] == RC_WALKABLE_AREA) pmesh->areas[i] = 0;
    pmesh->flags[i] = s.walkable_flag;
  }
  dtNavMeshCreateParams params{};
  params.verts = pmesh->verts;
  params.vertCount = pmesh->nverts;
  params.polys = pmesh->polys;
  params.polyAreas = pmesh->areas;
  params.polyFlags = pmesh->flags;
  params.polyCount = pmesh->npolys;
  params.nvp = pmesh->nvp;
  params.detailMeshes = dmesh.meshes;
  params.detailVerts = dmesh.verts;
  params.detailVertsCount = dmesh.nverts;
  params.detailTris = dmesh.tris;
  params.detailTriCount = dmesh.ntris;
  params.walkableHeight = s.agent_height;
  params.walkableRadius = s.agent_radius;
  params.walkableClimb = s.agent_max_climb;
  rcVcopy(params.bmin, pmesh->bmin);
  rcVcopy(params.bmax, pmesh->bmax);
  params.cs = cfg.cs;
  params.ch = cfg.ch;
  params.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&params, &data, &size)) {
    *why = "Detour could not create the tile data (too many vertices?)";
    return nullptr;
  }
  DtNavMeshPtr nav(dtAllocNavMesh());
  if (!nav || dtStatusFailed(nav->init(data, size, DT_TILE_FREE_DATA))) {
    dtFree(data);
    *why = "Detour rejected the tile (too many polygons for 32-bit polygon refs?)";
    return nullptr;
  }
  return nav;
}

}  // namespace

DtNavMeshPtr BuildDetourMesh(const Mesh& mesh, const NavMeshSettings& settings,
                             const std::map<int, NavObstacle>& obstacles, std::string* why) {
  *why = "no navigable area (no walkable polygon after voxelisation and erosion)";
  if (mesh.triangles.empty()) {
    *why = "no navigable area (the mesh has no triangles)";
    return nullptr;
  }
  const rcConfig cfg = MakeConfig(settings, mesh.Bounds());
  if (cfg.width < 1 || cfg.height < 1) return nullptr;
  rcContext ctx(false);
  CompactPtr chf = BuildRegions(&ctx, cfg, settings, mesh, obstacles);
  if (!chf) {
    *why = "Recast failed while voxelising the mesh (out of memory?)";
    return nullptr;
  }
  ContoursPtr cset(rcAllocContourSet());
  if (!cset || !rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset)) {
    return nullptr;
  }
  PolyMeshPtr pmesh(rcAllocPolyMesh());
  if (!pmesh || !rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pmesh)) return nullptr;
  if (pmesh->npolys == 0) return nullptr;
  DetailPtr dmesh(rcAllocPolyMeshDetail());
  if (!dmesh || !rcBuildPolyMeshDetail(&ctx, *pmesh, *chf, cfg.detailSampleDist,
                                       cfg.detailSampleMaxError, *dmesh)) {
    *why = "Recast failed to build the detail mesh";
    return nullptr;
  }
  return MakeDetourMesh(cfg, settings, pmesh.get(), *dmesh, why);
}

}  // namespace navmesh_internal
}  // namespace safevln
