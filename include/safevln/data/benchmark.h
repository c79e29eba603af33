// The procedural R2R-CE-style benchmark: seeded houses, Matterport-like navigation graphs,
// R2R-style graph paths with generated instructions, and oracle ground truth, written in the
// exact R2R-CE layout:
//
//   <out>/manifest.json                         seed, resolved config, counts, timing
//   <out>/<split>/<split>.json.gz               episodes + instruction_vocab (R2R-CE layout)
//   <out>/<split>/<split>_gt.json.gz            oracle actions / forward_steps / locations
//   <out>/<split>/<split>_meta.json.gz          per episode: viewpoint ids, rooms and objects the
//                                               path passes, rooms/objects its text names
//   <out>/scenes/<name>/<name>.ply              mesh with per-face instance/class labels
//   <out>/scenes/<name>/<name>.navmesh          Habitat navmesh (what geodesics are computed on)
//   <out>/scenes/<name>/<name>_connectivity.json  Matterport connectivity layout (nav_graph.h)
//   <out>/scenes/<name>/<name>.semantic.json    rooms + objects (scene_semantics.h)
//
// scene_id = "scenes/<name>/<name>.ply", relative to <out> (R2R-CE's "mp3d/<scan>/<scan>.glb" is
// relative to its scene dataset root in the same way), so SceneName() gives <name>.
// Splits: train (train houses), val_seen (train houses, paths not used in train), val_unseen and
// test (held-out houses each), tiny (one separate house, for tests), and the optional train_aug
// (extra houses aug_NNN for training only, like ETPNav's augmented data; its episode ids start at
// kTrainAugFirstEpisodeId so they never clash with train's) and val_select (extra held-out
// houses select_NNN, seeded apart from every other house, for choosing models on unseen houses
// without touching val_unseen; ids from kValSelectFirstEpisodeId). Unlike R2R-CE's test split,
// ours keeps goals and ground truth. One instruction_vocab for every split: built with
// BuildVocab() from the train instructions, or from all instructions when train is empty.
// Deterministic: the same config gives byte-identical files, except manifest.json's "timing".
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "safevln/data/instructions.h"
#include "safevln/data/nav_graph_builder.h"
#include "safevln/navmesh/navmesh_settings.h"
#include "safevln/scene/house_generator.h"
#include "safevln/sim/greedy_follower.h"
#include "safevln/sim/simulator.h"

namespace safevln {

constexpr int kTrainAugFirstEpisodeId = 1000001;
constexpr int kValSelectFirstEpisodeId = 2000001;

struct BenchmarkConfig {
  std::string out_dir = "data/benchmark";
  uint64_t seed = 1;
  int houses_train = 30;
  int houses_val_unseen = 8;
  int houses_test = 8;
  bool tiny = true;  // also write the 1-house `tiny` split
  int paths_per_house_train = 20;
  int paths_per_house_val_seen = 3;  // new paths in the train houses
  int paths_per_house_unseen = 15;   // val_unseen and test houses
  int paths_tiny = 4;
  // Extra training houses (split train_aug). Each house is seeded independently of the others,
  // so adding them leaves every other split byte-identical; the vocab stays train's.
  int houses_train_aug = 0;
  int paths_per_house_train_aug = 20;
  // Held-out model-selection houses (split val_select), seeded apart from the train_aug houses,
  // so they stay unseen whatever --houses-train-aug is; other splits stay byte-identical.
  int houses_val_select = 0;
  int paths_per_house_val_select = 8;
  int instructions_per_path = 3;
  int min_edges = 4;
  int max_edges = 7;
  float min_geodesic_m = 5.0f;
  float max_geodesic_m = 20.0f;
  float cross_room_fraction = 0.85f;  // share of paths whose start and goal rooms differ
  int threads = 2;                    // houses in parallel; output does not depend on it
  bool progress = true;
  // One process of several (the ranks of an MPI job): this one builds the houses whose index
  // modulo num_shards is `shard`, and gather_to_root (required when num_shards > 1) brings
  // every shard's trajectories to shard 0, which alone writes the split files and the manifest.
  // The output does not depend on num_shards; neither field is part of the manifest.
  int shard = 0;
  int num_shards = 1;
  std::function<std::vector<std::string>(const std::string&)> gather_to_root;
  HouseConfig house;
  NavMeshSettings navmesh;
  NavGraphBuildConfig graph;
  InstructionConfig instructions;
  FollowerConfig follower;  // goal radius 0.5 m, as the R2R-CE teacher
  SimConfig sim;            // forward step / turn angle of the ground-truth actions
  // Throws ConfigError naming the field.
  void Validate() const;
};

// Config as JSON (what manifest.json records under "config").
nlohmann::ordered_json BenchmarkConfigToJson(const BenchmarkConfig& config);

struct SplitSummary {
  std::string name;
  std::vector<std::string> scenes;
  int trajectories = 0;
  int episodes = 0;
  int oracle_successes = 0;  // trajectories whose gt actions end within 3 m of the goal
  double mean_geodesic_m = 0;
  double mean_words = 0;
};

struct BenchmarkSummary {
  // In the order train, val_seen, val_unseen, test, tiny, train_aug, val_select (empty ones left
  // out).
  std::vector<SplitSummary> splits;
  int num_scenes = 0;
  int vocab_size = 0;
  double seconds = 0;
};

// Generates everything under config.out_dir (created when missing) and writes manifest.json.
BenchmarkSummary GenerateBenchmark(const BenchmarkConfig& config);

// One generated house on disk (PLY, navmesh, semantic sidecar; connectivity when `with_graph`);
// returns the navmesh's largest-island area (m2). Used by `safevln gen houses`.
struct HouseFiles {
  std::string ply, navmesh, semantic, connectivity;
  double island_area_m2 = 0;
  int num_rooms = 0;
  int num_viewpoints = 0;
};
HouseFiles WriteHouse(const std::string& scenes_dir, const std::string& name, uint64_t seed,
                      const BenchmarkConfig& config);

// Relative paths of a scene inside the benchmark root.
std::string BenchmarkSceneId(const std::string& name);  // "scenes/<name>/<name>.ply"
std::string BenchmarkSplitFile(const std::string& root, const std::string& split,
                               const std::string& suffix);  // <root>/<split>/<split><suffix>

}  // namespace safevln
