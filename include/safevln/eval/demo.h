// The main job on embedded default data: a seeded demo house, a panorama rendered to PNG, the
// oracle follower walking generated point-goal episodes, metrics printed and written as files.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace safevln {

struct DemoConfig {
  uint64_t seed = 1;
  int episodes = 5;
  std::string out_dir = "out/demo";
  float min_geodesic_m = 5.0f;
  float max_geodesic_m = 20.0f;
  int num_threads = 2;
  void Validate() const;
};

// Runs the demo, writes <out_dir>/{house_topdown.png, panorama_*.png, episodes.json,
// trajectories.jsonl (TrajectoryJson of episode_runner.h, scene_id "demo house"), metrics.json,
// metrics.csv, config.json} and returns metrics.json's content.
nlohmann::json RunDemo(const DemoConfig& config, bool progress = true);

// A markdown table of the aggregate metrics in the JSON returned by RunDemo().
std::string DemoTable(const nlohmann::json& report);

}  // namespace safevln
