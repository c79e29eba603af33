// Imitation learning of the learned planner (`safevln train agent`): DAgger-style rounds of
// scheduled sampling. Each round rolls the ETPNav agent over training episodes with a mixed
// policy (at every planning step the teacher's choice with probability p, else the model's),
// stores one PlannerSample per planning step with the teacher's labels (best: STOP within
// 1.5 m else the ghost nearest to the goal; second: the next ghost, Safe-VLN's lambda2 target),
// then trains on the aggregated buffer for a few epochs and decays p. Node embeddings are
// stored in the samples, so epochs need no rendering. Outputs in out_dir: last.ckpt,
// last_optim.pt, best.ckpt (by validation SR, then SPL), buffer_<round>.bin, state.json,
// train_log.json, config.json; --resume continues after the last finished round.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/etpnav_agent.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/agent/scene_rollouts.h"
#include "safevln/core/rank_group.h"
#include "safevln/data/episode.h"
#include "safevln/nn/planner_sample.h"
#include "safevln/nn/planner_train.h"

namespace safevln {

struct PlannerRolloutConfig {
  double teacher_prob = 1.0;  // per planning step: execute the teacher's choice
  // Waypoint source of the rollouts (empty = GeometricHeatmapPredictor); training on the
  // source used at evaluation avoids a train/test mismatch in the ghosts the planner sees.
  HeatmapPredictorFactory waypoints;
  uint64_t seed = 1;
  int threads = 2;  // episodes in parallel (torch runs single-threaded per call)
  bool progress = true;
  // Ranks that share the rollouts (rank_group.h; nullptr = this process alone): each rolls
  // out whole scenes (scene_shards.h) and every rank receives every sample. Collective.
  const RankGroup* ranks = nullptr;
};

// Rolls the agent over `episodes` (scene files: <scenes_dir>/<scene_id> and the .navmesh beside
// it) and returns the samples in episode order (deterministic for the seed, any thread or rank
// count). models.planner may be null only when teacher_prob == 1.
std::vector<PlannerSample> CollectPlannerSamples(const std::vector<Episode>& episodes,
                                                 const std::string& scenes_dir,
                                                 const LearnedAgentModels& models,
                                                 const EtpNavConfig& agent, const SimConfig& sim,
                                                 const PlannerRolloutConfig& config,
                                                 RolloutStats* stats = nullptr);

struct PlannerTrainConfig {
  PlannerModelConfig model;  // embedding_dim is set from the encoders
  PlannerOptimConfig optim;
  int rounds = 4;
  int epochs_per_round = 3;
  int first_round_epochs = 0;       // epochs of round 1 (0 = epochs_per_round)
  int episodes_per_round = 0;       // 0 = all training episodes; else a seeded subset per round
  double teacher_prob_start = 1.0;  // round r uses start * decay^r
  double teacher_prob_decay = 0.5;
  bool mask = false;  // rollouts with Safe-VLN's occupancy mask fused into the waypoints
  // > 0: rollouts with physical dynamic obstacles at this probability per selected waypoint
  // (navmeshes are then built from the meshes). The teacher's labels see the obstacles, so the
  // planner learns what to do with a person in view. Validation runs stay without them.
  double dynamic_probability = 0.0;
  HeatmapPredictorFactory waypoints;          // rollout waypoint source (empty = geometric)
  std::string waypoint_source = "geometric";  // its name, for config.json
  uint64_t seed = 1;
  int threads = 2;        // rollout workers
  int torch_threads = 0;  // training threads (0 = threads)
  std::string out_dir = "out/train/agent";
  bool resume = false;
  // Rounds whose buffer_<round>.bin exists here are loaded instead of rolled out (retraining
  // with other model settings on the same encoder features).
  std::string reuse_buffers_dir;
  int stop_after_rounds = 0;  // > 0: stop after this many rounds in this call (time boxing)
  bool progress = true;
  // Data-parallel ranks (rank_group.h; nullptr = this process alone): rollouts split by scene,
  // every batch split among the ranks with summed gradients; rank 0 validates and writes every
  // file. Not part of the configuration: a run may resume with another number of ranks.
  const RankGroup* ranks = nullptr;
  void Validate() const;  // throws ConfigError
  nlohmann::json ToJson() const;
};

// Metrics of the current models on validation episodes (e.g. SR/SPL of a val_unseen subset).
// Keys "success" and "spl", when present, select best.ckpt.
using PlannerValidator = std::function<nlohmann::json(const LearnedAgentModels&)>;

struct PlannerTrainResult {
  nlohmann::json log;
  std::string best_path, last_path;
  double seconds = 0;
};

// `encoders` carries the RGB and depth encoders (its planner is ignored).
PlannerTrainResult TrainLearnedPlanner(const EpisodeFile& train, const std::string& scenes_dir,
                                       const LearnedAgentModels& encoders,
                                       const EtpNavConfig& agent, const SimConfig& sim,
                                       const PlannerTrainConfig& config,
                                       const PlannerValidator& validate = nullptr);

}  // namespace safevln
