#include "safevln/data/episode_placement.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "safevln/core/file_io.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

std::string Format(const Vec3f& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "[%.3g, %.3g, %.3g]", p.x(), p.y(), p.z());
  return buf;
}

// Why `p` is no place for the agent in this scene; "" when it is one.
std::string PlacementProblem(const Vec3f& p, const Aabb& bounds, const NavMesh& nav,
                             const PlacementTolerance& tol) {
  const Vec3f lo = bounds.min - Vec3f::Constant(tol.bounds_margin_m);
  const Vec3f hi = bounds.max + Vec3f::Constant(tol.bounds_margin_m);
  if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) {
    return Format(p) + " is outside the scene (bounds " + Format(bounds.min) + " .. " +
           Format(bounds.max) + ")";
  }
  const std::optional<Vec3f> s = nav.Snap(p);
  if (!s) return Format(p) + " is off the navmesh (no navigable point within reach)";
  const float horizontal = std::hypot(s->x() - p.x(), s->z() - p.z());
  const float vertical = std::abs(s->y() - p.y());
  if (horizontal > tol.max_horizontal_offset_m || vertical > tol.max_vertical_offset_m) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  " is off the navmesh: the nearest navigable point is %.2f m away horizontally, "
                  "%.2f m vertically (at most %.2f / %.2f m)",
                  horizontal, vertical, tol.max_horizontal_offset_m, tol.max_vertical_offset_m);
    return Format(p) + buf;
  }
  return "";
}

}  // namespace

std::vector<SchemaError> CheckEpisodePlacement(const EpisodeFile& file,
                                               const std::vector<size_t>& which,
                                               const std::string& path,
                                               const SceneFilesFn& scene_files,
                                               const PlacementTolerance& tolerance) {
  std::map<std::string, std::vector<size_t>> by_scene;
  for (size_t i : which) by_scene[file.episodes.at(i).scene_id].push_back(i);
  std::vector<SchemaError> problems;
  for (const auto& [scene_id, indices] : by_scene) {
    const SceneFiles files = scene_files(scene_id);
    const Episode& first = file.episodes[indices.front()];
    if (!FileExists(files.mesh)) {
      problems.push_back({files.mesh, static_cast<int>(indices.front()), true, first.episode_id,
                          "scene_id", "scene file not found (check the scenes directory)"});
      continue;
    }
    const Mesh mesh = LoadMesh(files.mesh);
    const NavMesh nav =
        FileExists(files.navmesh) ? NavMesh::Load(files.navmesh) : NavMesh::Build(mesh);
    const Aabb bounds = mesh.Bounds();
    for (size_t i : indices) {
      const Episode& e = file.episodes[i];
      auto report = [&](const Vec3f& p, const std::string& field) {
        const std::string problem = PlacementProblem(p, bounds, nav, tolerance);
        if (!problem.empty()) {
          problems.push_back({path, static_cast<int>(i), true, e.episode_id, field, problem});
        }
      };
      report(e.start_position, "start_position");
      for (size_t g = 0; g < e.goals.size(); ++g) {
        report(e.goals[g].position, "goals[" + std::to_string(g) + "].position");
      }
    }
  }
  return problems;
}

}  // namespace safevln
