// Point queries with habitat-sim's semantics (PathFinder::Impl: snapPoint, isNavigable,
// findPath, tryStep, distanceToClosestObstacle).
#include <cfloat>
#include <cmath>
#include <limits>

#include "navmesh_state.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {

using navmesh_internal::kMaxPathPolys;
using navmesh_internal::NavMeshState;
using navmesh_internal::SnapToPoly;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Stop distance before the first wall in no-sliding mode: far below a step (0.25 m) yet well
// above float resolution at house scale, so the stop point stays inside the polygon.
constexpr float kNoSlideBackoff = 1e-3f;
// habitat-sim's nudge toward the intended polygon after an infinitely thin wall.
constexpr float kIslandNudge = 1e-4f;

// Straight path between raw points over the A* corridor of the snapped points.
bool FindStraightPath(const NavMeshState& s, const Vec3f& a, const Vec3f& b,
                      std::vector<Vec3f>* points) {
  dtPolyRef ra = 0, rb = 0;
  Vec3f sa, sb;
  if (!SnapToPoly(s, a, &ra, &sa) || !SnapToPoly(s, b, &rb, &sb)) return false;
  if (sa == sb) {
    *points = {sa, sb};
    return true;
  }
  if (s.IslandOfRef(ra) != s.IslandOfRef(rb)) return false;
  dtPolyRef polys[kMaxPathPolys];
  int num_polys = 0;
  dtStatus st = s.query->findPath(ra, rb, sa.data(), sb.data(), &s.filter, polys, &num_polys,
                                  kMaxPathPolys);
  // Exact comparison on purpose: partial results and full buffers count as "no path".
  if (st != DT_SUCCESS || num_polys == 0) return false;
  float pts[kMaxPathPolys * 3];
  int num_points = 0;
  st = s.query->findStraightPath(a.data(), b.data(), polys, num_polys, pts, nullptr, nullptr,
                                 &num_points, kMaxPathPolys);
  if (st != DT_SUCCESS || num_points == 0) return false;
  points->resize(num_points);
  for (int i = 0; i < num_points; ++i) {
    (*points)[i] = Vec3f(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
  }
  return true;
}

// End point for the no-sliding mode: just before the first boundary the segment crosses.
Vec3f NoSlideTarget(const NavMeshState& s, dtPolyRef start_ref, const Vec3f& start,
                    const Vec3f& end) {
  dtRaycastHit hit{};
  if (dtStatusFailed(s.query->raycast(start_ref, start.data(), end.data(), &s.filter, 0, &hit))) {
    return start;
  }
  if (hit.t == FLT_MAX) return end;
  const Vec3f delta = end - start;
  const float horizontal = std::hypot(delta.x(), delta.z());
  const float t = horizontal > 0.0f ? std::max(0.0f, hit.t - kNoSlideBackoff / horizontal) : 0.0f;
  return start + t * delta;
}

Vec3f PolyCentre(const NavMeshState& s, dtPolyRef ref) {
  const dtMeshTile* tile = nullptr;
  const dtPoly* poly = nullptr;
  s.nav->getTileAndPolyByRefUnsafe(ref, &tile, &poly);
  Vec3f c = Vec3f::Zero();
  for (int i = 0; i < poly->vertCount; ++i) {
    const float* v = &tile->verts[poly->verts[i] * 3];
    c += Vec3f(v[0], v[1], v[2]);
  }
  return c / static_cast<float>(poly->vertCount);
}

}  // namespace

std::optional<Vec3f> NavMesh::Snap(const Vec3f& p) const {
  dtPolyRef ref = 0;
  Vec3f out;
  if (!SnapToPoly(*state_, p, &ref, &out)) return std::nullopt;
  return out;
}

bool NavMesh::IsNavigable(const Vec3f& p) const {
  const std::optional<Vec3f> s = Snap(p);
  if (!s) return false;
  return std::abs(s->y() - p.y()) <= 0.5f && std::hypot(s->x() - p.x(), s->z() - p.z()) <= 1e-2f;
}

int NavMesh::IslandOf(const Vec3f& p) const {
  dtPolyRef ref = 0;
  Vec3f out;
  if (!SnapToPoly(*state_, p, &ref, &out)) return -1;
  return state_->IslandOfRef(ref);
}

std::vector<Vec3f> NavMesh::StraightPath(const Vec3f& a, const Vec3f& b) const {
  std::vector<Vec3f> points;
  if (!FindStraightPath(*state_, a, b, &points)) points.clear();
  return points;
}

float NavMesh::GeodesicDistance(const Vec3f& a, const Vec3f& b) const {
  std::vector<Vec3f> points;
  if (!FindStraightPath(*state_, a, b, &points)) return kInf;
  float length = 0.0f;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

float NavMesh::DistanceToClosestObstacle(const Vec3f& p, float max_radius) const {
  dtPolyRef ref = 0;
  Vec3f snapped;
  if (!SnapToPoly(*state_, p, &ref, &snapped)) return kInf;
  float dist = max_radius;
  float hit_pos[3], hit_normal[3];
  if (dtStatusFailed(state_->query->findDistanceToWall(ref, snapped.data(), max_radius,
                                                       &state_->filter, &dist, hit_pos,
                                                       hit_normal))) {
    return max_radius;
  }
  return dist;
}

Vec3f NavMesh::TryStep(const Vec3f& start, const Vec3f& end, bool allow_sliding) const {
  const NavMeshState& s = *state_;
  dtPolyRef start_ref = 0, end_ref = 0;
  Vec3f snapped_start, snapped_end;
  if (!SnapToPoly(s, start, &start_ref, &snapped_start) ||
      !SnapToPoly(s, end, &end_ref, &snapped_end)) {
    return start;
  }
  const int island = s.IslandOfRef(start_ref);
  if (island != s.IslandOfRef(end_ref)) return start;
  const Vec3f target = allow_sliding ? end : NoSlideTarget(s, start_ref, snapped_start, end);
  dtPolyRef visited[kMaxPathPolys];
  int num_visited = 0;
  float result[3];
  s.query->moveAlongSurface(start_ref, snapped_start.data(), target.data(), &s.filter, result,
                            visited, &num_visited, kMaxPathPolys);
  if (num_visited == 0) return start;
  Vec3f f(result[0], result[1], result[2]);
  const dtPolyRef last = visited[num_visited - 1];
  float height = f.y();
  if (dtStatusSucceed(s.query->getPolyHeight(last, f.data(), &height))) f.y() = height;
  // moveAlongSurface can stop on an edge shared with another island (an infinitely thin
  // wall); push the point into the polygon it meant to reach, as habitat-sim does.
  dtPolyRef f_ref = 0;
  Vec3f f_snapped;
  if (!SnapToPoly(s, f, &f_ref, &f_snapped) || s.IslandOfRef(f_ref) != island) {
    const Vec3f dir = PolyCentre(s, last) - f;
    if (dir.squaredNorm() > 0.0f) f += kIslandNudge * dir.normalized();
  }
  return f;
}

}  // namespace safevln
