// Training of the waypoint predictor (`safevln train waypoint`): encoder pretraining on the
// views' free-range profiles, then the predictor with MSE on logits against the CWP target
// heatmaps (or cross-entropy against the normalised targets or their softmax), yaw
// augmentation by whole views, validation every
// epoch, atomic checkpoints, --resume and a JSON log. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "safevln/core/rank_group.h"
#include "safevln/nn/train_state.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {

// kMse: the reference (MSE on logits against the peak-10 CWP targets). kSoftCrossEntropy:
// cross-entropy against the targets normalised to sum 1. kSoftmaxCrossEntropy: cross-entropy
// against softmax(targets), the heatmap a perfect fit of the reference loss would give.
enum class WaypointLoss { kMse, kSoftCrossEntropy, kSoftmaxCrossEntropy };

const char* WaypointLossName(WaypointLoss loss);

struct WaypointTrainConfig {
  WaypointModelConfig model;
  TargetHeatmapConfig target;
  WaypointLoss loss = WaypointLoss::kMse;
  // > 0 adds beyond_weight * mean over the cells beyond the free range (BeyondFreeRange) of
  // relu(log p - log beyond_floor): it pushes their probability below beyond_floor (an order
  // below the occupancy mask's delta by default), whatever the main loss.
  float beyond_weight = 0.0f;
  float beyond_floor = 1e-5f;
  int epochs = 30;
  int batch_size = 16;
  float lr = 1e-3f;
  float weight_decay = 1e-4f;
  // Encoder pretraining: regress each view's free range (navmesh stepping) in 10 column groups.
  int pretrain_epochs = 3;
  bool freeze_encoder = false;  // after pretraining: frozen (true) or fine-tuned (false)
  bool rotate_augment = true;   // random roll of the panorama by whole views
  uint64_t seed = 1;
  int threads = 2;
  std::string out_dir = "out/train/waypoint";
  bool resume = false;
  int stop_after_epochs = 0;  // > 0: stop after this many epochs in this call (time boxing)
  bool progress = true;
  // Data-parallel ranks (rank_group.h; nullptr = this process alone). Each rank takes a share
  // of every batch and of the validation batches; the gradients are summed over the ranks;
  // only rank 0 validates with `validate` and writes files. Not part of the configuration: a
  // run may resume with another number of ranks.
  const RankGroup* ranks = nullptr;
  void Validate() const;  // throws ConfigError
  nlohmann::json ToJson() const;
};

// The training loss of one sample: `logits` and `target` (TargetHeatmap) as 120 x 12 grids.
// kSoftCrossEntropy gives 0 for a target without any mass (such samples are skipped).
double HeatmapLossOf(const PolarGrid& logits, const PolarGrid& target, WaypointLoss loss);

// Called after every epoch with the current model; returns metrics for the log. The key
// "target_to_prediction_m" (lower is better), when present, selects best.ckpt; otherwise the
// validation loss does.
using WaypointValidator = std::function<nlohmann::json(const WaypointPredictor&)>;

struct WaypointTrainResult {
  nlohmann::json log;        // also <out_dir>/train_log.json
  std::string best_path;     // <out_dir>/best.ckpt
  std::string last_path;     // <out_dir>/last.ckpt
  double seconds = 0;        // this call's wall time
  double epoch_seconds = 0;  // summed over every logged epoch, across resumes
};

// The resumable state of a run in config.out_dir (train_state.h); Load() checks that a
// recorded run has this configuration, e.g. before any data is rendered.
TrainStateStore WaypointTrainState(const WaypointTrainConfig& config);

// Outputs in config.out_dir: last.ckpt after every epoch, best.ckpt, train_log.json,
// config.json, and the resume state (state.json + resume/, train_state.h). With resume,
// continues after the last committed epoch.
WaypointTrainResult TrainWaypointPredictor(const WaypointDataset& train, const WaypointDataset& val,
                                           const WaypointTrainConfig& config,
                                           const WaypointValidator& validate = nullptr);

// Range-profile target of one view for encoder pretraining: 10 groups of 3 heading rows
// spanning the view's 90 deg (left to right), min obstacle range / 3.25.
std::array<float, 10> ViewRangeProfile(const WaypointSample& s, int view);

}  // namespace safevln
