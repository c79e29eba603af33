#include "safevln/nn/waypoint_calibration.h"

#include <algorithm>
#include <cmath>

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

nlohmann::json LogitCalibration::ToJson() const {
  return {{"scale", scale}, {"bias", bias},       {"mse_raw", mse_raw}, {"mse_fit", mse_fit},
          {"r2", r2},       {"samples", samples}, {"cells", cells}};
}

void LogitRegression::Add(double logit, double target) {
  count_ += 1;
  sum_l_ += logit;
  sum_t_ += target;
  sum_ll_ += logit * logit;
  sum_lt_ += logit * target;
  sum_tt_ += target * target;
}

LogitCalibration LogitRegression::Fit() const {
  if (count_ < 2) throw ConfigError("calibration.data", "at least two cells");
  const double ml = sum_l_ / count_, mt = sum_t_ / count_;
  const double var_l = sum_ll_ / count_ - ml * ml;
  const double var_t = sum_tt_ / count_ - mt * mt;
  const double cov = sum_lt_ / count_ - ml * mt;
  if (!(var_l > 1e-12 * std::max(1.0, sum_ll_ / count_))) {
    throw ConfigError("calibration.logits", "logits that vary over the data (all equal)");
  }
  LogitCalibration c;
  c.scale = cov / var_l;
  if (!(c.scale > 0)) {
    throw ConfigError("calibration.scale", "logits that rise with the targets (slope <= 0)");
  }
  c.bias = mt - c.scale * ml;
  c.mse_raw = std::max(0.0, (sum_ll_ - 2 * sum_lt_ + sum_tt_) / count_);  // E[(l - t)^2]
  c.mse_fit = std::max(0.0, var_t - cov * cov / var_l);  // E[(a l + b - t)^2] at the optimum
  c.r2 = var_t > 0 ? 1.0 - c.mse_fit / var_t : 0.0;
  c.cells = static_cast<int64_t>(count_);
  return c;
}

std::vector<PolarGrid> RawDatasetLogits(const WaypointPredictor& model,
                                        const WaypointDataset& data) {
  const float inv_scale = 1.0f / model.config().logit_scale;
  std::vector<PolarGrid> out;
  out.reserve(data.samples.size());
  constexpr size_t kBatch = 32;
  for (size_t lo = 0; lo < data.samples.size(); lo += kBatch) {
    const size_t hi = std::min(data.samples.size(), lo + kBatch);
    std::vector<std::vector<ImageF>> panos;
    for (size_t i = lo; i < hi; ++i) panos.push_back(SampleDepthViews(data, data.samples[i]));
    for (PolarGrid& g : model.PredictLogitsBatch(panos)) {
      for (float& v : g.data) v *= inv_scale;
      out.push_back(g);
    }
  }
  return out;
}

std::vector<PolarGrid> DatasetTargets(const WaypointDataset& data,
                                      const TargetHeatmapConfig& targets) {
  std::vector<PolarGrid> out;
  out.reserve(data.samples.size());
  for (const WaypointSample& s : data.samples) {
    out.push_back(TargetHeatmap(s.targets, s.obstacle_range, targets));
  }
  return out;
}

namespace {

double SoftmaxEntropy(const PolarGrid& logits, double scale) {
  const double mx = scale * *std::max_element(logits.data.begin(), logits.data.end());
  double z = 0, weighted = 0;
  for (float l : logits.data) {
    const double x = scale * l - mx;
    const double e = std::exp(x);
    z += e;
    weighted += e * x;
  }
  return std::log(z) - weighted / z;  // -sum p log p with p = e^x / z
}

}  // namespace

double MeanSoftmaxEntropy(const std::vector<PolarGrid>& logits, double scale) {
  SAFEVLN_CHECK(!logits.empty());
  double sum = 0;
  for (const PolarGrid& g : logits) sum += SoftmaxEntropy(g, scale);
  return sum / static_cast<double>(logits.size());
}

double EntropyMatchedScale(const std::vector<PolarGrid>& logits, double entropy_nats) {
  if (logits.empty()) throw ConfigError("calibration.data", "at least one sample");
  double lo = std::log(1e-4), hi = std::log(1e4);
  if (!(MeanSoftmaxEntropy(logits, std::exp(lo)) > entropy_nats &&
        MeanSoftmaxEntropy(logits, std::exp(hi)) < entropy_nats)) {
    throw ConfigError("calibration.entropy",
                      "a reference entropy reachable with scales 1e-4 .. 1e4");
  }
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (MeanSoftmaxEntropy(logits, std::exp(mid)) > entropy_nats ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

LogitCalibration FitLogitScale(const std::vector<PolarGrid>& raw_logits,
                               const std::vector<PolarGrid>& targets) {
  if (raw_logits.empty()) throw ConfigError("calibration.data", "at least one sample");
  SAFEVLN_CHECK(raw_logits.size() == targets.size());
  LogitRegression reg;
  for (size_t i = 0; i < raw_logits.size(); ++i) {
    for (int k = 0; k < PolarGrid::kSize; ++k) reg.Add(raw_logits[i].data[k], targets[i].data[k]);
  }
  LogitCalibration c = reg.Fit();
  c.samples = static_cast<int64_t>(raw_logits.size());
  return c;
}

LogitCalibration FitLogitScale(const WaypointPredictor& model, const WaypointDataset& data,
                               const TargetHeatmapConfig& targets) {
  if (data.samples.empty()) throw ConfigError("calibration.data", "at least one sample");
  return FitLogitScale(RawDatasetLogits(model, data), DatasetTargets(data, targets));
}

}  // namespace safevln
