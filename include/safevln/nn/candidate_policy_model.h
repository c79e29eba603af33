// The candidate policies (the CWP- and GridMM-style agents) behind a torch-free interface.
//
// architecture "cwp": the CWP-style recurrent cross-modal policy (references.md
// section 10, our CPU-sized version): an instruction encoder run once per episode (token +
// position embeddings, a small transformer) whose pooled output is the initial state h_0; per
// decision step a state token LayerNorm(tanh(Linear([h_t; heading]))), one token for STOP and
// one per candidate (projected view feature + projected geometry), cross-modal layers (attend
// to the words, then among the state and candidate tokens, then feed-forward), logits = the
// state's scaled dot-product attention scores over [STOP; candidates] averaged over heads, and
// h_{t+1} = tanh(Linear(state output)). No graph, no backtracking.
//
// architecture "gridmm" (references.md section 11, our CPU-sized version): the image patches of
// every step so far (the most recent max_patches) binned into a grid_size^2 egocentric grid
// rotated to the heading, whose half width is 2/3 of the largest extent of the stored points;
// a patch's weight is its largest scaled dot product with the words, a cell's feature the
// softmax-weighted sum of its projected patches plus its projected centre (sin, cos of its
// heading, distance / 25 m); empty cells are dropped. A global branch runs over [cells; STOP;
// candidates; earlier steps (mean view feature, pose relative to now, step)], a local one over
// [STOP; candidates], each a cross-modal layer; logits = g global + (1 - g) local with
// g = sigmoid(Linear([global STOP; local STOP])).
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
  // cwp: the recurrent policy above; gridmm: the grid-memory policy (gridmm_net.cc).
  std::string architecture = "cwp";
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
  // gridmm only: patch feature size, grid cells per side, patches kept (the most recent),
  // global-branch layers.
  int patch_dim = 64;
  int grid_size = 14;
  int max_patches = 480;
  int grid_layers = 1;
  void Validate() const;  // throws ConfigError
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
