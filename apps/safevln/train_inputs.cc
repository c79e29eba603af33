#include "train_inputs.h"

#include <set>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/benchmark.h"
#include "safevln/eval/waypoint_eval.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln::cli {

std::vector<std::string> SplitList(const std::string& splits) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = splits.find(',', start);
    out.push_back(splits.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

EpisodeFile ReadTrainSplits(const std::string& data_dir, const std::string& splits) {
  EpisodeFile all;
  bool first = true;
  for (const std::string& split : SplitList(splits)) {
    const std::string file = BenchmarkSplitFile(data_dir, split, ".json.gz");
    if (split.empty() || !FileExists(file)) {
      ThrowInput(file, "--train-splits", "split '" + split + "' not found under --data-dir");
    }
    EpisodeFile f = ReadEpisodes(file);
    if (first) all.vocab = f.vocab;
    first = false;
    for (Episode& e : f.episodes) all.episodes.push_back(std::move(e));
  }
  std::set<int> ids;
  for (const Episode& e : all.episodes) {
    if (!ids.insert(e.episode_id).second) {
      ThrowInput(splits, "episode_id",
                 "id " + std::to_string(e.episode_id) + " occurs in two train splits");
    }
  }
  return all;
}

HeatmapPredictorFactory RolloutWaypoints(const std::string& waypoints, const std::string& path) {
  if (waypoints == "geometric") return {};
  if (waypoints != "learned") {
    ThrowInput("", "--waypoints",
               "unknown value '" + waypoints + "' (expected learned or geometric)");
  }
  const std::shared_ptr<const WaypointPredictor> model = LoadWaypointModel(path);
  return [model]() -> std::unique_ptr<HeatmapPredictor> {
    return std::make_unique<LearnedHeatmapPredictor>(model, true);
  };
}

}  // namespace safevln::cli
