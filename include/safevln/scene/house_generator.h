// Seeded procedural multi-room houses with realistic obstacles: walls with thickness and
// doorways, a furniture catalogue with low obstacles, thin legs, overhangs, tall and thin
// objects, and optional non-walkable floor areas (sunken pits). Deterministic for a seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/scene/mesh.h"

namespace safevln {

struct HouseConfig {
  int min_rooms = 4;
  int max_rooms = 12;
  float room_area_m2 = 16.0f;    // mean room area used to size the footprint
  float min_room_side_m = 2.6f;  // rooms are never narrower than this
  float wall_height_m = 2.6f;
  float wall_thickness_m = 0.12f;
  float door_min_width_m = 0.8f;
  float door_max_width_m = 1.0f;
  float door_height_m = 2.1f;
  float archway_probability = 0.25f;    // an open archway instead of a door
  float extra_door_probability = 0.3f;  // doors beyond the spanning tree (loops)
  float furniture_density = 1.0f;       // scales the number of items per room
  float pit_probability = 0.15f;        // chance of one sunken pit in the largest room
  bool ceiling = true;
  // kRich adds the landmarks R2R's instructions name besides furniture (paintings, mirrors,
  // fireplaces, stairs, vases, ...; FurnitureCatalogue marks them); kFurniture is the
  // catalogue of the templated benchmark, whose houses it reproduces.
  enum class Landmarks { kFurniture, kRich };
  Landmarks landmarks = Landmarks::kFurniture;
  void Validate() const;
};

// Furniture catalogue entry (for documentation and tests).
struct FurnitureClassInfo {
  std::string name;
  std::string shape;  // "low", "legs", "overhang", "tall", "thin", "box"
  float height_m;     // typical height (top of the object above the floor)
};
const std::vector<FurnitureClassInfo>& FurnitureCatalogue();

// Generates one house. Rooms are in mesh.rooms; every triangle carries instance/class/room ids.
Mesh GenerateHouse(const HouseConfig& config, Rng& rng);

}  // namespace safevln
