// Imitation-learning updates of the candidate policy on stored episodes (the torch half of
// CandidatePolicyTrainer): cross-entropy on every labelled step, back-propagated through the
// recurrence of whole episodes.
#include <algorithm>
#include <sstream>

#include "candidate_policy_net.h"
#include "checkpoint.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "torch_backend_impl.h"

namespace safevln {
namespace {

struct TorchCandidatePolicyTrainer final : CandidatePolicyTrainer::Impl {
  CandidatePolicyModel* model = nullptr;
  CandidatePolicyOptimConfig config;
  std::unique_ptr<torch::optim::AdamW> opt;

  CandidatePolicyEpochStats TrainEpoch(const std::vector<CandidateEpisodeSample>& episodes,
                                       uint64_t seed, bool progress) override;
  CandidatePolicyEpochStats Evaluate(
      const std::vector<CandidateEpisodeSample>& episodes) const override;
  void SaveState(const std::string& path) const override;
  void LoadState(const std::string& path) override;
};

std::vector<const CandidateEpisodeSample*> NonEmpty(const std::vector<CandidateEpisodeSample>& v) {
  std::vector<const CandidateEpisodeSample*> out;
  for (const auto& e : v) {
    if (!e.steps.empty()) out.push_back(&e);
  }
  return out;
}

// Shuffled, then sorted by length within windows of 16 batches (little padding), batch order
// shuffled again.
std::vector<std::vector<const CandidateEpisodeSample*>> Batches(
    std::vector<const CandidateEpisodeSample*> v, size_t bs, uint64_t seed) {
  Rng rng(seed);
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.UniformInt(i)]);
  const size_t window = bs * 16;
  for (size_t k = 0; k < v.size(); k += window) {
    std::stable_sort(
        v.begin() + static_cast<long>(k),
        v.begin() + static_cast<long>(std::min(v.size(), k + window)),
        [](const auto* a, const auto* b) { return a->steps.size() < b->steps.size(); });
  }
  std::vector<std::vector<const CandidateEpisodeSample*>> batches;
  for (size_t k = 0; k < v.size(); k += bs) {
    batches.emplace_back(v.begin() + static_cast<long>(k),
                         v.begin() + static_cast<long>(std::min(v.size(), k + bs)));
  }
  for (size_t i = batches.size(); i > 1; --i) std::swap(batches[i - 1], batches[rng.UniformInt(i)]);
  return batches;
}

CandidatePolicyEpochStats Finish(double loss_sum, int64_t steps, int64_t correct, int episodes) {
  CandidatePolicyEpochStats st;
  st.steps = static_cast<int>(steps);
  st.episodes = episodes;
  st.loss = steps ? loss_sum / steps : 0.0;
  st.accuracy = steps ? static_cast<double>(correct) / steps : 0.0;
  return st;
}

}  // namespace

std::unique_ptr<CandidatePolicyTrainer::Impl> TorchBackendImpl::CreateCandidatePolicyTrainer(
    CandidatePolicyModel* model, const CandidatePolicyOptimConfig& config) const {
  auto impl = std::make_unique<TorchCandidatePolicyTrainer>();
  impl->model = model;
  impl->config = config;
  impl->opt = std::make_unique<torch::optim::AdamW>(
      TorchImpl(*model).net->parameters(),
      torch::optim::AdamWOptions(config.lr).weight_decay(config.weight_decay));
  return impl;
}

CandidatePolicyEpochStats TorchCandidatePolicyTrainer::TrainEpoch(
    const std::vector<CandidateEpisodeSample>& episodes, uint64_t seed, bool progress) {
  auto& net = TorchImpl(*model).net;
  const auto batches =
      Batches(NonEmpty(episodes), static_cast<size_t>(config.batch_episodes), seed);
  torch::manual_seed(DeriveSeed(seed, 7));
  net->train();
  double loss_sum = 0;
  int64_t steps = 0, correct = 0;
  int done = 0;
  ProgressBar bar(model->config().architecture + " epoch", NonEmpty(episodes).size(), progress);
  for (const auto& batch : batches) {
    const CandidateSequenceLoss f = CandidateSequenceForward(*net, batch);
    if (f.steps > 0) {
      const auto loss = f.loss_sum / static_cast<double>(f.steps);
      opt->zero_grad();
      loss.backward();
      if (config.grad_clip > 0)
        torch::nn::utils::clip_grad_norm_(net->parameters(), config.grad_clip);
      opt->step();
    }
    loss_sum += f.loss_sum.item<double>();
    steps += f.steps;
    correct += f.correct;
    done += static_cast<int>(batch.size());
    char note[64];
    std::snprintf(note, sizeof(note), "loss %.3f", steps ? loss_sum / steps : 0.0);
    bar.Advance(batch.size(), note);
  }
  bar.Finish();
  net->eval();
  return Finish(loss_sum, steps, correct, done);
}

CandidatePolicyEpochStats TorchCandidatePolicyTrainer::Evaluate(
    const std::vector<CandidateEpisodeSample>& episodes) const {
  c10::InferenceMode guard;
  auto& net = TorchImpl(*model).net;
  const auto all = NonEmpty(episodes);
  double loss_sum = 0;
  int64_t steps = 0, correct = 0;
  for (size_t k = 0; k < all.size(); k += 32) {
    const std::vector<const CandidateEpisodeSample*> batch(
        all.begin() + static_cast<long>(k),
        all.begin() + static_cast<long>(std::min(all.size(), k + 32)));
    const CandidateSequenceLoss f = CandidateSequenceForward(*net, batch);
    loss_sum += f.loss_sum.item<double>();
    steps += f.steps;
    correct += f.correct;
  }
  return Finish(loss_sum, steps, correct, static_cast<int>(all.size()));
}

void TorchCandidatePolicyTrainer::SaveState(const std::string& path) const {
  nn_internal::SaveOptimizerState(*opt, path);
}

void TorchCandidatePolicyTrainer::LoadState(const std::string& path) {
  nn_internal::LoadOptimizerState(*opt, path);
}

}  // namespace safevln
