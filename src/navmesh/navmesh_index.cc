// Per-polygon bookkeeping after a build or load: zero-area polygons disabled, islands flooded
// over the polygon links, area-weighted samplers, and the shared query object.
#include <algorithm>
#include <deque>
#include <numeric>

#include "navmesh_state.h"
#include "safevln/core/check.h"

namespace safevln {
namespace navmesh_internal {

std::vector<DetailTriangle> PolyDetailTriangles(const dtMeshTile& tile, int poly_index) {
  const dtPoly& poly = tile.polys[poly_index];
  std::vector<DetailTriangle> out;
  if (poly.getType() == DT_POLYTYPE_OFFMESH_CONNECTION || tile.detailMeshes == nullptr) {
    return out;
  }
  const dtPolyDetail& pd = tile.detailMeshes[poly_index];
  out.resize(pd.triCount);
  for (int j = 0; j < pd.triCount; ++j) {
    const unsigned char* t = &tile.detailTris[(pd.triBase + j) * 4];
    for (int k = 0; k < 3; ++k) {
      out[j].v[k] = t[k] < poly.vertCount
                        ? &tile.verts[poly.verts[t[k]] * 3]
                        : &tile.detailVerts[(pd.vertBase + (t[k] - poly.vertCount)) * 3];
    }
  }
  return out;
}

double TriangleArea(const DetailTriangle& t) {
  const Vec3d a(t.v[0][0], t.v[0][1], t.v[0][2]);
  const Vec3d b(t.v[1][0], t.v[1][1], t.v[1][2]);
  const Vec3d c(t.v[2][0], t.v[2][1], t.v[2][2]);
  return 0.5 * (b - a).cross(c - a).norm();
}

int NavMeshState::PolyIndex(dtPolyRef ref) const {
  if (!nav || ref == 0) return -1;
  unsigned int salt = 0, it = 0, ip = 0;
  nav->decodePolyId(ref, salt, it, ip);
  if (it >= tile_offset.size() || tile_offset[it] < 0) return -1;
  const int idx = tile_offset[it] + static_cast<int>(ip);
  if (idx >= static_cast<int>(polys.size()) || polys[idx].ref != ref) return -1;
  return idx;
}

int NavMeshState::IslandOfRef(dtPolyRef ref) const {
  const int idx = PolyIndex(ref);
  return idx < 0 ? -1 : polys[idx].island;
}

bool SnapToPoly(const NavMeshState& state, const Vec3f& p, dtPolyRef* ref, Vec3f* snapped) {
  if (!state.query || !AllFinite(p)) return false;
  dtPolyRef r = 0;
  float out[3];
  const dtStatus st =
      state.query->findNearestPoly(p.data(), kSnapHalfExtents, &state.filter, &r, out);
  if (dtStatusFailed(st) || r == 0) return false;
  *ref = r;
  *snapped = Vec3f(out[0], out[1], out[2]);
  return true;
}

namespace {

// Lists every polygon; disables (habitat-sim: setPolyFlags DISABLED) the ones with no area.
void CollectPolys(NavMeshState& s) {
  dtNavMesh* nav = s.nav.get();
  const dtNavMesh* cnav = nav;
  s.tile_offset.assign(nav->getMaxTiles(), -1);
  for (int it = 0; it < nav->getMaxTiles(); ++it) {
    const dtMeshTile* tile = cnav->getTile(it);
    if (tile == nullptr || tile->header == nullptr) continue;
    s.tile_offset[it] = static_cast<int>(s.polys.size());
    const dtPolyRef base = nav->getPolyRefBase(tile);
    for (int ip = 0; ip < tile->header->polyCount; ++ip) {
      PolyInfo info;
      info.ref = base | static_cast<dtPolyRef>(ip);
      for (const DetailTriangle& t : PolyDetailTriangles(*tile, ip)) info.area += TriangleArea(t);
      if (tile->polys[ip].getType() == DT_POLYTYPE_GROUND && info.area < kMinPolyArea) {
        nav->setPolyFlags(info.ref, kPolyFlagDisabled);
      }
      s.polys.push_back(info);
    }
  }
}

// Breadth-first flood over links between polygons that pass the query filter.
std::vector<std::vector<int>> FloodIslands(NavMeshState& s) {
  const dtNavMesh* nav = s.nav.get();
  std::vector<std::vector<int>> islands;
  std::vector<char> seen(s.polys.size(), 0);
  auto usable = [&](int idx) {
    const dtMeshTile* tile = nullptr;
    const dtPoly* poly = nullptr;
    if (dtStatusFailed(nav->getTileAndPolyByRef(s.polys[idx].ref, &tile, &poly))) return false;
    // dtQueryFilter::passFilter is inline in Detour's .cpp (not exported): same test here.
    return poly->getType() == DT_POLYTYPE_GROUND &&
           (poly->flags & s.filter.getIncludeFlags()) != 0 &&
           (poly->flags & s.filter.getExcludeFlags()) == 0;
  };
  for (int start = 0; start < static_cast<int>(s.polys.size()); ++start) {
    if (seen[start] || !usable(start)) continue;
    std::vector<int> members;
    std::deque<int> open{start};
    seen[start] = 1;
    while (!open.empty()) {
      const int cur = open.front();
      open.pop_front();
      members.push_back(cur);
      const dtMeshTile* tile = nullptr;
      const dtPoly* poly = nullptr;
      nav->getTileAndPolyByRefUnsafe(s.polys[cur].ref, &tile, &poly);
      for (unsigned int k = poly->firstLink; k != DT_NULL_LINK; k = tile->links[k].next) {
        const int nb = s.PolyIndex(tile->links[k].ref);
        if (nb < 0 || seen[nb] || !usable(nb)) continue;
        seen[nb] = 1;
        open.push_back(nb);
      }
    }
    islands.push_back(std::move(members));
  }
  return islands;
}

PolySampler MakeSampler(const NavMeshState& s, std::vector<int> polys) {
  std::sort(polys.begin(), polys.end());
  PolySampler out;
  double acc = 0.0;
  for (int idx : polys) {
    acc += s.polys[idx].area;
    out.cumulative_area.push_back(acc);
  }
  out.polys = std::move(polys);
  return out;
}

}  // namespace

void IndexNavMesh(NavMeshState& s) {
  s.query.reset();
  s.tile_offset.clear();
  s.polys.clear();
  s.islands.clear();
  s.all = PolySampler();
  s.filter.setIncludeFlags(s.settings.walkable_flag);
  s.filter.setExcludeFlags(kPolyFlagDisabled);
  if (!s.nav) return;
  CollectPolys(s);
  std::vector<std::vector<int>> islands = FloodIslands(s);
  std::vector<PolySampler> samplers;
  for (auto& members : islands) samplers.push_back(MakeSampler(s, std::move(members)));
  std::stable_sort(
      samplers.begin(), samplers.end(),
      [](const PolySampler& a, const PolySampler& b) { return a.total() > b.total(); });
  std::vector<int> all;
  for (size_t i = 0; i < samplers.size(); ++i) {
    for (int idx : samplers[i].polys) {
      s.polys[idx].island = static_cast<int>(i);
      all.push_back(idx);
    }
  }
  s.islands = std::move(samplers);
  s.all = MakeSampler(s, std::move(all));
  s.query.reset(dtAllocNavMeshQuery());
  SAFEVLN_CHECK(s.query != nullptr);
  SAFEVLN_CHECK(dtStatusSucceed(s.query->init(s.nav.get(), kQueryNodePool)));
}

}  // namespace navmesh_internal
}  // namespace safevln
