#include "train_inputs.h"

#include <set>

#include "run_manifest.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/benchmark.h"
#include "safevln/eval/metrics.h"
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

void CheckTrainingSplits(const std::string& data_dir, const std::string& train_splits,
                         const std::string& val_split) {
  for (const std::string& split : SplitList(train_splits)) {
    const std::string file = BenchmarkSplitFile(data_dir, split, ".json.gz");
    if (split.empty() || !FileExists(file)) {
      ThrowInput(file, "--train-splits", "split '" + split + "' not found under --data-dir");
    }
  }
  if (val_split.empty()) return;
  const std::string file = BenchmarkSplitFile(data_dir, val_split, ".json.gz");
  if (!FileExists(file)) ThrowInput(file, "--val-split", "split not found under --data-dir");
}

EpisodeFile ReadTrainSplits(const std::string& data_dir, const std::string& splits) {
  CheckTrainingSplits(data_dir, splits, "");
  EpisodeFile all;
  bool first = true;
  for (const std::string& split : SplitList(splits)) {
    EpisodeFile f = ReadEpisodes(BenchmarkSplitFile(data_dir, split, ".json.gz"));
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

nlohmann::json TrainingDataRecord(const std::string& data_dir, const std::string& train_splits,
                                  const std::string& val_split) {
  nlohmann::json data = {{"benchmark", data_dir}};
  const std::string manifest = data_dir + "/manifest.json";
  if (FileExists(manifest)) {
    const auto m = ReadJsonFile(manifest);
    if (m.contains("seed")) data["benchmark_seed"] = m["seed"];
    // What `safevln gen benchmark` needs to rebuild the training houses.
    for (const char* key : {"houses_train", "paths_per_house_train", "houses_train_aug",
                            "paths_per_house_train_aug"}) {
      if (m.contains("config") && m["config"].contains(key)) data[key] = m["config"][key];
    }
  }
  nlohmann::json sha = nlohmann::json::object();
  for (const std::string& split : SplitList(train_splits)) {
    sha[split] = FileRecord(BenchmarkSplitFile(data_dir, split, ".json.gz"));
  }
  sha[val_split] = FileRecord(BenchmarkSplitFile(data_dir, val_split, ".json.gz"));
  if (FileExists(manifest)) sha["benchmark_manifest"] = FileRecord(manifest);
  return {{"data", data}, {"data_sha256", sha}};
}

nlohmann::json ValidationMetrics(const RunResult& run) {
  nlohmann::json j;
  for (const std::string& name : MetricNames()) j[name] = MetricValue(run.mean, name);
  j["episodes"] = run.episodes.size();
  j["seconds"] = run.seconds;
  if (run.agent_means.count("decision_ms_median")) {
    j["decision_ms"] = run.agent_means.at("decision_ms_median");
  }
  return j;
}

void WriteTrainingVocab(const std::string& dir, const std::string& data_dir,
                        const std::string& train_splits) {
  const std::string train_file =
      BenchmarkSplitFile(data_dir, SplitList(train_splits).front(), ".json.gz");
  WriteEpisodes(dir + "/" + kVocabFile, EpisodeFile{{}, ReadEpisodes(train_file).vocab});
}

}  // namespace safevln::cli
