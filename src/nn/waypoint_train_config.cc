// The waypoint trainer's torch-free half: its configuration, the resume state and the
// encoder pretraining target; training itself runs in the torch half (waypoint_train.cc).
#include <algorithm>

#include "safevln/core/error.h"
#include "safevln/nn/waypoint_train.h"
#include "torch_backend.h"

namespace safevln {
namespace {

constexpr float kMaxRange = 3.25f;

}  // namespace

std::array<float, 10> ViewRangeProfile(const WaypointSample& s, int view) {
  std::array<float, 10> out{};
  for (int g = 0; g < 10; ++g) {
    float m = kMaxRange;
    for (int j = 0; j < 3; ++j) {
      const int row = ((10 * view - 15 + 3 * g + j) % 120 + 120) % 120;
      m = std::min(m, s.obstacle_range[static_cast<size_t>(row)]);
    }
    out[static_cast<size_t>(g)] = m / kMaxRange;
  }
  return out;
}

void WaypointTrainConfig::Validate() const {
  model.Validate();
  if (epochs < 0 || pretrain_epochs < 0) throw ConfigError("train.epochs", ">= 0");
  if (batch_size < 1) throw ConfigError("train.batch_size", ">= 1");
  if (!(lr > 0)) throw ConfigError("train.lr", "> 0");
  if (!(beyond_weight >= 0)) throw ConfigError("train.beyond_weight", ">= 0");
  if (!(beyond_floor > 0 && beyond_floor < 1)) throw ConfigError("train.beyond_floor", "in (0, 1)");
  if (!(weight_decay >= 0)) throw ConfigError("train.weight_decay", ">= 0");
  if (stop_after_epochs < 0) throw ConfigError("train.stop_after_epochs", ">= 0");
  if (threads < 1) throw ConfigError("train.threads", ">= 1");
  if (out_dir.empty()) throw ConfigError("train.out_dir", "non-empty");
}

const char* WaypointLossName(WaypointLoss loss) {
  switch (loss) {
    case WaypointLoss::kMse:
      return "mse";
    case WaypointLoss::kSoftCrossEntropy:
      return "ce";
    case WaypointLoss::kSoftmaxCrossEntropy:
      return "ce-softmax";
  }
  return "?";
}

nlohmann::json WaypointTrainConfig::ToJson() const {
  return {{"model", model.ToJson()},
          {"target",
           {{"sigma_heading_bins", target.sigma_heading_bins},
            {"sigma_range_bins", target.sigma_range_bins},
            {"peak", target.peak}}},
          {"loss", WaypointLossName(loss)},
          {"beyond_weight", beyond_weight},
          {"beyond_floor", beyond_floor},
          {"epochs", epochs},
          {"batch_size", batch_size},
          {"lr", lr},
          {"weight_decay", weight_decay},
          {"pretrain_epochs", pretrain_epochs},
          {"freeze_encoder", freeze_encoder},
          {"rotate_augment", rotate_augment},
          {"seed", seed},
          {"threads", threads}};
}

TrainStateStore WaypointTrainState(const WaypointTrainConfig& config) {
  // Everything must match, the thread count too: it changes the result bits (the order of
  // LibTorch's parallel reductions; docs/model-card.md).
  return TrainStateStore(config.out_dir, config.ToJson(), {});
}

double HeatmapLossOf(const PolarGrid& logits, const PolarGrid& target, WaypointLoss loss) {
  return Torch().HeatmapLossOf(logits, target, loss);
}

WaypointTrainResult TrainWaypointPredictor(const WaypointDataset& train, const WaypointDataset& val,
                                           const WaypointTrainConfig& config,
                                           const WaypointValidator& validate) {
  return Torch().TrainWaypointPredictor(train, val, config, validate);
}

}  // namespace safevln
