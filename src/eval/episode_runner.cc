#include "safevln/eval/episode_runner.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/eval/episode_recorder.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

constexpr size_t kEpisodesPerItem = 16;

struct WorkItem {
  std::string scene_id;
  std::vector<size_t> episodes;  // indices into the sorted episode list
};

// Meshes loaded once, shared read-only by all workers.
class MeshCache {
 public:
  explicit MeshCache(const SceneResolver& r) : resolver_(r) {}
  std::shared_ptr<const Mesh> Get(const std::string& scene_id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto& slot = meshes_[scene_id];
    if (!slot) slot = std::make_shared<const Mesh>(LoadMesh(resolver_.MeshPath(scene_id)));
    return slot;
  }

 private:
  const SceneResolver& resolver_;
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<const Mesh>> meshes_;
};

EpisodeResult RunOne(Simulator& sim, NavigationAgent& agent, const Episode& e,
                     const GroundTruth* gt, const RunConfig& cfg) {
  EpisodeRecorder::CheckEpisode(e);
  sim.Reset(e.start_position, e.start_rotation);
  agent.Reset(sim, {&e, DeriveSeed(cfg.seed, static_cast<uint64_t>(e.episode_id))});
  EpisodeRecorder recorder;
  recorder.Begin(sim, e);  // after the agent's Reset, which removes the last dynamic obstacles
  while (!sim.episode_over()) {
    const Action a = agent.Act(sim);
    recorder.Record(a, sim.Step(a), agent.LastActEvent());
  }
  return recorder.Finish(sim, gt, cfg.metrics, agent.EpisodeStats());
}

const EpisodeResult* FindDone(const std::map<int, EpisodeResult>* done, int episode_id) {
  if (!done) return nullptr;
  const auto it = done->find(episode_id);
  return it == done->end() ? nullptr : &it->second;
}

}  // namespace

std::string SceneResolver::MeshPath(const std::string& scene_id) const {
  return scenes_dir.empty() ? scene_id : scenes_dir + "/" + scene_id;
}

std::string SceneResolver::NavMeshPath(const std::string& scene_id) const {
  const std::string mesh = MeshPath(scene_id);
  return mesh.substr(0, mesh.find_last_of('.')) + ".navmesh";
}

NavMesh SceneNavMesh(const SceneResolver& scenes, const std::string& scene_id, const Mesh& mesh,
                     bool build) {
  const std::string path = scenes.NavMeshPath(scene_id);
  return !build && FileExists(path) ? NavMesh::Load(path) : NavMesh::Build(mesh);
}

void RunConfig::Validate() const {
  if (num_threads < 1) throw ConfigError("eval.num_threads", "must be >= 1");
  if (max_episodes < 1 && max_episodes != -1) {
    throw ConfigError("eval.max_episodes", "must be >= 1, or -1 for all episodes");
  }
  sim.Validate();
}

std::vector<const Episode*> SelectEpisodes(const EpisodeFile& file, int max_episodes) {
  std::vector<const Episode*> sorted;
  for (const Episode& e : file.episodes) sorted.push_back(&e);
  std::sort(sorted.begin(), sorted.end(),
            [](const Episode* a, const Episode* b) { return a->episode_id < b->episode_id; });
  if (max_episodes >= 0 && sorted.size() > static_cast<size_t>(max_episodes)) {
    sorted.resize(max_episodes);
  }
  return sorted;
}

void CheckSceneFiles(const EpisodeFile& file, const SceneResolver& scenes, int max_episodes) {
  std::map<std::string, int> first_episode;
  for (const Episode* e : SelectEpisodes(file, max_episodes)) {
    first_episode.emplace(e->scene_id, e->episode_id);
  }
  for (const auto& [scene, id] : first_episode) {
    if (!FileExists(scenes.MeshPath(scene))) {
      ThrowInput(
          scenes.MeshPath(scene), "scene_id",
          "scene file not found (from episode " + std::to_string(id) + "; check --scenes-dir)");
    }
  }
}

RunResult RunEpisodes(const EpisodeFile& file, const GroundTruth* gt, const SceneResolver& scenes,
                      const AgentFactory& make_agent, const RunConfig& cfg) {
  cfg.Validate();
  CheckSceneFiles(file, scenes, cfg.max_episodes);
  const std::vector<const Episode*> sorted = SelectEpisodes(file, cfg.max_episodes);
  RunResult run;
  run.episodes.resize(sorted.size());
  std::map<std::string, std::vector<size_t>> by_scene;
  size_t reused = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    if (const EpisodeResult* prior = FindDone(cfg.done, sorted[i]->episode_id)) {
      run.episodes[i] = *prior;
      ++reused;
    } else {
      by_scene[sorted[i]->scene_id].push_back(i);
    }
  }
  if (cfg.done && reused != cfg.done->size()) {
    throw ConfigError("eval.done", "finished episodes that are not in this run's episode list");
  }
  std::vector<WorkItem> items;
  for (const auto& [scene, idx] : by_scene) {
    for (size_t k = 0; k < idx.size(); k += kEpisodesPerItem) {
      items.push_back(
          {scene, std::vector<size_t>(idx.begin() + k,
                                      idx.begin() + std::min(idx.size(), k + kEpisodesPerItem))});
    }
  }

  run.num_threads = std::max(1, std::min<int>(cfg.num_threads, static_cast<int>(items.size())));
  MeshCache meshes(scenes);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  std::mutex finished_mu;
  ProgressBar bar("episodes", sorted.size() - reused, cfg.progress);
  Stopwatch watch;
  auto worker = [&] {
    std::string current_scene;
    std::unique_ptr<Simulator> sim;
    std::unique_ptr<NavigationAgent> agent = make_agent();
    try {
      for (size_t i = next++; i < items.size() && !failed; i = next++) {
        const WorkItem& item = items[i];
        if (item.scene_id != current_scene) {
          const auto mesh = meshes.Get(item.scene_id);
          sim = std::make_unique<Simulator>(
              *mesh, SceneNavMesh(scenes, item.scene_id, *mesh, cfg.build_navmesh), cfg.sim);
          current_scene = item.scene_id;
        }
        for (size_t idx : item.episodes) {
          run.episodes[idx] = RunOne(*sim, *agent, *sorted[idx], gt, cfg);
          if (cfg.on_finished) {
            std::lock_guard<std::mutex> lock(finished_mu);
            cfg.on_finished(run.episodes[idx]);
          }
          bar.Advance(1);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mu);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < run.num_threads; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  bar.Finish();
  run.seconds = watch.Seconds();
  run.episodes_run = sorted.size() - reused;
  SummariseRun(&run);
  return run;
}

void SummariseRun(RunResult* run) {
  std::sort(
      run->episodes.begin(), run->episodes.end(),
      [](const EpisodeResult& a, const EpisodeResult& b) { return a.episode_id < b.episode_id; });
  std::vector<EpisodeMetrics> all;
  for (const auto& e : run->episodes) all.push_back(e.metrics);
  run->mean = MeanMetrics(all);
  run->agent_means = MeanAgentStats(run->episodes);
}

double RunResult::EpisodesPerSecond() const {
  if (episodes_run == 0 || !(seconds > 0)) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(episodes_run) / seconds;
}

std::map<std::string, double> MeanAgentStats(const std::vector<EpisodeResult>& episodes) {
  std::map<std::string, double> sum;
  std::map<std::string, int> count;
  for (const EpisodeResult& e : episodes) {
    if (!e.agent_stats.is_object()) continue;
    for (const auto& [k, v] : e.agent_stats.items()) {
      if (!v.is_number()) continue;  // is_number() is false for booleans
      sum[k] += v.get<double>();
      ++count[k];
    }
  }
  for (auto& [k, v] : sum) v /= count[k];
  return sum;
}

namespace {

nlohmann::json PositionJson(const Vec3f& p) {
  return {FiniteOrNull(p.x()), FiniteOrNull(p.y()), FiniteOrNull(p.z())};
}

Vec3f PositionFromJson(const nlohmann::json& j) {
  return Vec3f(j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>());
}

Action ActionFromName(const std::string& name) {
  for (Action a : {Action::kStop, Action::kMoveForward, Action::kTurnLeft, Action::kTurnRight}) {
    if (name == ActionName(a)) return a;
  }
  ThrowInput("", "action", "unknown action '" + name + "'");
}

}  // namespace

nlohmann::json TrajectoryJson(const EpisodeResult& r) {
  const EpisodeTrace& t = r.trace;
  const StepLog& log = r.steps;
  SAFEVLN_CHECK(t.positions.size() == t.collided.size() + 1 &&
                log.headings_rad.size() == t.positions.size() &&
                log.actions.size() == t.collided.size() && log.events.size() == t.collided.size());
  nlohmann::json steps = nlohmann::json::array();
  for (size_t i = 0; i < t.collided.size(); ++i) {
    steps.push_back({{"t", i},
                     {"position", PositionJson(t.positions[i])},
                     {"heading_rad", FiniteOrNull(log.headings_rad[i])},
                     {"action", ActionName(log.actions[i])},
                     {"collided", static_cast<bool>(t.collided[i])},
                     {"event", log.events[i].empty() ? nlohmann::json(nullptr)
                                                     : nlohmann::json(log.events[i])}});
  }
  return {{"episode_id", r.episode_id},
          {"scene_id", r.scene_id},
          {"steps", steps},
          {"final",
           {{"position", PositionJson(t.positions.back())},
            {"heading_rad", FiniteOrNull(log.headings_rad.back())}}}};
}

void TrajectoryFromJson(const nlohmann::json& j, EpisodeResult* r) {
  EpisodeTrace& t = r->trace;
  StepLog& log = r->steps;
  t.positions.clear();
  t.collided.clear();
  log = StepLog();
  for (const nlohmann::json& s : j.at("steps")) {
    t.positions.push_back(PositionFromJson(s.at("position")));
    log.headings_rad.push_back(s.at("heading_rad").get<float>());
    log.actions.push_back(ActionFromName(s.at("action").get<std::string>()));
    t.collided.push_back(s.at("collided").get<bool>());
    const nlohmann::json& e = s.at("event");
    log.events.push_back(e.is_null() ? "" : e.get<std::string>());
  }
  const nlohmann::json& f = j.at("final");
  t.positions.push_back(PositionFromJson(f.at("position")));
  log.headings_rad.push_back(f.at("heading_rad").get<float>());
  t.called_stop = !log.actions.empty() && log.actions.back() == Action::kStop;
}

nlohmann::json EpisodeResultJson(const EpisodeResult& r) {
  nlohmann::json j;
  for (const std::string& name : MetricNames())
    j[name] = FiniteOrNull(MetricValue(r.metrics, name));
  j["scene_id"] = r.scene_id;
  j["instruction_text"] = r.instruction_text;
  for (const auto& [k, v] : r.agent_stats.items()) j[k] = v;
  for (const NavObstacle& o : r.trace.obstacles) {
    if (o.shape != NavObstacle::Shape::kCylinder) continue;
    const Vec3f& c = o.base_center;
    j["dynamic_obstacles"].push_back(
        {{"base_center", {c.x(), c.y(), c.z()}}, {"radius", o.radius}});
  }
  return j;
}

std::string MetricsTable(const std::vector<std::pair<std::string, EpisodeMetrics>>& rows) {
  std::ostringstream s;
  s << "| run | TL (m) | NE (m) | OSR (%) | SR (%) | SPL (%) | nDTW* (%) | sDTW* (%) | N-C (%) "
       "| clean SR (%) | stuck (%) | coll./m | steps |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, m] : rows) {
    s << "| " << name << " | " << TableCell(m.path_length, 2) << " | "
      << TableCell(m.distance_to_goal, 2) << " | " << PercentTableCell(m.oracle_success, 1) << " | "
      << PercentTableCell(m.success, 1) << " | " << PercentTableCell(m.spl, 1) << " | "
      << PercentTableCell(m.ndtw, 1) << " | " << PercentTableCell(m.sdtw, 1) << " | "
      << PercentTableCell(m.collision_rate, 1) << " | " << PercentTableCell(m.clean_success, 1)
      << " | " << PercentTableCell(m.stuck, 1) << " | " << TableCell(m.collisions_per_m, 2) << " | "
      << TableCell(m.steps, 1) << " |\n";
  }
  s << "\nOSR, SR, SPL, nDTW, sDTW, N-C, clean SR and stuck in %. *DTW is exact (the reference "
       "uses fastdtw). Clean SR: success without any colliding step; stuck: the episode ended "
       "with less than 0.25 m of progress in its last 20 actions, at least one of them "
       "colliding; coll./m: colliding steps per metre travelled (docs/metrics.md).\n";
  return s.str();
}

std::string SafetyTable(const std::vector<SafetyRow>& rows) {
  std::ostringstream s;
  s << "| run | SR (%) | W-C (%) | N-C (%) | coll./m | clean SR (%) | stuck (%) | D-C SR (%) "
       "| p_o (%) | re-sel. | decision ms |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto stat = [](const SafetyRow& r, const char* key, double scale, int decimals) {
    const auto it = r.agent_means.find(key);
    if (it == r.agent_means.end()) return std::string(kUndefinedCell);
    return TableCell(it->second * scale, decimals);
  };
  for (const SafetyRow& r : rows) {
    const auto dyn = r.agent_means.find("dynamic_probability");
    const bool dynamic = dyn != r.agent_means.end() && dyn->second > 0.0;
    const std::string sr = PercentTableCell(r.metrics.success, 1);
    s << "| " << r.name << " | " << (dynamic ? kUndefinedCell : sr) << " | "
      << stat(r, "waypoint_collision", 100, 1) << " | "
      << PercentTableCell(r.metrics.collision_rate, 1) << " | "
      << TableCell(r.metrics.collisions_per_m, 2) << " | "
      << PercentTableCell(r.metrics.clean_success, 1) << " | "
      << PercentTableCell(r.metrics.stuck, 1) << " | " << (dynamic ? sr : kUndefinedCell) << " | "
      << stat(r, "occupied_proportion", 100, 1) << " | " << stat(r, "reselections", 1, 2) << " | "
      << stat(r, "decision_ms_median", 1, 1) << " |\n";
  }
  s << "\nSR, W-C, N-C, clean SR, stuck, D-C SR and p_o in %; coll./m = colliding steps per "
       "metre travelled. D-C SR is the SR of a run with dynamic obstacles "
       "(its SR column is then \"-\"). Re-selections per episode; decision ms = per-episode "
       "median, averaged. \"-\" = undefined or not reported.\n";
  return s.str();
}

void WriteRunOutputs(const std::string& dir, const std::string& name, const RunResult& run,
                     const nlohmann::json& meta) {
  MakeDirs(dir);
  nlohmann::json results = nlohmann::json::object();
  std::ostringstream csv;
  csv << "episode_id";
  for (const std::string& n : MetricNames()) csv << "," << n;
  csv << "\n";
  for (const EpisodeResult& e : run.episodes) {
    results[std::to_string(e.episode_id)] = EpisodeResultJson(e);
    csv << e.episode_id;
    for (const std::string& n : MetricNames()) csv << "," << ExactNumber(MetricValue(e.metrics, n));
    csv << "\n";
  }
  nlohmann::json aggregate;
  for (const std::string& n : MetricNames()) aggregate[n] = FiniteOrNull(MetricValue(run.mean, n));
  for (const auto& [k, v] : run.agent_means) {
    aggregate[aggregate.contains(k) ? "agent_" + k : k] = FiniteOrNull(v);
  }
  nlohmann::json summary = {{"name", name},
                            {"episodes", run.episodes.size()},
                            {"aggregate", aggregate},
                            {"seconds", run.seconds},
                            {"threads", run.num_threads},
                            {"episodes_per_second", FiniteOrNull(run.EpisodesPerSecond())},
                            {"peak_memory_mib", PeakMemoryMiB()},
                            {"dtw", "exact"},
                            {"meta", meta}};
  WriteJsonFile(dir + "/results.json", results);
  std::string trajectories;
  for (const EpisodeResult& e : run.episodes) trajectories += TrajectoryJson(e).dump() + "\n";
  WriteFileAtomic(dir + "/trajectories.jsonl", trajectories);
  WriteFileAtomic(dir + "/metrics.csv", csv.str());
  std::string table = MetricsTable({{name, run.mean}});
  if (!run.agent_means.empty()) table += "\n" + SafetyTable({{name, run.mean, run.agent_means}});
  WriteFileAtomic(dir + "/table.md", table);
  WriteJsonFile(dir + "/metrics.json", summary);
}

}  // namespace safevln
