// Navigation mesh (Recast/Detour behind a pimpl) with Habitat-compatible semantics:
// snapping, geodesic distance, try_step with and without sliding, islands, .navmesh files and
// dynamic obstacles. All positions are float32 in the Habitat world frame (y up, metres).
//
// Not thread-safe: queries share one dtNavMeshQuery (its node pool is scratch state). Use one
// NavMesh per thread, or Load() it once per thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh_settings.h"
#include "safevln/scene/mesh.h"

namespace safevln {

namespace navmesh_internal {
struct NavMeshState;
}  // namespace navmesh_internal

// A dynamic obstacle carved out of the walkable area (and inflated by the agent radius).
struct NavObstacle {
  enum class Shape { kCylinder, kBox };
  Shape shape = Shape::kCylinder;
  Vec3f base_center = Vec3f::Zero();  // cylinder: centre of the bottom disc
  float radius = 0.0f;                // cylinder
  float height = 0.0f;                // cylinder
  Aabb box;                           // box

  static NavObstacle Cylinder(const Vec3f& base_center, float radius, float height);
  static NavObstacle Box(const Aabb& box);
};

class NavMesh {
 public:
  // Voxelises `mesh` with Recast and builds a single-tile Detour navmesh. Keeps a copy of the
  // mesh so that obstacles can be added later. Throws ConfigError for bad settings and
  // InputError(field "navmesh") when the mesh yields no walkable polygon.
  static NavMesh Build(const Mesh& mesh, const NavMeshSettings& settings = NavMeshSettings());

  // Reads a Habitat .navmesh file (versions 1 and 2; gzip is undone transparently). Throws
  // InputError naming the file on a missing file, wrong magic, unsupported version, truncated
  // data, Detour tile data it rejects, or no navigable polygon.
  static NavMesh Load(const std::string& path);

  NavMesh(NavMesh&&) noexcept;
  NavMesh& operator=(NavMesh&&) noexcept;
  ~NavMesh();

  // Writes a version-1 .navmesh ('MSET', the format habitat-sim 0.1.7 reads), atomically
  // (gzipped when the path ends in ".gz"). Carved obstacles are part of the written tile.
  void Save(const std::string& path) const;

  // Settings used to build the mesh (for v1 files: the defaults, like habitat-sim assumes).
  const NavMeshSettings& settings() const;

  // Nearest navmesh point (findNearestPoly, half extents {2, 4, 2}); nullopt when none/NaN.
  std::optional<Vec3f> Snap(const Vec3f& p) const;
  // Snap succeeds, |dy| <= 0.5 and the horizontal offset is <= 1 cm.
  bool IsNavigable(const Vec3f& p) const;

  // Island (connected component) of the snapped point, -1 when it cannot be snapped. Islands
  // are numbered by decreasing area (0 = largest), ties by polygon order.
  int IslandOf(const Vec3f& p) const;
  int NumIslands() const;
  // Areas in m2: 3-D area of the Detour detail triangles of enabled polygons (what habitat-sim
  // sums), not the horizontal projection.
  double IslandArea(int island) const;
  double NavigableArea() const;

  // Habitat geodesic distance: findPath between the snapped points, findStraightPath between
  // the raw points, sum of 3-D segment lengths. +infinity when a point cannot be snapped, the
  // points are on different islands, the path is partial or exceeds 256 polygons/points.
  float GeodesicDistance(const Vec3f& a, const Vec3f& b) const;
  // The straight path used by GeodesicDistance (empty exactly when that distance is infinite).
  std::vector<Vec3f> StraightPath(const Vec3f& a, const Vec3f& b) const;

  // Distance from the snapped point to the nearest navmesh boundary within max_radius
  // (max_radius when none is closer; +infinity when `p` cannot be snapped, like habitat-sim).
  float DistanceToClosestObstacle(const Vec3f& p, float max_radius = 2.0f) const;

  // Habitat try_step (references.md section 2). Returns `start` unchanged when either point
  // cannot be snapped or they are on different islands. Without sliding the move stops 1 mm
  // before the first boundary crossed by the straight segment (Detour raycast).
  Vec3f TryStep(const Vec3f& start, const Vec3f& end, bool allow_sliding = true) const;

  // Uniform (area-weighted) random point on the navmesh, or on one island when island >= 0.
  // Deterministic given the Rng state (Detour's findRandomPoint and its global C callback are
  // not used). Aborts on an island index out of range or when obstacles carved away every
  // polygon.
  Vec3f RandomNavigablePoint(Rng& rng, int island = -1) const;

  // Dynamic obstacles: carved into the walkable area by a full rebuild from the stored source
  // mesh. Returns the obstacle id, or -1 when the navmesh has no source mesh (it was loaded
  // from a file); see CanEditObstacles(). Polygon refs/islands are renumbered by each change.
  int AddObstacle(const NavObstacle& obstacle);
  // Returns false for an unknown id.
  bool RemoveObstacle(int id);
  int NumObstacles() const;
  bool CanEditObstacles() const;

  // Number of Detour polygons (including ones disabled for zero area).
  int NumPolygons() const;

 private:
  explicit NavMesh(std::unique_ptr<navmesh_internal::NavMeshState> state);
  std::unique_ptr<navmesh_internal::NavMeshState> state_;
};

}  // namespace safevln
