// Imitation-learning updates of the planner on stored samples (the torch half of
// PlannerTrainer, planner_trainer.cc).
#include "safevln/nn/planner_train.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "checkpoint.h"
#include "data_parallel.h"
#include "planner_net.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "torch_backend_impl.h"

namespace safevln {

namespace {

struct TorchPlannerTrainer final : PlannerTrainer::Impl {
  PlannerModel* model = nullptr;
  PlannerOptimConfig config;
  std::unique_ptr<torch::optim::AdamW> opt;

  PlannerEpochStats TrainEpoch(const std::vector<PlannerSample>& samples, uint64_t seed,
                               bool progress) override;
  PlannerEpochStats Evaluate(const std::vector<PlannerSample>& samples) const override;
  void SaveState(const std::string& path) const override;
  void LoadState(const std::string& path) override;
};

std::vector<const PlannerSample*> Labelled(const std::vector<PlannerSample>& samples) {
  std::vector<const PlannerSample*> out;
  for (const auto& s : samples) {
    if (s.best >= 0 && s.selectable[s.best]) out.push_back(&s);
  }
  return out;
}

// Shuffled, then sorted by node count within windows of 16 batches so that batches carry
// little padding; batch order shuffled again.
std::vector<const PlannerSample*> BucketedOrder(std::vector<const PlannerSample*> v, int bs,
                                                uint64_t seed) {
  Rng rng(seed);
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.UniformInt(i)]);
  const size_t window = static_cast<size_t>(bs) * 16;
  for (size_t k = 0; k < v.size(); k += window) {
    std::stable_sort(v.begin() + static_cast<long>(k),
                     v.begin() + static_cast<long>(std::min(v.size(), k + window)),
                     [](const PlannerSample* a, const PlannerSample* b) {
                       return a->num_nodes() < b->num_nodes();
                     });
  }
  std::vector<std::vector<const PlannerSample*>> batches;
  for (size_t k = 0; k < v.size(); k += static_cast<size_t>(bs)) {
    batches.emplace_back(v.begin() + static_cast<long>(k),
                         v.begin() + static_cast<long>(std::min(v.size(), k + bs)));
  }
  for (size_t i = batches.size(); i > 1; --i) std::swap(batches[i - 1], batches[rng.UniformInt(i)]);
  std::vector<const PlannerSample*> out;
  for (const auto& b : batches) out.insert(out.end(), b.begin(), b.end());
  return out;
}

int64_t Correct(const torch::Tensor& logits, const PlannerBatch& b) {
  return logits.argmax(1).eq(b.best).sum().item<int64_t>();
}

}  // namespace

std::unique_ptr<PlannerTrainer::Impl> TorchBackendImpl::CreatePlannerTrainer(
    PlannerModel* model, const PlannerOptimConfig& config) const {
  auto impl = std::make_unique<TorchPlannerTrainer>();
  impl->model = model;
  impl->config = config;
  impl->opt = std::make_unique<torch::optim::AdamW>(
      TorchImpl(*model).net->parameters(),
      torch::optim::AdamWOptions(config.lr).weight_decay(config.weight_decay));
  return impl;
}

PlannerEpochStats TorchPlannerTrainer::TrainEpoch(const std::vector<PlannerSample>& samples,
                                                  uint64_t seed, bool progress) {
  auto& net = TorchImpl(*model).net;
  const auto& mc = model->config();
  const std::vector<const PlannerSample*> order =
      BucketedOrder(Labelled(samples), config.batch_size, seed);
  const RankGroup& ranks = config.ranks ? *config.ranks : OneProcess();
  // Dropout draws: rank 0 keeps one process's stream, the other ranks draw their own (the same
  // stream on every rank would give the k-th sample of each share the same masks).
  const uint64_t draws = DeriveSeed(seed, 7);
  torch::manual_seed(ranks.rank() == 0 ? draws : DeriveSeed(draws, ranks.rank()));
  net->train();
  Stopwatch watch;
  const std::vector<torch::Tensor> params = net->parameters();
  // Loss sum, correct choices, samples: this rank's, summed over the ranks at the end.
  std::vector<double> totals = {0.0, 0.0, 0.0};
  const size_t bs = static_cast<size_t>(config.batch_size);
  ProgressBar bar("planner epoch", order.size(), progress && ranks.is_root());
  for (size_t k = 0; k < order.size(); k += bs) {
    const size_t n = std::min(order.size(), k + bs) - k;
    const auto [first, last] = RankShare(n, ranks.rank(), ranks.size());
    opt->zero_grad();
    nn_internal::LossTerm term;
    if (first < last) {
      const std::vector<const PlannerSample*> batch(order.begin() + static_cast<long>(k + first),
                                                    order.begin() + static_cast<long>(k + last));
      const PlannerBatch b = MakePlannerBatch(batch, mc);
      const auto logits = net->forward(b);
      const auto per = PlannerLossTensor(logits, b, config.loss);
      term = {per.mean(), static_cast<double>(batch.size())};
      totals[0] += per.sum().item<double>();
      totals[1] += static_cast<double>(Correct(logits.detach(), b));
      totals[2] += static_cast<double>(batch.size());
    }
    const torch::Tensor loss = nn_internal::BatchLossShare({term}, ranks);
    if (loss.defined()) loss.backward();
    nn_internal::SumGradients(params, ranks);
    if (config.grad_clip > 0) {
      torch::nn::utils::clip_grad_norm_(params, config.grad_clip);
    }
    opt->step();
    char note[64];
    std::snprintf(note, sizeof(note), "loss %.3f", totals[0] / std::max(1.0, totals[2]));
    bar.Advance(n, ranks.distributed() ? "" : note);
  }
  bar.Finish();
  net->eval();
  totals = nn_internal::SumOverRanks(totals, ranks);
  PlannerEpochStats st;
  st.samples = static_cast<int>(totals[2]);
  st.loss = st.samples ? totals[0] / st.samples : 0.0;
  st.accuracy = st.samples ? totals[1] / st.samples : 0.0;
  st.seconds = watch.Seconds();
  return st;
}

PlannerEpochStats TorchPlannerTrainer::Evaluate(const std::vector<PlannerSample>& samples) const {
  c10::InferenceMode guard;
  auto& net = TorchImpl(*model).net;
  const std::vector<const PlannerSample*> all = Labelled(samples);
  PlannerEpochStats st;
  double loss_sum = 0;
  int64_t correct = 0;
  const size_t bs = 64;
  for (size_t k = 0; k < all.size(); k += bs) {
    const std::vector<const PlannerSample*> batch(
        all.begin() + static_cast<long>(k),
        all.begin() + static_cast<long>(std::min(all.size(), k + bs)));
    const PlannerBatch b = MakePlannerBatch(batch, model->config());
    const auto logits = net->forward(b);
    loss_sum += PlannerLossTensor(logits, b, config.loss).sum().item<double>();
    correct += Correct(logits, b);
    st.samples += static_cast<int>(batch.size());
  }
  st.loss = st.samples ? loss_sum / st.samples : 0.0;
  st.accuracy = st.samples ? static_cast<double>(correct) / st.samples : 0.0;
  return st;
}

void TorchPlannerTrainer::SaveState(const std::string& path) const {
  nn_internal::SaveOptimizerState(*opt, path);
}

void TorchPlannerTrainer::LoadState(const std::string& path) {
  nn_internal::LoadOptimizerState(*opt, path);
}

}  // namespace safevln
