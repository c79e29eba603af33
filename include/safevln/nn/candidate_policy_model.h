// The CWP-style recurrent cross-modal policy behind a torch-free interface (references.md
// section 10, our CPU-sized version): an instruction encoder run once per episode (token +
// position embeddings, a small transformer) whose pooled output is the initial state h_0; per
// decision step a state token LayerNorm(tanh(Linear([h_t; heading]))), one token for STOP and
// one per candidate (projected view feature + projected geometry), cross-modal layers (attend
// to the words, then among the state and candidate tokens, then feed-forward), logits = the
// state's scaled dot-product attention scores over [STOP; candidates] averaged over heads, and
// h_{t+1} = tanh(Linear(state output)). No graph, no backtracking.
//
// Checkpoints: magic "SVCPCKPT" + version + JSON header {config, meta} + LibTorch archive.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/nn/candidate_policy_sample.h"

namespace safevln {

struct CandidatePolicyConfig {
  int vocab_size = 100;  // the episode file's instruction_vocab
  int max_tokens = 200;  // longer instructions are truncated
  int feature_dim = 64;  // candidate view feature size (depth + RGB view features)
  int d_model = 128;
  int num_heads = 4;
  int text_layers = 2;
  int cross_layers = 2;
  int ff_dim = 256;
  float dropout = 0.0f;
  float feature_dropout = 0.0f;  // on the candidate features while training
  void Validate() const;         // throws ConfigError
  nlohmann::json ToJson() const;
  static CandidatePolicyConfig FromJson(const nlohmann::json& j, const std::string& file);
};

// The recurrent state of one episode (opaque; holds tensors): the encoded instruction and h_t.
class CandidatePolicyState {
 public:
  struct Impl;
  explicit CandidatePolicyState(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

class CandidatePolicyModel {
 public:
  static CandidatePolicyModel Create(const CandidatePolicyConfig& config, uint64_t seed = 1);
  static CandidatePolicyModel Load(const std::string& path);  // throws InputError
  CandidatePolicyModel(CandidatePolicyModel&&) noexcept;
  CandidatePolicyModel& operator=(CandidatePolicyModel&&) noexcept;
  ~CandidatePolicyModel();

  void Save(const std::string& path, const nlohmann::json& meta = {}) const;

  // Inference (no gradients). Tokens may carry right padding; ids >= vocab_size map to UNK.
  CandidatePolicyState Begin(const std::vector<int>& tokens) const;
  // Logits over [STOP; candidates] for one step; advances the state to h_{t+1}.
  std::vector<float> Step(const CandidateStepSample& step, CandidatePolicyState* state) const;
  // The logits of every step of an episode, run as one sequence (what training sees).
  std::vector<std::vector<float>> ScoreEpisode(const CandidateEpisodeSample& episode) const;

  const CandidatePolicyConfig& config() const;
  const nlohmann::json& meta() const;
  int64_t NumParameters() const;

  struct Impl;  // torch internals (src/nn)
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit CandidatePolicyModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct CandidatePolicyOptimConfig {
  int batch_episodes = 16;
  float lr = 5e-4f;
  float weight_decay = 1e-4f;
  float grad_clip = 2.0f;  // global norm; <= 0 disables
  void Validate() const;   // throws ConfigError
};

struct CandidatePolicyEpochStats {
  double loss = 0;      // mean cross-entropy per labelled step
  double accuracy = 0;  // argmax == label
  int steps = 0;
  int episodes = 0;
};

class CandidatePolicyTrainer {
 public:
  // Trains `model` in place (the model must outlive the trainer).
  CandidatePolicyTrainer(CandidatePolicyModel* model, const CandidatePolicyOptimConfig& config);
  ~CandidatePolicyTrainer();
  // One pass over the episodes (cross-entropy on every labelled step, through the recurrence)
  // in an order drawn from `seed`.
  CandidatePolicyEpochStats TrainEpoch(const std::vector<CandidateEpisodeSample>& episodes,
                                       uint64_t seed, bool progress = false);
  CandidatePolicyEpochStats Evaluate(const std::vector<CandidateEpisodeSample>& episodes) const;
  void SaveState(const std::string& path) const;  // optimiser state, atomically
  void LoadState(const std::string& path);        // throws InputError

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace safevln
