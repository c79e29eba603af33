// A scene as one triangle soup with per-triangle semantics and materials, in the Habitat frame
// (y up, metres). Everything downstream (navmesh, renderer, LiDAR, generators) consumes this.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "safevln/core/math.h"

namespace safevln {

// Semantic labels of one triangle. -1 = unknown / not part of an object or room.
struct TriangleLabel {
  int32_t instance_id = -1;  // object instance (unique within the scene)
  int32_t class_id = -1;     // index into Mesh::class_names
  int32_t room_id = -1;      // index into Mesh::rooms
};

struct Material {
  std::string name;
  Vec3f albedo = Vec3f(0.7f, 0.7f, 0.7f);  // linear RGB in [0, 1]
};

struct Room {
  std::string type;  // "bedroom", "kitchen", ...
  Aabb bounds;       // floor footprint (y = floor height .. ceiling)
};

struct Mesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise = front face
  std::vector<uint32_t> triangle_material;         // one per triangle, index into materials
  std::vector<TriangleLabel> triangle_labels;      // one per triangle
  std::vector<Material> materials;                 // at least one when triangles exist
  std::vector<std::string> class_names;            // class_id -> "wall", "bed", ...
  std::vector<Room> rooms;                         // room_id -> room

  size_t NumTriangles() const { return triangles.size(); }
  Aabb Bounds() const;
  // Appends `other`, remapping its materials, classes (by name) and rooms.
  void Append(const Mesh& other);
  // Class id of `name`, adding it when new.
  int32_t ClassId(const std::string& name);
  // Adds a material and returns its index.
  uint32_t AddMaterial(const std::string& name, const Vec3f& albedo);
  // Adds an axis-aligned box (12 outward-facing triangles) with the given labels.
  void AddBox(const Aabb& box, uint32_t material, const TriangleLabel& label);
  // Adds a vertical cylinder (side + caps, `segments` sides) with the given labels.
  void AddCylinder(const Vec3f& base_center, float radius, float height, int segments,
                   uint32_t material, const TriangleLabel& label);
  // Sum of triangle areas (m2).
  double SurfaceArea() const;
  // Aborts (SAFEVLN_CHECK) when the per-triangle arrays disagree in size or an index is out of
  // range; loaders call Validate() which throws InputError instead.
  void CheckConsistent() const;
  // Throws InputError(file, ...) on non-finite vertices, bad indices or an empty mesh.
  void Validate(const std::string& file) const;
};

}  // namespace safevln
