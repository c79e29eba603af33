// The paper's comparison as one job: the same agent without and with Safe-VLN, with and without
// dynamic obstacles, on the same episodes; the safety table, paired comparisons and top-down
// pictures of the episodes where the runs differ most.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "safevln/eval/episode_runner.h"
#include "safevln/eval/episode_viz.h"

namespace safevln {

struct DemoRun {
  std::string name;  // output sub-directory and table row
  AgentFactory factory;
  RunConfig run;
  nlohmann::json meta;  // recorded beside the outputs
  std::string label;    // figure titles (default: name)
};

struct SafeVlnDemoConfig {
  std::string out_dir = "out/demo";
  int pictures = 3;  // episodes drawn for the baseline and the Safe-VLN run (ChooseDemoEpisodes)
  EpisodeFigureOptions figure;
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

struct PicturedEpisode {
  int episode_id = 0;
  std::string why;
};
// The `n` episodes of two runs on the same episodes that show their difference: the largest
// N-C reduction (baseline minus safe), then a success the safe run gains and one it loses
// (when there are such), then further largest N-C reductions; distinct, ties by lower id.
std::vector<PicturedEpisode> ChooseDemoEpisodes(const RunResult& baseline, const RunResult& safe,
                                                int n);

// Runs every DemoRun on `episodes`, writes <out>/<run>/..., <out>/table.md, <out>/compare.md,
// <out>/summary.json and <out>/episode_<id>_<run>.png (for the baseline and safe runs; the
// report says which episodes and why); returns summary.json's content and
// fills `report` with the text to print.
nlohmann::json RunSafeVlnDemo(const EpisodeFile& episodes, const GroundTruth* gt,
                              const SceneResolver& scenes, const std::vector<DemoRun>& runs,
                              const SafeVlnDemoConfig& config, std::string* report);

}  // namespace safevln
