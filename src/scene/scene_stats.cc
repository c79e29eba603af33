#include "safevln/scene/scene_stats.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

namespace safevln {

SceneStats ComputeStats(const Mesh& mesh) {
  SceneStats s;
  s.bounds = mesh.Bounds();
  s.num_vertices = mesh.vertices.size();
  s.num_triangles = mesh.triangles.size();
  s.num_materials = mesh.materials.size();
  s.num_rooms = mesh.rooms.size();
  const double cos45 = std::sqrt(0.5);
  std::set<int32_t> instances, classes;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d a = mesh.vertices[tri[0]].cast<double>();
    const Vec3d n =
        (mesh.vertices[tri[1]].cast<double>() - a).cross(mesh.vertices[tri[2]].cast<double>() - a);
    const double area = 0.5 * n.norm();
    s.surface_area_m2 += area;
    if (area > 0 && n.y() / n.norm() >= cos45) s.up_facing_area_m2 += area;
    const auto& l = mesh.triangle_labels[t];
    if (l.instance_id >= 0) instances.insert(l.instance_id);
    if (l.class_id >= 0) classes.insert(l.class_id);
  }
  s.num_objects = instances.size();
  s.num_classes = classes.size();
  return s;
}

nlohmann::json StatsToJson(const SceneStats& s) {
  auto vec = [](const Vec3f& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  if (s.bounds.Empty()) {
    j["bounds"] = nullptr;
  } else {
    j["bounds"] = {
        {"min", vec(s.bounds.min)}, {"max", vec(s.bounds.max)}, {"size", vec(s.bounds.Size())}};
  }
  j["num_vertices"] = s.num_vertices;
  j["num_triangles"] = s.num_triangles;
  j["surface_area_m2"] = s.surface_area_m2;
  j["up_facing_area_m2"] = s.up_facing_area_m2;
  j["num_objects"] = s.num_objects;
  j["num_classes"] = s.num_classes;
  j["num_materials"] = s.num_materials;
  j["num_rooms"] = s.num_rooms;
  return j;
}

}  // namespace safevln
