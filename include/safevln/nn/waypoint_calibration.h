// Rescaling of the waypoint predictor's logits (WaypointModelConfig::logit_scale), which sets
// how sharp its heatmap is against the mask's absolute delta (H* = norm(H + delta M)) without
// changing any ranking. Two definitions of "the reference's scale", which can disagree
// (docs/waypoint.md, "Heatmap scale and delta"):
//   - least squares: the affine map a * logit + b that best regresses the peak-10 CWP targets
//     (the reference's MSE loss restricted to rescaling); attenuated when the fit is poor;
//   - entropy: the scale at which the mean heatmap entropy equals a reference's (the softmax
//     of the targets, or a reference model's heatmaps).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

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
  double count_ = 0;
  double sum_l_ = 0, sum_t_ = 0, sum_ll_ = 0, sum_lt_ = 0, sum_tt_ = 0;
};

// Raw logits (logit_scale 1) of every sample of `data`, in order.
std::vector<PolarGrid> RawDatasetLogits(const WaypointPredictor& model,
                                        const WaypointDataset& data);
// The CWP targets (TargetHeatmap) of every sample of `data`, in order.
std::vector<PolarGrid> DatasetTargets(const WaypointDataset& data,
                                      const TargetHeatmapConfig& targets = {});

// Mean over the grids of the entropy (nats) of softmax(scale * grid) over its 1440 cells.
double MeanSoftmaxEntropy(const std::vector<PolarGrid>& logits, double scale = 1.0);
// The scale s with MeanSoftmaxEntropy(logits, s) == entropy_nats: the rescaling that makes
// the heatmaps as sharp on average as a reference's. Bisection on log s over [1e-4, 1e4]
// (the mean entropy falls monotonically with s). Throws ConfigError when entropy_nats is not
// reachable in that range (e.g. constant logits).
double EntropyMatchedScale(const std::vector<PolarGrid>& logits, double entropy_nats);

// Least-squares fit over every cell of every sample of `data` (targets: TargetHeatmap with
// `targets`). The model's current logit_scale is ignored (the fit is on raw logits). Throws
// ConfigError when the data is empty or the logits are constant.
LogitCalibration FitLogitScale(const WaypointPredictor& model, const WaypointDataset& data,
                               const TargetHeatmapConfig& targets = {});
// The same from precomputed raw logits and targets (equal sizes).
LogitCalibration FitLogitScale(const std::vector<PolarGrid>& raw_logits,
                               const std::vector<PolarGrid>& targets);

}  // namespace safevln
