// The learned high-level planner of the ETPNav-style agent behind a torch-free interface
// (references.md section 8): a text encoder (token + position embeddings, a small transformer
// over the instruction) and a cross-modal graph transformer. Node tokens = projected image
// embedding (depth + RGB view features) + step embedding + node-type embedding + projected
// position features; each graph layer cross-attends to the text tokens, then self-attends over
// the nodes with a learned per-head bias on the pairwise path distances, then a feed-forward
// block. A head gives one logit per node; nodes that are not selectable (visited, blocked)
// get kMaskedLogit so they never win.
//
// Checkpoints: magic "SVPLCKPT" + version + JSON header {config, meta} + LibTorch archive,
// written atomically.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/nn/planner_sample.h"

namespace safevln {

struct PlannerModelConfig {
  int vocab_size = 100;    // from the episode file's instruction_vocab (2504 for real R2R-CE)
  int max_tokens = 200;    // longer instructions are truncated (VLN-CE pads to 200)
  int embedding_dim = 64;  // size of the node embeddings (depth + RGB view features)
  // The network reads embedding[feature_offset, feature_offset + feature_count) (count 0 = to
  // the end), e.g. only the RGB label probabilities, which transfer to unseen houses better
  // than raw CNN embeddings.
  int feature_offset = 0;
  int feature_count = 0;
  float input_dropout = 0.0f;  // dropout on the node features while training
  int d_model = 128;
  int num_heads = 4;
  int text_layers = 2;
  int graph_layers = 2;
  int ff_dim = 256;
  int max_step_id = 32;   // step embeddings; larger ids share the last one
  float dropout = 0.0f;   // costs ~30 % of a CPU training step (toolchain.md)
  void Validate() const;  // throws ConfigError
  int input_dim() const {
    return feature_count > 0 ? feature_count : embedding_dim - feature_offset;
  }
  nlohmann::json ToJson() const;
  // Throws InputError(file, field) on a missing or mistyped field.
  static PlannerModelConfig FromJson(const nlohmann::json& j, const std::string& file);
};

constexpr float kMaskedLogit = -1e9f;

// The instruction encoded once per episode (opaque; holds tensors).
class EncodedInstruction {
 public:
  struct Impl;
  explicit EncodedInstruction(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

class PlannerModel {
 public:
  // A freshly initialised network (torch::manual_seed(seed)).
  static PlannerModel Create(const PlannerModelConfig& config, uint64_t seed = 1);
  // Throws InputError naming the file and the problem.
  static PlannerModel Load(const std::string& path);

  PlannerModel(PlannerModel&&) noexcept;
  PlannerModel& operator=(PlannerModel&&) noexcept;
  ~PlannerModel();

  void Save(const std::string& path, const nlohmann::json& meta = {}) const;

  // Inference (no gradients). Tokens may carry right padding; ids >= vocab_size map to UNK (1).
  EncodedInstruction EncodeInstruction(const std::vector<int>& tokens) const;
  // One logit per node of `sample` (its `tokens` are ignored in favour of `text`).
  std::vector<float> Score(const PlannerSample& sample, const EncodedInstruction& text) const;
  // Encodes sample.tokens itself.
  std::vector<float> Score(const PlannerSample& sample) const;
  // Batched, one logit vector per sample (variable node counts).
  std::vector<std::vector<float>> ScoreBatch(
      const std::vector<const PlannerSample*>& samples) const;

  const PlannerModelConfig& config() const;
  const nlohmann::json& meta() const;
  int64_t NumParameters() const;

  struct Impl;  // torch internals (src/nn), used by the trainer
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit PlannerModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace safevln
