// Internal: the furniture catalogue as part lists in an item-local frame (origin at the centre
// of the footprint on the floor, back of the item toward local -z).
#pragma once

#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/core/rng.h"

namespace safevln::furniture {

enum class Placement { kAgainstWall, kFree, kWallMounted };

struct Part {
  bool cylinder = false;
  Vec3f min, max;      // box in the local frame (cylinder: its bounding box, axis vertical)
  int colour_slot = 0;  // 0 = main colour, 1 = secondary (legs, pot, frame)
};

struct Item {
  std::string class_name;
  Placement placement = Placement::kAgainstWall;
  float width_m = 1, depth_m = 1;  // footprint along local x and z
  std::vector<Part> parts;
  Vec3f colour[2];
};

// Builds one instance of `class_name` with randomised size and colours.
Item Make(const std::string& class_name, Rng& rng);

// Items a room of `room_type` asks for, in placement order (largest first).
std::vector<std::string> RoomWishList(const std::string& room_type, Rng& rng);
// The extra landmarks (paintings, mirrors, fireplaces, stairs, ...) a room of `room_type` asks
// for with HouseConfig::Landmarks::kRich, largest first.
std::vector<std::string> RoomDecorWishList(const std::string& room_type, Rng& rng);

}  // namespace safevln::furniture
