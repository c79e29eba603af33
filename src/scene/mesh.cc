#include "safevln/scene/mesh.h"

#include <cmath>

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

Aabb Mesh::Bounds() const {
  Aabb b;
  for (const auto& v : vertices) b.Extend(v);
  return b;
}

int32_t Mesh::ClassId(const std::string& name) {
  for (size_t i = 0; i < class_names.size(); ++i) {
    if (class_names[i] == name) return static_cast<int32_t>(i);
  }
  class_names.push_back(name);
  return static_cast<int32_t>(class_names.size() - 1);
}

uint32_t Mesh::AddMaterial(const std::string& name, const Vec3f& albedo) {
  materials.push_back({name, albedo});
  return static_cast<uint32_t>(materials.size() - 1);
}

void Mesh::Append(const Mesh& other) {
  const uint32_t v0 = static_cast<uint32_t>(vertices.size());
  const uint32_t m0 = static_cast<uint32_t>(materials.size());
  const int32_t r0 = static_cast<int32_t>(rooms.size());
  std::vector<int32_t> class_map(other.class_names.size());
  for (size_t i = 0; i < other.class_names.size(); ++i) class_map[i] = ClassId(other.class_names[i]);
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
  rooms.insert(rooms.end(), other.rooms.begin(), other.rooms.end());
  for (size_t t = 0; t < other.triangles.size(); ++t) {
    const auto& tri = other.triangles[t];
    triangles.push_back({tri[0] + v0, tri[1] + v0, tri[2] + v0});
    triangle_material.push_back(other.triangle_material[t] + m0);
    TriangleLabel l = other.triangle_labels[t];
    if (l.class_id >= 0) l.class_id = class_map[l.class_id];
    if (l.room_id >= 0) l.room_id += r0;
    triangle_labels.push_back(l);
  }
}

void Mesh::AddBox(const Aabb& box, uint32_t material, const TriangleLabel& label) {
  const uint32_t b = static_cast<uint32_t>(vertices.size());
  for (int i = 0; i < 8; ++i) {
    vertices.emplace_back((i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                          (i & 4) ? box.max.z() : box.min.z());
  }
  // Quads as (a, b, c, d) counter-clockwise seen from outside.
  static const int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : kQuads) {
    triangles.push_back({b + q[0], b + q[1], b + q[2]});
    triangles.push_back({b + q[0], b + q[2], b + q[3]});
    for (int k = 0; k < 2; ++k) {
      triangle_material.push_back(material);
      triangle_labels.push_back(label);
    }
  }
}

void Mesh::AddCylinder(const Vec3f& base, float radius, float height, int segments,
                       uint32_t material, const TriangleLabel& label) {
  SAFEVLN_CHECK(segments >= 3);
  const uint32_t b = static_cast<uint32_t>(vertices.size());
  for (int i = 0; i < segments; ++i) {
    const float a = static_cast<float>(2.0 * kPi * i / segments);
    const float x = base.x() + radius * std::cos(a), z = base.z() - radius * std::sin(a);
    vertices.emplace_back(x, base.y(), z);
    vertices.emplace_back(x, base.y() + height, z);
  }
  vertices.push_back(base);
  vertices.push_back(base + Vec3f(0, height, 0));
  const uint32_t bottom = b + 2 * segments, top = bottom + 1;
  auto add = [&](uint32_t i, uint32_t j, uint32_t k) {
    triangles.push_back({i, j, k});
    triangle_material.push_back(material);
    triangle_labels.push_back(label);
  };
  for (int i = 0; i < segments; ++i) {
    const uint32_t i0 = b + 2 * i, i1 = b + 2 * ((i + 1) % segments);
    add(i0, i1, i1 + 1);
    add(i0, i1 + 1, i0 + 1);
    add(top, i0 + 1, i1 + 1);
    add(bottom, i1, i0);
  }
}

double Mesh::SurfaceArea() const {
  double a = 0;
  for (const auto& t : triangles) {
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  }
  return a;
}

void Mesh::CheckConsistent() const {
  SAFEVLN_CHECK(triangle_material.size() == triangles.size());
  SAFEVLN_CHECK(triangle_labels.size() == triangles.size());
  for (const auto& t : triangles) {
    for (uint32_t i : t) SAFEVLN_CHECK(i < vertices.size());
  }
}

void Mesh::Validate(const std::string& file) const {
  if (triangles.empty()) ThrowInput(file, "triangles", "mesh has no triangles");
  if (triangle_material.size() != triangles.size() || triangle_labels.size() != triangles.size()) {
    ThrowInput(file, "triangles", "per-triangle arrays have inconsistent sizes");
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!AllFinite(vertices[i])) {
      ThrowInput(file, "vertices[" + std::to_string(i) + "]", "non-finite coordinate (NaN/inf)");
    }
  }
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (uint32_t i : triangles[t]) {
      if (i >= vertices.size()) {
        ThrowInput(file, "triangles[" + std::to_string(t) + "]",
                   "vertex index " + std::to_string(i) + " out of range");
      }
    }
    if (triangle_material[t] >= materials.size()) {
      ThrowInput(file, "triangles[" + std::to_string(t) + "]", "material index out of range");
    }
  }
}

}  // namespace safevln
