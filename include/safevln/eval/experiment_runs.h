// The evaluation runs behind `safevln experiments`: each run is cached under
// <cache_dir>/<name>_<key>/ (the usual run outputs plus run_record.json, written last), key =
// the first 16 hex digits of the sha256 of the run's record (everything that changes its
// results: agent, Safe-VLN settings, dynamic obstacles, seed, episodes, models, the build). A run
// whose directory holds the same record is read back instead of run again, so a repeated or
// interrupted experiment resumes where it stopped. Plus the per-episode arithmetic the experiments'
// tables share.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/eval/episode_runner.h"

namespace safevln {

struct ExperimentRun {
  std::string name;  // unique among the runs sharing a cache: the directory's stem
  AgentFactory factory;
  RunConfig run;
  nlohmann::json record;  // what the cache key is computed from (recorded beside the outputs)
  nlohmann::json meta = nlohmann::json::object();  // recorded beside the outputs, not in the key
};

// The cache directory name's key part of a record.
std::string RunCacheKey(const nlohmann::json& record);
// <cache_dir>/<name>_<key>.
std::string RunCacheDir(const ExperimentRun& run, const std::string& cache_dir);

// The run's results.json, read back from the cache or computed (spread over the MPI ranks;
// collective) and cached. `tag` prefixes the progress lines ("[table1]"). Rank 0 returns the
// document, the other ranks an empty one.
nlohmann::json CachedRunResults(const ExperimentRun& run, const EpisodeFile& episodes,
                                const GroundTruth* gt, const SceneResolver& scenes,
                                const std::string& cache_dir, const std::string& tag, bool progress,
                                bool* reused);

// Per episode id (in `ids` order) the field's value in a results.json document; NaN where
// missing or null.
std::vector<double> EpisodeValues(const nlohmann::json& results,
                                  const std::vector<std::string>& ids, const std::string& field);
// Mean over the non-NaN values (NaN when there are none).
double MeanIgnoringNan(const std::vector<double>& values);
// Per episode the mean over several documents (e.g. the dynamic seeds).
std::vector<double> MeanOverRuns(const std::vector<const nlohmann::json*>& docs,
                                 const std::vector<std::string>& ids, const std::string& field);
// Colliding steps per metre of the episodes together (metrics.h: the ratio of the sums).
double CollisionsPerMetreOf(const nlohmann::json& results, const std::vector<std::string>& ids);

}  // namespace safevln
