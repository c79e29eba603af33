// Internal state of safevln::NavMesh. The only place (with the .cc files of this directory)
// that sees Recast/Detour types; nothing outside src/navmesh includes it.
#pragma once

#include <DetourNavMesh.h>
#include <DetourNavMeshQuery.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safevln/navmesh/navmesh.h"

namespace safevln {
namespace navmesh_internal {

// habitat-sim's PolyFlags::POLYFLAGS_DISABLED; replaces the walkable flag of zero-area polys.
constexpr uint16_t kPolyFlagDisabled = 0x10;
// Habitat's findNearestPoly search box; the surface can sit a cell height above the floor.
constexpr float kSnapHalfExtents[3] = {2.0f, 4.0f, 2.0f};
constexpr int kQueryNodePool = 2048;
constexpr int kMaxPathPolys = 256;
constexpr float kMinPolyArea = 1e-5f;

struct DtNavMeshDeleter {
  void operator()(dtNavMesh* nav) const { dtFreeNavMesh(nav); }
};
struct DtQueryDeleter {
  void operator()(dtNavMeshQuery* query) const { dtFreeNavMeshQuery(query); }
};
using DtNavMeshPtr = std::unique_ptr<dtNavMesh, DtNavMeshDeleter>;

struct PolyInfo {
  dtPolyRef ref = 0;
  int island = -1;    // -1: disabled or never reachable by queries
  double area = 0.0;  // 3-D area of its detail triangles
};

// Area-weighted sampler over a set of polygons (indices into NavMeshState::polys).
struct PolySampler {
  std::vector<int> polys;
  std::vector<double> cumulative_area;
  double total() const { return cumulative_area.empty() ? 0.0 : cumulative_area.back(); }
};

struct NavMeshState {
  NavMeshSettings settings;
  std::optional<Mesh> source;  // present when built from a mesh: needed to carve obstacles
  std::map<int, NavObstacle> obstacles;
  int next_obstacle_id = 0;

  DtNavMeshPtr nav;  // null when every walkable cell was carved away
  std::unique_ptr<dtNavMeshQuery, DtQueryDeleter> query;
  dtQueryFilter filter;

  std::vector<int> tile_offset;  // tile index -> index of its first polygon in `polys`
  std::vector<PolyInfo> polys;
  std::vector<PolySampler> islands;  // sorted by decreasing area
  PolySampler all;

  // Index into `polys`, -1 for an invalid ref.
  int PolyIndex(dtPolyRef ref) const;
  int IslandOfRef(dtPolyRef ref) const;
};

// Recast pipeline with Habitat's parameters; obstacles are marked unwalkable before erosion so
// they are inflated by the agent radius. Returns null (and the reason) when no polygon results.
DtNavMeshPtr BuildDetourMesh(const Mesh& mesh, const NavMeshSettings& settings,
                             const std::map<int, NavObstacle>& obstacles, std::string* why);

// After `nav` changed: disables zero-area polygons, floods islands, creates the query object.
void IndexNavMesh(NavMeshState& state);

// findNearestPoly with Habitat's extents. False for non-finite input or when nothing is near.
bool SnapToPoly(const NavMeshState& state, const Vec3f& p, dtPolyRef* ref, Vec3f* snapped);

// Detail triangles of one polygon as 3 vertex pointers each.
struct DetailTriangle {
  const float* v[3];
};
std::vector<DetailTriangle> PolyDetailTriangles(const dtMeshTile& tile, int poly_index);
double TriangleArea(const DetailTriangle& t);

}  // namespace navmesh_internal
}  // namespace safevln
