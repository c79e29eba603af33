// PlannerTrainer's torch-free half: the loss and optimiser settings, the loss formula, and the
// trainer calls, forwarded to the torch half (planner_train.cc) through Torch().
#include <algorithm>
#include <cmath>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/nn/planner_train.h"
#include "torch_backend.h"

namespace safevln {

void PlannerLossConfig::Validate() const {
  if (!(lambda1 >= 0 && std::isfinite(lambda1))) throw ConfigError("loss.lambda1", ">= 0");
  if (!(lambda2 >= 0 && std::isfinite(lambda2))) throw ConfigError("loss.lambda2", ">= 0");
  if (lambda1 + lambda2 <= 0) throw ConfigError("loss.lambda1", "lambda1 + lambda2 > 0");
}

void PlannerOptimConfig::Validate() const {
  loss.Validate();
  if (batch_size < 1) throw ConfigError("train.batch_size", ">= 1");
  if (!(lr > 0)) throw ConfigError("train.lr", "> 0");
  if (!(weight_decay >= 0)) throw ConfigError("train.weight_decay", ">= 0");
}

double PlannerLoss(const std::vector<float>& logits, const PlannerSample& s,
                   const PlannerLossConfig& c) {
  SAFEVLN_CHECK(static_cast<int>(logits.size()) == s.num_nodes());
  double mx = -1e300;
  for (int i = 0; i < s.num_nodes(); ++i) {
    if (s.selectable[i]) mx = std::max(mx, static_cast<double>(logits[i]));
  }
  double z = 0;
  for (int i = 0; i < s.num_nodes(); ++i) {
    if (s.selectable[i]) z += std::exp(logits[i] - mx);
  }
  auto logp = [&](int i) { return logits[i] - mx - std::log(z); };
  double loss = 0;
  if (s.best >= 0 && s.selectable[s.best]) loss -= c.lambda1 * logp(s.best);
  if (s.second >= 0 && s.selectable[s.second]) loss -= c.lambda2 * logp(s.second);
  return loss;
}

PlannerTrainer::PlannerTrainer(PlannerModel* model, const PlannerOptimConfig& config) {
  SAFEVLN_CHECK(model != nullptr);
  config.Validate();
  impl_ = Torch().CreatePlannerTrainer(model, config);
}

PlannerTrainer::~PlannerTrainer() = default;

PlannerEpochStats PlannerTrainer::TrainEpoch(const std::vector<PlannerSample>& samples,
                                             uint64_t seed, bool progress) {
  return impl_->TrainEpoch(samples, seed, progress);
}

PlannerEpochStats PlannerTrainer::Evaluate(const std::vector<PlannerSample>& samples) const {
  return impl_->Evaluate(samples);
}

void PlannerTrainer::SaveState(const std::string& path) const { impl_->SaveState(path); }
void PlannerTrainer::LoadState(const std::string& path) { impl_->LoadState(path); }

}  // namespace safevln
