#include "safevln/eval/experiment_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "safevln/cluster/cluster.h"
#include "safevln/core/file_io.h"
#include "safevln/core/sha256.h"
#include "safevln/eval/cluster_run.h"
#include "safevln/eval/metrics.h"

namespace safevln {
namespace {

constexpr const char* kRecordFile = "run_record.json";

}  // namespace

std::string RunCacheKey(const nlohmann::json& record) {
  return Sha256Hex(record.dump()).substr(0, 16);
}

std::string RunCacheDir(const ExperimentRun& run, const std::string& cache_dir) {
  return cache_dir + "/" + run.name + "_" + RunCacheKey(run.record);
}

nlohmann::json CachedRunResults(const ExperimentRun& r, const EpisodeFile& episodes,
                                const GroundTruth* gt, const SceneResolver& scenes,
                                const std::string& cache_dir, const std::string& tag, bool progress,
                                bool* reused) {
  const std::string dir = RunCacheDir(r, cache_dir);
  const std::string record_path = dir + "/" + kRecordFile;
  // Under mpirun rank 0 decides (and tells the others) whether the run is cached; a run is
  // spread over the ranks and rank 0 writes it.
  const Cluster& cluster = Cluster::Get();
  const bool cached_here = cluster.is_root() && FileExists(record_path) &&
                           FileExists(dir + "/results.json") &&
                           ReadJsonFile(record_path) == r.record;
  *reused = cluster.Broadcast(cached_here ? "1" : "0") == "1";
  const bool talk = progress && cluster.is_root();
  if (*reused) {
    if (talk) std::fprintf(stderr, "%s %s: reused %s\n", tag.c_str(), r.name.c_str(), dir.c_str());
    return cluster.is_root() ? ReadJsonFile(dir + "/results.json") : nlohmann::json();
  }
  if (talk) std::fprintf(stderr, "%s run %s\n", tag.c_str(), r.name.c_str());
  const RunResult result = RunEpisodesOnCluster(cluster, episodes, gt, scenes, r.factory, r.run);
  if (!cluster.is_root()) return nlohmann::json();
  nlohmann::json meta = r.record;
  meta.update(r.meta);
  WriteRunOutputs(dir, r.name, result, meta);
  WriteJsonFile(record_path, r.record);  // last: a killed run is never taken for finished
  // Read back rather than built from `result`: a fresh and a cached run then give the tables
  // the same numbers, bit for bit (the file's number text is what both see).
  return ReadJsonFile(dir + "/results.json");
}

std::vector<double> EpisodeValues(const nlohmann::json& results,
                                  const std::vector<std::string>& ids, const std::string& field) {
  std::vector<double> v;
  for (const std::string& id : ids) {
    const nlohmann::json& e = results.at(id);
    v.push_back(e.contains(field) && e[field].is_number() ? e[field].get<double>() : NAN);
  }
  return v;
}

double MeanIgnoringNan(const std::vector<double>& values) {
  double s = 0;
  int n = 0;
  for (double x : values) {
    if (std::isnan(x)) continue;
    s += x;
    ++n;
  }
  return n ? s / n : NAN;
}

std::vector<double> MeanOverRuns(const std::vector<const nlohmann::json*>& docs,
                                 const std::vector<std::string>& ids, const std::string& field) {
  std::vector<double> out(ids.size(), 0.0);
  for (const nlohmann::json* d : docs) {
    const std::vector<double> v = EpisodeValues(*d, ids, field);
    for (size_t i = 0; i < v.size(); ++i) out[i] += v[i] / static_cast<double>(docs.size());
  }
  return out;
}

double CollisionsPerMetreOf(const nlohmann::json& results, const std::vector<std::string>& ids) {
  const std::vector<double> c = EpisodeValues(results, ids, "collisions");
  const std::vector<double> m = EpisodeValues(results, ids, "path_length");
  double collisions = 0, metres = 0;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (std::isnan(c[i]) || std::isnan(m[i])) continue;
    collisions += c[i];
    metres += std::max(m[i], kMinPathForCollisionsPerMetre);
  }
  return metres > 0 ? collisions / metres : NAN;
}

}  // namespace safevln
