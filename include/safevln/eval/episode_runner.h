// Runs a navigation agent over an R2R-CE episode file: work items of up to 16 episodes of one
// scene spread over threads (each thread owns its simulator; meshes are loaded once and shared),
// deterministic per-episode results whatever the thread count, and the aggregate metrics.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/navigation_agent.h"
#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/eval/metrics.h"
#include "safevln/sim/simulator.h"

namespace safevln {

// Maps an episode's scene_id to files: <scenes_dir>/<scene_id>, and the .navmesh beside it.
struct SceneResolver {
  std::string scenes_dir;
  std::string MeshPath(const std::string& scene_id) const;
  std::string NavMeshPath(const std::string& scene_id) const;
};

struct RunConfig {
  int num_threads = 2;
  uint64_t seed = 0;        // agent randomness: DeriveSeed(seed, episode_id)
  int max_episodes = -1;    // first N episodes of the file (after sorting by id); -1 = all
  bool build_navmesh = false;  // ignore .navmesh files and build from the mesh
  bool progress = true;
  SimConfig sim;
  MetricsConfig metrics;
  void Validate() const;
};

struct EpisodeResult {
  int episode_id = 0;
  std::string scene_id;
  EpisodeMetrics metrics;
  EpisodeTrace trace;
  nlohmann::json agent_stats;
};

struct RunResult {
  std::vector<EpisodeResult> episodes;  // sorted by episode id
  EpisodeMetrics mean;
  double seconds = 0;
  int num_threads = 0;
};

using AgentFactory = std::function<std::unique_ptr<NavigationAgent>()>;

// `gt` may be null: nDTW then uses the reference path densified every 0.25 m. Throws
// InputError naming the missing scene file (before any episode runs).
RunResult RunEpisodes(const EpisodeFile& episodes, const GroundTruth* gt,
                      const SceneResolver& scenes, const AgentFactory& make_agent,
                      const RunConfig& config);

// Result record of one episode with ETPNav's field names.
nlohmann::json EpisodeResultJson(const EpisodeResult& r);
// Markdown table, one row per named run.
std::string MetricsTable(const std::vector<std::pair<std::string, EpisodeMetrics>>& rows);
// Writes <dir>/results.json (per episode, keyed by id), <dir>/metrics.json (aggregate +
// `meta`), <dir>/metrics.csv and <dir>/table.md, each atomically.
void WriteRunOutputs(const std::string& dir, const std::string& name, const RunResult& run,
                     const nlohmann::json& meta);

}  // namespace safevln
