// Summary numbers of a scene mesh (what `safevln scene info` prints).
#pragma once

#include <cstddef>
#include <nlohmann/json_fwd.hpp>

#include "safevln/core/math.h"
#include "safevln/scene/mesh.h"

namespace safevln {

struct SceneStats {
  Aabb bounds;
  size_t num_vertices = 0;
  size_t num_triangles = 0;
  double surface_area_m2 = 0;
  // Area of triangles whose front face points up within 45 deg of +y (floors, table tops).
  double up_facing_area_m2 = 0;
  size_t num_objects = 0;    // distinct instance ids >= 0
  size_t num_classes = 0;    // distinct class ids >= 0 used by triangles
  size_t num_materials = 0;  // Mesh::materials
  size_t num_rooms = 0;      // Mesh::rooms
};

SceneStats ComputeStats(const Mesh& mesh);

// {"bounds": {"min": [..], "max": [..], "size": [..]}, "num_vertices": .., ...}
nlohmann::json StatsToJson(const SceneStats& stats);

}  // namespace safevln
