// GenerateBenchmark: schedules the houses (optionally on threads; each house is independent and
// seeded by DeriveSeed(seed, house index), so output does not depend on the schedule), then
// numbers episodes, builds the vocab and writes every split.
#include "safevln/data/benchmark.h"

#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "benchmark_internal.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/data/episode.h"

namespace safevln {
namespace {

using benchmark_internal::SceneBundle;
using benchmark_internal::Trajectory;
using nlohmann::ordered_json;

constexpr const char* kSplits[] = {"train", "val_seen",  "val_unseen", "test",
                                   "tiny",  "train_aug", "val_select"};
constexpr int kNumSplits = 7;
constexpr int kTrainAugSplit = 5;
constexpr int kValSelectSplit = 6;
constexpr uint64_t kTinyHouseIndex = 1000000;
constexpr uint64_t kAugHouseIndex = 2000000;
constexpr uint64_t kSelectHouseIndex = 3000000;
constexpr uint64_t kPathStream = 2;

// Splits whose houses lie outside the main house stream: each has its own name prefix, seed
// range and episode-id range, and none shapes the vocab, so adding one leaves every other
// split byte-identical. val_select's seed range is apart from train_aug's, so no
// --houses-train-aug count ever trains on a val_select house.
struct ExtraSplit {
  int split;
  const char* house_prefix;
  uint64_t first_house_index;
  int first_episode_id;
  int BenchmarkConfig::*houses;
  int BenchmarkConfig::*paths_per_house;
};
constexpr ExtraSplit kExtraSplits[] = {
    {kTrainAugSplit, "aug", kAugHouseIndex, kTrainAugFirstEpisodeId,
     &BenchmarkConfig::houses_train_aug, &BenchmarkConfig::paths_per_house_train_aug},
    {kValSelectSplit, "select", kSelectHouseIndex, kValSelectFirstEpisodeId,
     &BenchmarkConfig::houses_val_select, &BenchmarkConfig::paths_per_house_val_select},
};

const ExtraSplit* FindExtraSplit(int split) {
  for (const ExtraSplit& x : kExtraSplits) {
    if (x.split == split) return &x;
  }
  return nullptr;
}

struct HouseJob {
  std::string name;
  uint64_t seed = 0;
  std::vector<std::pair<int, int>> requests;  // (split, number of paths), sampled in order
};

struct HouseResult {
  std::vector<std::pair<int, std::vector<Trajectory>>> splits;
};

std::string HouseName(const char* prefix, int index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s_%03d", prefix, index);
  return buf;
}

std::vector<HouseJob> PlanHouses(const BenchmarkConfig& c) {
  std::vector<HouseJob> jobs;
  int index = 0;
  auto add = [&](int n, std::vector<std::pair<int, int>> requests) {
    for (int k = 0; k < n; ++k, ++index) {
      jobs.push_back(
          {HouseName("house", index), DeriveSeed(c.seed, static_cast<uint64_t>(index)), requests});
    }
  };
  add(c.houses_train, {{0, c.paths_per_house_train}, {1, c.paths_per_house_val_seen}});
  add(c.houses_val_unseen, {{2, c.paths_per_house_unseen}});
  add(c.houses_test, {{3, c.paths_per_house_unseen}});
  if (c.tiny)
    jobs.push_back({"tiny_000", DeriveSeed(c.seed, kTinyHouseIndex), {{4, c.paths_tiny}}});
  for (const ExtraSplit& x : kExtraSplits) {
    for (int k = 0; k < c.*x.houses; ++k) {
      jobs.push_back({HouseName(x.house_prefix, k),
                      DeriveSeed(c.seed, x.first_house_index + static_cast<uint64_t>(k)),
                      {{x.split, c.*x.paths_per_house}}});
    }
  }
  return jobs;
}

HouseResult RunHouse(const HouseJob& job, const BenchmarkConfig& cfg) {
  SceneBundle scene =
      benchmark_internal::BuildScene(cfg.out_dir + "/scenes", job.name, job.seed, cfg);
  std::set<std::pair<int, int>> used;
  HouseResult r;
  for (const auto& [split, count] : job.requests) {
    Rng rng(DeriveSeed(DeriveSeed(job.seed, kPathStream), static_cast<uint64_t>(split)));
    std::vector<Trajectory> trajectories;
    for (const auto& path : benchmark_internal::SamplePaths(scene, count, cfg, rng, used)) {
      Trajectory t = benchmark_internal::MakeTrajectory(scene, path, cfg, rng);
      if (!t.instructions.empty()) trajectories.push_back(std::move(t));
    }
    r.splits.push_back({split, std::move(trajectories)});
  }
  return r;
}

// The houses of this shard (index % num_shards == shard); the others' results stay empty.
std::vector<HouseResult> RunHouses(const std::vector<HouseJob>& jobs, const BenchmarkConfig& cfg) {
  std::vector<HouseResult> results(jobs.size());
  std::vector<size_t> mine;
  for (size_t i = static_cast<size_t>(cfg.shard); i < jobs.size();
       i += static_cast<size_t>(cfg.num_shards)) {
    mine.push_back(i);
  }
  ProgressBar bar("houses", mine.size(), cfg.progress && cfg.shard == 0);
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mu;
  auto worker = [&] {
    for (size_t k = next++; k < mine.size(); k = next++) {
      const size_t i = mine[k];
      try {
        results[i] = RunHouse(jobs[i], cfg);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mu);
        if (!error) error = std::current_exception();
        next = mine.size();
      }
      bar.Advance(1, jobs[i].name);
    }
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min<int>(cfg.threads, static_cast<int>(mine.size())));
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  bar.Finish();
  if (error) std::rethrow_exception(error);
  return results;
}

// Shards > 0 send their houses' trajectories to shard 0 and return false; shard 0 receives
// every shard's and returns true.
bool GatherHouses(const BenchmarkConfig& cfg, std::vector<HouseResult>* results) {
  ordered_json mine = ordered_json::object();
  for (size_t i = 0; i < results->size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(cfg.num_shards)) != cfg.shard) continue;
    ordered_json splits = ordered_json::array();
    for (const auto& [split, trajectories] : (*results)[i].splits) {
      ordered_json list = ordered_json::array();
      for (const Trajectory& t : trajectories)
        list.push_back(benchmark_internal::TrajectoryRecord(t));
      splits.push_back({{"split", split}, {"trajectories", list}});
    }
    mine[std::to_string(i)] = splits;
  }
  const std::vector<std::string> all = cfg.gather_to_root(mine.dump());
  if (cfg.shard != 0) return false;
  for (const std::string& payload : all) {
    const ordered_json houses = ordered_json::parse(payload);
    for (const auto& [index, splits] : houses.items()) {
      HouseResult& r = (*results)[std::stoul(index)];
      r.splits.clear();
      for (const ordered_json& s : splits) {
        std::vector<Trajectory> trajectories;
        for (const ordered_json& t : s.at("trajectories")) {
          trajectories.push_back(benchmark_internal::TrajectoryFromRecord(t));
        }
        r.splits.push_back({s.at("split").get<int>(), std::move(trajectories)});
      }
    }
  }
  return true;
}

struct SplitOutput {
  EpisodeFile episodes;
  GroundTruth gt;
  ordered_json meta = ordered_json::object();
  SplitSummary summary;
  std::vector<std::string> texts;
};

}  // namespace

void BenchmarkConfig::Validate() const {
  if (out_dir.empty()) throw ConfigError("benchmark.out_dir", "must not be empty");
  if (num_shards < 1 || shard < 0 || shard >= num_shards) {
    throw ConfigError("benchmark.shard", "expected 0 <= shard < num_shards");
  }
  if (num_shards > 1 && !gather_to_root) {
    throw ConfigError("benchmark.gather_to_root", "needed with num_shards > 1");
  }
  if (houses_train < 0 || houses_val_unseen < 0 || houses_test < 0 || houses_train_aug < 0 ||
      houses_val_select < 0) {
    throw ConfigError("benchmark.houses", "counts must be >= 0");
  }
  // Zero paths would write a split without episodes that looks like a finished one.
  if (paths_per_house_train < 1 || paths_per_house_val_seen < 1 || paths_per_house_unseen < 1 ||
      paths_tiny < 1 || paths_per_house_train_aug < 1 || paths_per_house_val_select < 1) {
    throw ConfigError("benchmark.paths_per_house", "counts must be >= 1");
  }
  if (instructions_per_path < 1)
    throw ConfigError("benchmark.instructions_per_path", "must be >= 1");
  if (min_edges < 1 || max_edges < min_edges) {
    throw ConfigError("benchmark.edges", "need 1 <= min_edges <= max_edges");
  }
  if (!(min_geodesic_m >= 0) || !(max_geodesic_m > min_geodesic_m)) {
    throw ConfigError("benchmark.geodesic", "need 0 <= min_geodesic_m < max_geodesic_m");
  }
  if (!(cross_room_fraction >= 0 && cross_room_fraction <= 1)) {
    throw ConfigError("benchmark.cross_room_fraction", "must be in [0, 1]");
  }
  if (threads < 1) throw ConfigError("benchmark.threads", "must be >= 1");
  house.Validate();
  // The templated benchmark's houses carry only furniture; r2r's language needs the rest.
  if ((instructions.language == InstructionLanguage::kR2r) !=
      (house.landmarks == HouseConfig::Landmarks::kRich)) {
    throw ConfigError(
        "benchmark.house.landmarks",
        "r2r instructions go with rich landmarks, templated ones with furniture only");
  }
  navmesh.Validate();
  graph.Validate();
  instructions.Validate();
  sim.Validate();
}

ordered_json BenchmarkConfigToJson(const BenchmarkConfig& c) {
  ordered_json j;
  j["seed"] = c.seed;
  j["language"] = InstructionLanguageName(c.instructions.language);
  j["houses_train"] = c.houses_train;
  j["houses_val_unseen"] = c.houses_val_unseen;
  j["houses_test"] = c.houses_test;
  j["tiny"] = c.tiny;
  j["houses_train_aug"] = c.houses_train_aug;
  j["paths_per_house_train_aug"] = c.paths_per_house_train_aug;
  j["houses_val_select"] = c.houses_val_select;
  j["paths_per_house_val_select"] = c.paths_per_house_val_select;
  j["paths_per_house_train"] = c.paths_per_house_train;
  j["paths_per_house_val_seen"] = c.paths_per_house_val_seen;
  j["paths_per_house_unseen"] = c.paths_per_house_unseen;
  j["paths_tiny"] = c.paths_tiny;
  j["instructions_per_path"] = c.instructions_per_path;
  j["edges"] = {c.min_edges, c.max_edges};
  j["geodesic_m"] = {c.min_geodesic_m, c.max_geodesic_m};
  j["cross_room_fraction"] = c.cross_room_fraction;
  j["house"] = {{"min_rooms", c.house.min_rooms},
                {"max_rooms", c.house.max_rooms},
                {"room_area_m2", c.house.room_area_m2},
                {"furniture_density", c.house.furniture_density},
                {"pit_probability", c.house.pit_probability}};
  j["navmesh"] = {{"agent_radius", c.navmesh.agent_radius},
                  {"agent_height", c.navmesh.agent_height},
                  {"cell_size", c.navmesh.cell_size}};
  j["nav_graph"] = {{"min_spacing_m", c.graph.min_spacing_m},
                    {"max_edge_m", c.graph.max_edge_m},
                    {"max_visible_m", c.graph.max_visible_m},
                    {"camera_height_m", c.graph.camera_height_m},
                    {"min_clearance_m", c.graph.min_clearance_m}};
  j["instructions"] = {{"landmark_radius_m", c.instructions.landmark_radius_m},
                       {"stop_radius_m", c.instructions.stop_radius_m},
                       {"words", {c.instructions.min_words, c.instructions.max_words}}};
  j["oracle"] = {{"goal_radius_m", c.follower.goal_radius_m},
                 {"forward_step_m", c.sim.forward_step_m},
                 {"turn_angle_deg", c.sim.turn_angle_deg},
                 {"allow_sliding", c.sim.allow_sliding},
                 {"max_actions", c.sim.max_actions}};
  j["scene_id"] = "scenes/<name>/<name>.ply relative to the benchmark root";
  return j;
}

std::string BenchmarkSceneId(const std::string& name) {
  return "scenes/" + name + "/" + name + ".ply";
}

std::string BenchmarkSplitFile(const std::string& root, const std::string& split,
                               const std::string& suffix) {
  return root + "/" + split + "/" + split + suffix;
}

HouseFiles WriteHouse(const std::string& scenes_dir, const std::string& name, uint64_t seed,
                      const BenchmarkConfig& config) {
  return benchmark_internal::BuildScene(scenes_dir, name, seed, config).files;
}

BenchmarkSummary GenerateBenchmark(const BenchmarkConfig& cfg) {
  cfg.Validate();
  const Stopwatch watch;
  MakeDirs(cfg.out_dir + "/scenes");
  const std::vector<HouseJob> jobs = PlanHouses(cfg);
  std::vector<HouseResult> results = RunHouses(jobs, cfg);
  if (cfg.num_shards > 1 && !GatherHouses(cfg, &results)) return {};

  std::vector<SplitOutput> out(kNumSplits);
  std::vector<std::vector<const Trajectory*>> by_split(kNumSplits);
  for (size_t h = 0; h < jobs.size(); ++h) {
    for (const auto& [split, trajectories] : results[h].splits) {
      out[static_cast<size_t>(split)].summary.scenes.push_back(jobs[h].name);
      for (const Trajectory& t : trajectories) by_split[static_cast<size_t>(split)].push_back(&t);
    }
  }
  std::vector<std::string> train_texts, all_texts;
  for (int s = 0; s < kNumSplits; ++s) {
    if (FindExtraSplit(s)) continue;
    for (const Trajectory* t : by_split[static_cast<size_t>(s)]) {
      for (const GeneratedInstruction& g : t->instructions) {
        (s == 0 ? train_texts : all_texts).push_back(g.text);
      }
    }
  }
  all_texts.insert(all_texts.end(), train_texts.begin(), train_texts.end());
  const Vocab vocab = BuildVocab(train_texts.empty() ? all_texts : train_texts);

  BenchmarkSummary summary;
  for (int s = 0; s < kNumSplits; ++s) {
    SplitOutput& o = out[static_cast<size_t>(s)];
    o.summary.name = kSplits[s];
    if (o.summary.scenes.empty()) continue;
    o.episodes.vocab = vocab;
    const ExtraSplit* extra = FindExtraSplit(s);
    int episode_id = extra ? extra->first_episode_id - 1 : 0;
    int trajectory_id = 0;
    int num_episodes = 0;
    double geo = 0, words = 0;
    for (const Trajectory* t : by_split[static_cast<size_t>(s)]) {
      ++trajectory_id;
      o.summary.oracle_successes += t->oracle_success;
      for (size_t k = 0; k < t->instructions.size(); ++k) {
        const GeneratedInstruction& g = t->instructions[k];
        Episode e;
        e.episode_id = ++episode_id;
        ++num_episodes;
        e.trajectory_id = trajectory_id;
        e.scene_id = BenchmarkSceneId(t->scene);
        e.start_position = t->reference.front();
        e.start_rotation = QuatFromYaw(t->path.start_yaw);
        e.goals = {Goal{t->reference.back(), 3.0f}};
        e.instruction.instruction_text = g.text;
        e.instruction.instruction_tokens = InstructionTokens(vocab, g.text);
        e.reference_path = t->reference;
        e.geodesic_distance = t->path.geodesic_m;
        o.episodes.episodes.push_back(e);
        o.gt[e.episode_id] = t->gt;
        o.meta[std::to_string(e.episode_id)] = t->meta[k];
        geo += t->path.geodesic_m;
        words += CountWords(g.text);
      }
    }
    o.summary.trajectories = trajectory_id;
    o.summary.episodes = num_episodes;
    o.summary.mean_geodesic_m = num_episodes ? geo / num_episodes : 0;
    o.summary.mean_words = num_episodes ? words / num_episodes : 0;
    MakeDirs(cfg.out_dir + "/" + kSplits[s]);
    WriteEpisodes(BenchmarkSplitFile(cfg.out_dir, kSplits[s], ".json.gz"), o.episodes);
    WriteGroundTruth(BenchmarkSplitFile(cfg.out_dir, kSplits[s], "_gt.json.gz"), o.gt);
    WriteFileAtomic(BenchmarkSplitFile(cfg.out_dir, kSplits[s], "_meta.json.gz"),
                    o.meta.dump(1) + "\n");
    summary.splits.push_back(o.summary);
  }
  summary.num_scenes = static_cast<int>(jobs.size());
  summary.vocab_size = vocab.num_vocab;
  summary.seconds = watch.Seconds();

  ordered_json manifest;
  manifest["format"] = "safevln benchmark (R2R-CE layout)";
  manifest["seed"] = cfg.seed;
  manifest["config"] = BenchmarkConfigToJson(cfg);
  manifest["num_scenes"] = summary.num_scenes;
  manifest["vocab_size"] = summary.vocab_size;
  manifest["splits"] = ordered_json::object();
  for (const SplitSummary& s : summary.splits) {
    manifest["splits"][s.name] = {{"scenes", s.scenes},
                                  {"trajectories", s.trajectories},
                                  {"episodes", s.episodes},
                                  {"oracle_successes", s.oracle_successes},
                                  {"mean_geodesic_m", s.mean_geodesic_m},
                                  {"mean_words", s.mean_words}};
  }
  manifest["timing"] = {{"seconds", summary.seconds}, {"threads", cfg.threads}};
  WriteFileAtomic(cfg.out_dir + "/manifest.json", manifest.dump(2) + "\n");
  return summary;
}

}  // namespace safevln
