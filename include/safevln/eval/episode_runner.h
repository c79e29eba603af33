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

// The navmesh of a scene: its .navmesh file (SceneResolver::NavMeshPath) unless `build` or the
// file is missing, else built from `mesh`.
NavMesh SceneNavMesh(const SceneResolver& scenes, const std::string& scene_id, const Mesh& mesh,
                     bool build);

// Per step what the trajectory file records beside the trace's positions and collisions.
struct StepLog {
  std::vector<float> headings_rad;  // as trace.positions: the start first, then one per action
  std::vector<Action> actions;      // one per action
  std::vector<std::string> events;  // one per action: NavigationAgent::LastActEvent(), "" = none
};

struct EpisodeResult {
  int episode_id = 0;
  std::string scene_id;
  std::string instruction_text;  // with scene_id: tells runs on different episodes apart
  EpisodeMetrics metrics;
  EpisodeTrace trace;
  StepLog steps;
  nlohmann::json agent_stats;
};

struct RunConfig {
  int num_threads = 2;
  uint64_t seed = 0;           // agent randomness: DeriveSeed(seed, episode_id)
  int max_episodes = -1;       // first N episodes of the file (after sorting by id); -1 = all
  bool build_navmesh = false;  // ignore .navmesh files and build from the mesh
  bool progress = true;
  SimConfig sim;
  MetricsConfig metrics;
  // Results of episodes an interrupted run already finished (by id; run_journal.h): used as
  // they are, not run again. Null = none.
  const std::map<int, EpisodeResult>* done = nullptr;
  // Called once per episode finished by this call (serialised, from the worker threads).
  std::function<void(const EpisodeResult&)> on_finished;
  void Validate() const;
};

struct RunResult {
  std::vector<EpisodeResult> episodes;  // sorted by episode id
  EpisodeMetrics mean;
  // Mean of every numeric (non-boolean) agent stat over the episodes that report it.
  std::map<std::string, double> agent_means;
  double seconds = 0;
  int num_threads = 0;
  size_t episodes_run = 0;  // by this call (the rest came from RunConfig::done)
  // Episodes run by this call per second of its wall clock; NaN when none ran.
  double EpisodesPerSecond() const;
};

using AgentFactory = std::function<std::unique_ptr<NavigationAgent>()>;

// The episodes a run uses: sorted by id, the first `max_episodes` (< 0 = all).
std::vector<const Episode*> SelectEpisodes(const EpisodeFile& file, int max_episodes);
// Throws InputError naming the first missing scene file of those episodes (the check
// RunEpisodes makes first; callers that write before running make it themselves earlier).
void CheckSceneFiles(const EpisodeFile& file, const SceneResolver& scenes, int max_episodes);

// `gt` may be null: nDTW then uses the reference path densified every 0.25 m. Throws
// InputError naming the missing scene file (before any episode runs).
RunResult RunEpisodes(const EpisodeFile& episodes, const GroundTruth* gt,
                      const SceneResolver& scenes, const AgentFactory& make_agent,
                      const RunConfig& config);

// Sorts run->episodes by id and sets the aggregates (mean, agent_means) from them.
void SummariseRun(RunResult* run);

// Mean of every numeric (non-boolean) agent_stats field, over the episodes reporting it.
std::map<std::string, double> MeanAgentStats(const std::vector<EpisodeResult>& episodes);

// Result record of one episode with ETPNav's field names, plus scene_id and instruction_text.
nlohmann::json EpisodeResultJson(const EpisodeResult& r);
// One line of trajectories.jsonl: {"episode_id", "scene_id", "steps": [{"t", "position",
// "heading_rad", "action", "collided", "event"}], "final": {"position", "heading_rad"}}. Step t
// holds the pose the agent took action t from (world frame, y up; heading = yaw about +y), so
// steps[0] is the episode start; "final" is the pose after the last action. "event" is null or
// LastActEvent()'s text.
nlohmann::json TrajectoryJson(const EpisodeResult& r);
// The trace positions, collisions and step log back from TrajectoryJson's "steps" and "final"
// (the journal keeps them so that a resumed run writes the same file). Throws InputError.
void TrajectoryFromJson(const nlohmann::json& j, EpisodeResult* r);
// Markdown table, one row per named run.
std::string MetricsTable(const std::vector<std::pair<std::string, EpisodeMetrics>>& rows);
// The Safe-VLN safety columns of a run: SR, W-C (agent stat waypoint_collision), N-C, D-C SR
// (= SR when the run had dynamic obstacles, i.e. agent stat dynamic_probability > 0), p_o
// (occupied_proportion), re-selections per episode and the decision time (mean over episodes
// of the per-episode median decision_ms_median). Missing stats print as "-".
struct SafetyRow {
  std::string name;
  EpisodeMetrics metrics;
  std::map<std::string, double> agent_means;
};
std::string SafetyTable(const std::vector<SafetyRow>& rows);

// Writes <dir>/results.json (per episode, keyed by id), <dir>/trajectories.jsonl (one
// TrajectoryJson line per episode, by id), <dir>/metrics.json (aggregate + `meta`; the
// aggregate also holds every agent mean, prefixed "agent_" when the name clashes with a
// metric; beside it seconds, threads, episodes_per_second and peak_memory_mib, the process's
// peak resident memory), <dir>/metrics.csv and <dir>/table.md (plus the safety table when the
// agent reported stats), each atomically, metrics.json last.
void WriteRunOutputs(const std::string& dir, const std::string& name, const RunResult& run,
                     const nlohmann::json& meta);

}  // namespace safevln
