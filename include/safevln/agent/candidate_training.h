// Imitation learning of the candidate policies (`safevln train cwp`, `train gridmm`), as the
// references train them
// but in DAgger-style rounds: each round rolls the candidate agent over training episodes with
// a mixed policy (at every decision the teacher's choice with probability p, else the
// model's; p = start * decay^round, the reference's 0.5^(k + 1) schedule for the default start
// 0.5), stores every episode as a sequence of teacher-labelled steps (view features cached, so
// epochs need no rendering), then trains on the aggregated buffer with cross-entropy through
// the recurrence. Outputs in out_dir: last.ckpt, best.ckpt (by validation SR, then SPL),
// buffer_<round>.bin, state.json + resume/, train_log.json, config.json; --resume continues
// after the last finished round.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/candidate_agent.h"
#include "safevln/agent/learned_candidate_policy.h"
#include "safevln/agent/scene_rollouts.h"
#include "safevln/nn/candidate_policy_model.h"

namespace safevln {

struct CandidateRolloutConfig {
  double teacher_prob = 1.0;          // per decision: execute the teacher's choice
  bool grid_memory = false;           // record the GridMM-style policy\'s memory inputs
  HeatmapPredictorFactory waypoints;  // inner waypoint source (empty = geometric)
  uint64_t seed = 1;
  int threads = 2;
  bool progress = true;
};

// Rolls the candidate agent (Safe-VLN off) over `episodes` and returns one labelled sequence
// per episode in episode order (deterministic for the seed, any thread count). models.policy
// may be null only when teacher_prob == 1.
std::vector<CandidateEpisodeSample> CollectCandidateEpisodes(
    const std::vector<Episode>& episodes, const std::string& scenes_dir,
    const CandidateAgentModels& models, const CandidateAgentConfig& agent, const SimConfig& sim,
    const CandidateRolloutConfig& config, RolloutStats* stats = nullptr);

struct CandidateTrainConfig {
  CandidatePolicyConfig model;  // feature_dim is set from the encoders
  CandidatePolicyOptimConfig optim;
  int rounds = 3;
  int epochs_per_round = 2;
  int episodes_per_round = 0;  // 0 = all training episodes; else a seeded subset per round
  double teacher_prob_start = 1.0;
  double teacher_prob_decay = 0.5;
  HeatmapPredictorFactory waypoints;          // rollout waypoint source (empty = geometric)
  std::string waypoint_source = "geometric";  // its name, for config.json
  uint64_t seed = 1;
  int threads = 2;
  int torch_threads = 0;  // training threads (0 = threads)
  std::string out_dir = "out/train/cwp";
  bool resume = false;
  int stop_after_rounds = 0;  // > 0: stop after this many rounds in this call
  bool progress = true;
  void Validate() const;  // throws ConfigError
  nlohmann::json ToJson() const;
};

// Metrics of the current policy on validation episodes; keys "success" and "spl" select
// best.ckpt.
using CandidateValidator = std::function<nlohmann::json(const CandidateAgentModels&)>;

struct CandidateTrainResult {
  nlohmann::json log;
  std::string best_path, last_path;
  double seconds = 0;
};

CandidateTrainResult TrainCandidatePolicy(const EpisodeFile& train, const std::string& scenes_dir,
                                          const LearnedAgentModels& encoders,
                                          const CandidateAgentConfig& agent, const SimConfig& sim,
                                          const CandidateTrainConfig& config,
                                          const CandidateValidator& validate = nullptr);

}  // namespace safevln
