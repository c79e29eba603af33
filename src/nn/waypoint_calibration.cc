#include "safevln/nn/waypoint_calibration.h"

#include <algorithm>
#include <cmath>

#include "safevln/core/error.h"

namespace safevln {

nlohmann::json LogitCalibration::ToJson() const {
  return {{"scale", scale}, {"bias", bias},       {"mse_raw", mse_raw}, {"mse_fit", mse_fit},
          {"r2", r2},       {"samples", samples}, {"cells", cells}};
}

void LogitRegression::Add(double logit, double target) {
  n_ += 1;
  l_ += logit;
  t_ += target;
  ll_ += logit * logit;
  lt_ += logit * target;
  tt_ += target * target;
}

LogitCalibration LogitRegression::Fit() const {
  if (n_ < 2) throw ConfigError("calibration.data", "at least two cells");
  const double ml = l_ / n_, mt = t_ / n_;
  const double var_l = ll_ / n_ - ml * ml;
  const double var_t = tt_ / n_ - mt * mt;
  const double cov = lt_ / n_ - ml * mt;
  if (!(var_l > 1e-12 * std::max(1.0, ll_ / n_))) {
    throw ConfigError("calibration.logits", "not constant over the data");
  }
  LogitCalibration c;
  c.scale = cov / var_l;
  if (!(c.scale > 0)) throw ConfigError("calibration.scale", "> 0 (logits must rise with targets)");
  c.bias = mt - c.scale * ml;
  c.mse_raw = std::max(0.0, (ll_ - 2 * lt_ + tt_) / n_);  // E[(l - t)^2]
  c.mse_fit = std::max(0.0, var_t - cov * cov / var_l);   // E[(a l + b - t)^2] at the optimum
  c.r2 = var_t > 0 ? 1.0 - c.mse_fit / var_t : 0.0;
  c.cells = static_cast<int64_t>(n_);
  return c;
}

LogitCalibration FitLogitScale(const WaypointPredictor& model, const WaypointDataset& data,
                               const TargetHeatmapConfig& targets) {
  if (data.samples.empty()) throw ConfigError("calibration.data", "at least one sample");
  const double current = model.config().logit_scale;
  LogitRegression reg;
  constexpr size_t kBatch = 32;
  for (size_t lo = 0; lo < data.samples.size(); lo += kBatch) {
    const size_t hi = std::min(data.samples.size(), lo + kBatch);
    std::vector<std::vector<ImageF>> panos;
    for (size_t i = lo; i < hi; ++i) panos.push_back(SampleDepthViews(data, data.samples[i]));
    const auto logits = model.PredictLogitsBatch(panos);
    for (size_t i = lo; i < hi; ++i) {
      const WaypointSample& smp = data.samples[i];
      const PolarGrid t = TargetHeatmap(smp.targets, smp.obstacle_range, targets);
      const PolarGrid& l = logits[i - lo];
      for (int k = 0; k < PolarGrid::kSize; ++k) reg.Add(l.data[k] / current, t.data[k]);
    }
  }
  LogitCalibration c = reg.Fit();
  c.samples = static_cast<int64_t>(data.samples.size());
  return c;
}

}  // namespace safevln
