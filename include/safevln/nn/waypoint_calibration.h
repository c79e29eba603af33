// Calibration of the waypoint predictor's logit scale against the reference's heatmap scale.
//
// The occupancy mask removes a masked cell only when its probability is below delta
// (H* = norm(H + delta M), design.md), so delta = 1e-4 has the paper's meaning only for a
// heatmap on the reference predictor's scale: softmax of logits regressed (MSE) onto the
// peak-10 CWP targets. A predictor trained with another loss (our soft-target cross-entropy)
// ranks cells the same way at any positive scale but puts a different probability on them.
// FitLogitScale finds the affine map a * logit + b that best regresses the CWP targets in the
// least-squares sense, i.e. the reference's own loss restricted to rescaling our logits; the
// bias cancels in the softmax, so only `scale` is kept (WaypointModelConfig::logit_scale).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {

struct LogitCalibration {
  double scale = 1.0;    // a, applied to the model's raw logits (logit_scale 1)
  double bias = 0.0;     // b (informative only: the softmax ignores it)
  double mse_raw = 0.0;  // MSE of the raw logits against the targets (the reference loss)
  double mse_fit = 0.0;  // MSE of a * logit + b
  double r2 = 0.0;       // 1 - mse_fit / variance of the targets
  int64_t samples = 0;   // panoramas
  int64_t cells = 0;     // samples * 1440
  nlohmann::json ToJson() const;
};

// Simple linear regression of targets on logits, accumulated in double.
class LogitRegression {
 public:
  void Add(double logit, double target);
  // Throws ConfigError with fewer than two distinct logits or a scale that is not > 0.
  LogitCalibration Fit() const;

 private:
  double n_ = 0, l_ = 0, t_ = 0, ll_ = 0, lt_ = 0, tt_ = 0;
};

// Least-squares fit over every cell of every sample of `data` (targets: TargetHeatmap with
// `targets`). The model's current logit_scale is ignored (the fit is on raw logits). Throws
// ConfigError when the data is empty or the logits are constant.
LogitCalibration FitLogitScale(const WaypointPredictor& model, const WaypointDataset& data,
                               const TargetHeatmapConfig& targets = {});

}  // namespace safevln
