// NavMesh lifetime, building, island/area accessors, sampling and dynamic obstacles.
#include "safevln/navmesh/navmesh.h"

#include <algorithm>
#include <utility>

#include "navmesh_state.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

using navmesh_internal::NavMeshState;

NavObstacle NavObstacle::Cylinder(const Vec3f& base_center, float radius, float height) {
  NavObstacle o;
  o.shape = Shape::kCylinder;
  o.base_center = base_center;
  o.radius = radius;
  o.height = height;
  return o;
}

NavObstacle NavObstacle::Box(const Aabb& box) {
  NavObstacle o;
  o.shape = Shape::kBox;
  o.box = box;
  return o;
}

NavMesh::NavMesh(std::unique_ptr<NavMeshState> state) : state_(std::move(state)) {}
NavMesh::NavMesh(NavMesh&&) noexcept = default;
NavMesh& NavMesh::operator=(NavMesh&&) noexcept = default;
NavMesh::~NavMesh() = default;

NavMesh NavMesh::Build(const Mesh& mesh, const NavMeshSettings& settings) {
  settings.Validate();
  mesh.CheckConsistent();
  for (const Vec3f& v : mesh.vertices) {
    if (!AllFinite(v)) ThrowInput("", "navmesh", "mesh has a non-finite vertex (NaN/inf)");
  }
  auto state = std::make_unique<NavMeshState>();
  state->settings = settings;
  std::string why;
  state->nav = navmesh_internal::BuildDetourMesh(mesh, settings, state->obstacles, &why);
  if (!state->nav) ThrowInput("", "navmesh", why);
  navmesh_internal::IndexNavMesh(*state);
  if (state->all.polys.empty()) ThrowInput("", "navmesh", "no navigable area (all polygons "
                                                          "have zero area)");
  state->source = mesh;
  return NavMesh(std::move(state));
}

const NavMeshSettings& NavMesh::settings() const { return state_->settings; }

int NavMesh::NumIslands() const { return static_cast<int>(state_->islands.size()); }

double NavMesh::IslandArea(int island) const {
  if (island < 0 || island >= NumIslands()) return 0.0;
  return state_->islands[island].total();
}

double NavMesh::NavigableArea() const { return state_->all.total(); }

int NavMesh::NumPolygons() const { return static_cast<int>(state_->polys.size()); }

Vec3f NavMesh::RandomNavigablePoint(Rng& rng, int island) const {
  SAFEVLN_CHECK(island >= -1 && island < NumIslands());
  const navmesh_internal::PolySampler& sampler =
      island < 0 ? state_->all : state_->islands[island];
  SAFEVLN_CHECK(sampler.total() > 0.0);
  const double u = rng.Uniform() * sampler.total();
  auto it = std::upper_bound(sampler.cumulative_area.begin(), sampler.cumulative_area.end(), u);
  const size_t k = std::min<size_t>(it - sampler.cumulative_area.begin(), sampler.polys.size() - 1);
  const navmesh_internal::PolyInfo& info = state_->polys[sampler.polys[k]];

  const dtMeshTile* tile = nullptr;
  const dtPoly* poly = nullptr;
  state_->nav->getTileAndPolyByRefUnsafe(info.ref, &tile, &poly);
  const int poly_index = static_cast<int>(poly - tile->polys);
  const auto tris = navmesh_internal::PolyDetailTriangles(*tile, poly_index);
  // Pick a detail triangle by area, then a uniform point in it (square-root barycentrics).
  double pick = rng.Uniform() * info.area;
  size_t t = 0;
  for (; t + 1 < tris.size(); ++t) {
    pick -= navmesh_internal::TriangleArea(tris[t]);
    if (pick < 0.0) break;
  }
  const double r1 = std::sqrt(rng.Uniform()), r2 = rng.Uniform();
  const double w0 = 1.0 - r1, w1 = r1 * (1.0 - r2), w2 = r1 * r2;
  Vec3f p;
  for (int d = 0; d < 3; ++d) {
    p[d] = static_cast<float>(w0 * tris[t].v[0][d] + w1 * tris[t].v[1][d] + w2 * tris[t].v[2][d]);
  }
  return p;
}

bool NavMesh::CanEditObstacles() const { return state_->source.has_value(); }

int NavMesh::NumObstacles() const { return static_cast<int>(state_->obstacles.size()); }

namespace {

void RebuildWithObstacles(NavMeshState& s) {
  std::string why;
  // An obstacle may legitimately carve away everything: keep an empty (query-less) navmesh.
  s.nav = navmesh_internal::BuildDetourMesh(*s.source, s.settings, s.obstacles, &why);
  navmesh_internal::IndexNavMesh(s);
}

}  // namespace

int NavMesh::AddObstacle(const NavObstacle& o) {
  if (!CanEditObstacles()) return -1;
  if (o.shape == NavObstacle::Shape::kCylinder) {
    SAFEVLN_CHECK(AllFinite(o.base_center) && o.radius > 0.0f && o.height > 0.0f);
  } else {
    SAFEVLN_CHECK(AllFinite(o.box.min) && AllFinite(o.box.max) && !o.box.Empty());
  }
  const int id = state_->next_obstacle_id++;
  state_->obstacles[id] = o;
  RebuildWithObstacles(*state_);
  return id;
}

bool NavMesh::RemoveObstacle(int id) {
  if (!CanEditObstacles() || state_->obstacles.erase(id) == 0) return false;
  RebuildWithObstacles(*state_);
  return true;
}

}  // namespace safevln
