// The paper's comparison as one job: the same agent without and with Safe-VLN, with and without
// dynamic obstacles, on the same episodes; the safety table, paired comparisons and top-down
// pictures of the episodes with the most collisions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "safevln/eval/episode_runner.h"

namespace safevln {

struct DemoRun {
  std::string name;  // output sub-directory and table row
  AgentFactory factory;
  RunConfig run;
  nlohmann::json meta;  // recorded beside the outputs
};

struct SafeVlnDemoConfig {
  std::string out_dir = "out/demo";
  int pictures = 3;  // episodes drawn for the first two runs
  // The dynamic-SR-drop table compares these runs: the static baseline and Safe-VLN runs and
  // their runs with dynamic obstacles (one per seed; missing runs are left out).
  std::string baseline = "off";
  std::string safe = "full";
  std::vector<std::string> baseline_dynamic = {"off+dynamic"};
  std::vector<std::string> safe_dynamic = {"full+dynamic"};
  // Run pairs compared with paired statistics (pairs naming a missing run are skipped).
  std::vector<std::pair<std::string, std::string>> comparisons = {
      {"off", "full"}, {"off+dynamic", "full+dynamic"}, {"off", "full-cspace"}};
};

// Runs every DemoRun on `episodes`, writes <out>/<run>/..., <out>/table.md, <out>/compare.md,
// <out>/summary.json and <out>/episode_<id>_<run>.png; returns summary.json's content and
// fills `report` with the text to print.
nlohmann::json RunSafeVlnDemo(const EpisodeFile& episodes, const GroundTruth* gt,
                              const SceneResolver& scenes, const std::vector<DemoRun>& runs,
                              const SafeVlnDemoConfig& config, std::string* report);

}  // namespace safevln
