// Torch internals of the CWP-style candidate policy, shared by the model and the trainer
// (src/nn only).
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

#include "planner_net.h"
#include "safevln/nn/candidate_policy_model.h"
#include "torch_backend.h"

namespace safevln {

// Step t of a batch of episodes, padded to the most candidates.
struct CandidateStepBatch {
  torch::Tensor features;    // float [B, K, F]
  torch::Tensor geometry;    // float [B, K, kCandidateGeometry]
  torch::Tensor cand_valid;  // bool [B, K]
  torch::Tensor heading;     // float [B, 2]
  torch::Tensor label;       // long [B]; -1 = unlabelled or the episode has ended
  torch::Tensor active;      // bool [B]: the episode has a step t
};
// Step `t` of each episode (ended episodes give inactive rows).
CandidateStepBatch MakeCandidateStepBatch(const std::vector<const CandidateEpisodeSample*>& eps,
                                          size_t t, const CandidatePolicyConfig& c);

// What every candidate policy network does: encode the instruction once, then score step t of
// a batch of episodes from what the episodes hold up to t.
struct CandidateNetImpl : torch::nn::Module {
  explicit CandidateNetImpl(const CandidatePolicyConfig& c) : config(c) {}
  // tokens [B, L], valid [B, L] -> text [B, L, D] and the initial state [B, D].
  virtual std::pair<torch::Tensor, torch::Tensor> Begin(const torch::Tensor& tokens,
                                                        const torch::Tensor& valid) = 0;
  // Logits [B, 1 + K] over [STOP; candidates] of step t (kMaskedLogit on padding) and the next
  // state [B, D]. Episodes without a step t give inactive rows.
  virtual std::pair<torch::Tensor, torch::Tensor> Step(
      const torch::Tensor& h, const std::vector<const CandidateEpisodeSample*>& eps, size_t t,
      const torch::Tensor& text, const torch::Tensor& text_valid) = 0;
  CandidatePolicyConfig config;
};

// The network of config.architecture, freshly initialised from torch's current seed.
std::shared_ptr<CandidateNetImpl> MakeCandidateNet(const CandidatePolicyConfig& c);
std::shared_ptr<CandidateNetImpl> MakeGridmmNet(const CandidatePolicyConfig& c);  // gridmm_net.cc

struct CwpNetImpl : CandidateNetImpl {
  explicit CwpNetImpl(const CandidatePolicyConfig& c);
  std::pair<torch::Tensor, torch::Tensor> Begin(const torch::Tensor& tokens,
                                                const torch::Tensor& valid) override;
  std::pair<torch::Tensor, torch::Tensor> Step(
      const torch::Tensor& h, const std::vector<const CandidateEpisodeSample*>& eps, size_t t,
      const torch::Tensor& text, const torch::Tensor& text_valid) override;
  // The step from its batch.
  std::pair<torch::Tensor, torch::Tensor> StepBatch(const torch::Tensor& h,
                                                    const CandidateStepBatch& b,
                                                    const torch::Tensor& text,
                                                    const torch::Tensor& text_valid);

  torch::nn::Embedding tok_emb{nullptr}, tok_pos{nullptr};
  torch::nn::LayerNorm text_ln{nullptr};
  torch::nn::TransformerEncoder text{nullptr};
  torch::nn::Linear pool{nullptr}, state_in{nullptr}, state_out{nullptr};
  torch::nn::LayerNorm state_ln{nullptr}, cand_ln{nullptr}, token_ln{nullptr};
  torch::nn::Linear feat_proj{nullptr}, geom_proj{nullptr};
  torch::Tensor stop_token;                // [D]
  torch::nn::Embedding type_emb{nullptr};  // 0 state, 1 STOP, 2 candidate
  torch::nn::ModuleList layers{nullptr};   // GraphLayer without a distance bias
  torch::nn::Linear score_q{nullptr}, score_k{nullptr};
};

struct TorchCandidatePolicy final : CandidatePolicyModel::Impl {
  std::shared_ptr<CandidateNetImpl> net;
  void Save(const std::string& path, const nlohmann::json& meta) const override;
  CandidatePolicyState Begin(const std::vector<int>& tokens) const override;
  std::vector<float> Step(const CandidateStepSample& step,
                          CandidatePolicyState* state) const override;
  std::vector<std::vector<float>> ScoreEpisode(
      const CandidateEpisodeSample& episode) const override;
  int64_t NumParameters() const override;
};

inline TorchCandidatePolicy& TorchImpl(CandidatePolicyModel& model) {
  return static_cast<TorchCandidatePolicy&>(model.impl());
}

struct CandidatePolicyState::Impl {
  torch::Tensor text;              // [1, L, D]
  torch::Tensor valid;             // [1, L]
  torch::Tensor h;                 // [1, D]
  CandidateEpisodeSample history;  // the steps so far (the grid memory reads them)
};

// Per-episode sum of the cross-entropy over labelled active steps, the number of such steps
// and of correct argmaxes, run through the recurrence (training and evaluation).
struct CandidateSequenceLoss {
  torch::Tensor loss_sum;  // scalar
  int64_t steps = 0;
  int64_t correct = 0;
};
CandidateSequenceLoss CandidateSequenceForward(
    CandidateNetImpl& net, const std::vector<const CandidateEpisodeSample*>& eps);

}  // namespace safevln
