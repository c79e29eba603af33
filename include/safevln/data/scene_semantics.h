// Semantic annotation of a generated benchmark scene, written beside its PLY as
// `<name>.semantic.json` because the PLY keeps per-face instance and class ids but not rooms:
// {"class_names": [...], "rooms": [{"id", "type", "min" [x,y,z], "max"}],
//  "objects": [{"instance_id", "class", "room_id", "min", "max"}]} (Habitat frame, metres).
// It plays the role of Matterport's house segmentation files for the instruction generator and
// for checks that an instruction only names what its path passes.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/scene/mesh.h"

namespace safevln {

struct SceneObject {
  int instance_id = -1;
  std::string class_name;
  int room_id = -1;  // room whose floor the object stands on (-1: none)
  Aabb bounds;       // of all triangles of the instance
  // Colour word of its dominant material ("red", "white", "wooden", ...; ColourName), "" when
  // not annotated (files of the templated benchmark have none).
  std::string colour;
};

struct SceneSemantics {
  std::vector<std::string> class_names;
  std::vector<Room> rooms;
  std::vector<SceneObject> objects;  // ascending instance id

  // Room whose footprint (x, z) contains `p` at least `margin` inside its bounds, or nullopt.
  // Rooms of the generated houses tile the footprint, so a point on a shared wall line belongs
  // to neither when margin > 0.
  std::optional<int> RoomAt(const Vec3f& p, float margin = 0.0f) const;
  bool operator==(const SceneSemantics& o) const;
};

// Classes that are architecture, not landmarks an instruction would name.
bool IsStructuralClass(const std::string& class_name);

// Every labelled instance of `mesh` with its class, room and bounds; rooms copied from the mesh.
// With `colours`, each object's colour word from the albedo of its largest-area material.
SceneSemantics ExtractSemantics(const Mesh& mesh, bool colours = false);
// The colour word an instruction uses for an albedo (linear RGB in [0, 1]): the nearest of a
// fixed palette of named colours (white, black, gray, brown as "wooden", red, blue, ...).
std::string ColourName(const Vec3f& albedo);

// Horizontal (x, z) distance from point p to the footprint of `box` (0 inside).
float HorizontalDistanceToBox(const Vec3f& p, const Aabb& box);
// Horizontal distance from the segment a-b to the footprint of `box`.
float HorizontalSegmentBoxDistance(const Vec3f& a, const Vec3f& b, const Aabb& box);

nlohmann::ordered_json SemanticsToJson(const SceneSemantics& s);
// Throws InputError naming `file` and the field on schema problems.
SceneSemantics SemanticsFromJson(const nlohmann::json& j, const std::string& file);
void WriteSceneSemantics(const std::string& path, const SceneSemantics& s);
SceneSemantics ReadSceneSemantics(const std::string& path);

}  // namespace safevln
