// A box room for tests: floor slab (top at y = 0, 0.1 m thick) and four walls of thickness
// `wall_m` around the interior [x0, x1] x [z0, z1], one grey material, no labels.
#pragma once

#include "safevln/core/math.h"
#include "safevln/scene/mesh.h"

namespace safevln::test_support {

inline Mesh WalledRoom(float x0, float z0, float x1, float z1, float wall_m = 0.2f,
                       float height_m = 2.5f) {
  Mesh m;
  const uint32_t mat = m.AddMaterial("grey", Vec3f(0.6f, 0.6f, 0.6f));
  const TriangleLabel label{};
  const float t = wall_m, h = height_m;
  m.AddBox(Aabb::Of(x0 - t, -0.1f, z0 - t, x1 + t, 0.0f, z1 + t), mat, label);
  m.AddBox(Aabb::Of(x0 - t, 0.0f, z0 - t, x0, h, z1 + t), mat, label);
  m.AddBox(Aabb::Of(x1, 0.0f, z0 - t, x1 + t, h, z1 + t), mat, label);
  m.AddBox(Aabb::Of(x0, 0.0f, z0 - t, x1, h, z0), mat, label);
  m.AddBox(Aabb::Of(x0, 0.0f, z1, x1, h, z1 + t), mat, label);
  return m;
}

}  // namespace safevln::test_support
