// Small inline scenes made of boxes (floor slab top at y = 0, walls 0.1 m thick, 2.5 m tall).
#pragma once

#include <algorithm>

#include "safevln/scene/mesh.h"

namespace safevln {
namespace testing_fixtures {

constexpr float kWallThickness = 0.1f;
constexpr float kWallHeight = 2.5f;

inline void AddSolid(Mesh* mesh, const Aabb& box, const char* cls) {
  if (mesh->materials.empty()) mesh->AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  TriangleLabel label;
  label.class_id = mesh->ClassId(cls);
  mesh->AddBox(box, 0, label);
}

// Floor slab 0.2 m thick (one cell height, so the voxel grid's y origin is a cell below the
// floor top) over [x0, x1] x [z0, z1].
inline void AddFloor(Mesh* mesh, float x0, float z0, float x1, float z1) {
  AddSolid(mesh, Aabb::Of(x0, -0.2f, z0, x1, 0.0f, z1), "floor");
}

// Walls enclosing the interior [x0, x1] x [z0, z1] (walls sit outside it).
inline void AddRoomWalls(Mesh* mesh, float x0, float z0, float x1, float z1) {
  const float t = kWallThickness, h = kWallHeight;
  AddSolid(mesh, Aabb::Of(x0 - t, 0, z0 - t, x1 + t, h, z0), "wall");
  AddSolid(mesh, Aabb::Of(x0 - t, 0, z1, x1 + t, h, z1 + t), "wall");
  AddSolid(mesh, Aabb::Of(x0 - t, 0, z0, x0, h, z1), "wall");
  AddSolid(mesh, Aabb::Of(x1, 0, z0, x1 + t, h, z1), "wall");
}

// 10 x 10 m room centred at the origin with a 1 x 1 m pillar at its centre.
inline Mesh PillarRoom(bool with_pillar = true) {
  Mesh m;
  AddFloor(&m, -5.1f, -5.1f, 5.1f, 5.1f);
  AddRoomWalls(&m, -5, -5, 5, 5);
  if (with_pillar) AddSolid(&m, Aabb::Of(-0.5f, 0, -0.5f, 0.5f, kWallHeight, 0.5f), "pillar");
  return m;
}

// Two closed 4 x 4 m rooms 2 m apart: interiors [-5, -1] and [1, 5] in x, [-2, 2] in z.
inline Mesh TwoRooms() {
  Mesh m;
  AddFloor(&m, -5.1f, -2.1f, -0.9f, 2.1f);
  AddFloor(&m, 0.9f, -2.1f, 5.1f, 2.1f);
  AddRoomWalls(&m, -5, -2, -1, 2);
  AddRoomWalls(&m, 1, -2, 5, 2);
  return m;
}

// The two rooms of TwoRooms() joined by a 1 m wide corridor along z in [-0.5, 0.5].
inline Mesh CorridorRooms() {
  Mesh m;
  const float t = kWallThickness, h = kWallHeight;
  AddFloor(&m, -5.1f, -2.1f, -0.9f, 2.1f);
  AddFloor(&m, 0.9f, -2.1f, 5.1f, 2.1f);
  AddFloor(&m, -1.0f, -0.6f, 1.0f, 0.6f);
  for (float sx : {-1.0f, 1.0f}) {
    const float xa = sx * 5.0f, xb = sx * 1.0f;  // outer / inner interior x of this room
    const float lo = std::min(xa, xb), hi = std::max(xa, xb);
    AddSolid(&m, Aabb::Of(lo - t, 0, -2 - t, hi + t, h, -2), "wall");
    AddSolid(&m, Aabb::Of(lo - t, 0, 2, hi + t, h, 2 + t), "wall");
    AddSolid(&m, Aabb::Of(xa, 0, -2, xa + sx * t, h, 2), "wall");  // outer wall
    // Inner wall with a 1 m doorway into the corridor.
    AddSolid(&m, Aabb::Of(xb, 0, -2, xb - sx * t, h, -0.5f), "wall");
    AddSolid(&m, Aabb::Of(xb, 0, 0.5f, xb - sx * t, h, 2), "wall");
  }
  // Corridor side walls between the rooms.
  AddSolid(&m, Aabb::Of(-1, 0, -0.5f - t, 1, h, -0.5f), "wall");
  AddSolid(&m, Aabb::Of(-1, 0, 0.5f, 1, h, 0.5f + t), "wall");
  return m;
}

}  // namespace testing_fixtures
}  // namespace safevln
