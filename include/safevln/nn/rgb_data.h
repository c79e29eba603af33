// Training views of the RGB encoder (torch-free): low resolution RGB views rendered at the
// viewpoints of benchmark houses with their labels, the non-structural object classes covering
// at least min_pixel_fraction of the view's semantic image, and the type of the room the agent
// stands in (from the scene's .semantic.json).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "safevln/data/scene_semantics.h"
#include "safevln/nn/rgb_encoder.h"
#include "safevln/nn/waypoint_data.h"

namespace safevln {

struct RgbDataConfig {
  int resolution = 64;
  int panoramas_per_viewpoint = 2;  // each at a random yaw
  int views_per_viewpoint = 12;     // views kept from each panorama (random subset)
  float camera_height_m = 1.25f;
  float min_pixel_fraction = 0.01f;
  uint64_t seed = 1;
  void Validate() const;  // throws ConfigError
};

struct RgbHouse {
  WaypointHouse house;
  SceneSemantics semantics;  // rooms and class names of the house
};

// The houses of a benchmark split with their rooms (scenes/<n>/<n>.semantic.json).
std::vector<RgbHouse> LoadRgbHouses(const std::string& root, const std::string& split,
                                    int max_houses = 0);

// Sorted non-structural class names and room types over the houses.
void CollectRgbLabels(const std::vector<RgbHouse>& houses, std::vector<std::string>* objects,
                      std::vector<std::string>* rooms);

// Renders the views (deterministic for config.seed and any thread count).
std::vector<RgbLabelSample> BuildRgbDataset(const std::vector<RgbHouse>& houses,
                                            const RgbEncoderConfig& labels,
                                            const RgbDataConfig& config, int render_threads = 2,
                                            bool progress = true);

}  // namespace safevln
