// Torch internals of the planner, shared by the model and the trainer (src/nn only).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "safevln/nn/planner_model.h"
#include "safevln/nn/planner_train.h"
#include "torch_backend.h"

namespace safevln {

// Multi-head attention, batch first, with an optional additive bias [B, H, Nq, Nk] and a key
// validity mask [B, Nk] (true = attend).
struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int d_model, int heads);
  torch::Tensor forward(const torch::Tensor& q, const torch::Tensor& kv,
                        const torch::Tensor& key_valid, const torch::Tensor& bias = {});
  int heads;
  torch::nn::Linear wq{nullptr}, wk{nullptr}, wv{nullptr}, wo{nullptr};
};
TORCH_MODULE(Attention);

// The instruction encoder shared by the planner and the candidate policy: token + position
// embeddings, LayerNorm, a transformer encoder; padding keys are masked. [B, L] -> [B, L, D].
torch::nn::TransformerEncoder MakeTextTransformer(int d_model, int heads, int ff_dim, float dropout,
                                                  int layers);
torch::Tensor EncodeTokens(torch::nn::Embedding& tok_emb, torch::nn::Embedding& tok_pos,
                           torch::nn::LayerNorm& ln, torch::nn::TransformerEncoder& encoder,
                           const torch::Tensor& tokens, const torch::Tensor& valid);
// Padded token ids [B, L] (ids outside [0, vocab) become UNK 1; an empty instruction is one
// UNK) and their validity [B, L], from instructions trimmed to max_tokens.
std::pair<torch::Tensor, torch::Tensor> TokenBatch(const std::vector<std::vector<int>>& tokens,
                                                   int vocab_size, int max_tokens);

// Cross-attention to the text, distance-biased self-attention, feed-forward (post-norm).
struct GraphLayerImpl : torch::nn::Module {
  explicit GraphLayerImpl(const PlannerModelConfig& c);
  torch::Tensor forward(torch::Tensor x, const torch::Tensor& node_valid, const torch::Tensor& text,
                        const torch::Tensor& text_valid, const torch::Tensor& dist);
  Attention cross{nullptr}, self{nullptr};
  torch::nn::Linear dist_bias{nullptr};  // 1 -> heads: bias = w_h * d / 10 + b_h
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
  torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr}, ln3{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(GraphLayer);

// A padded batch of samples.
struct PlannerBatch {
  torch::Tensor tokens;        // long [B, L]
  torch::Tensor text_valid;    // bool [B, L]
  torch::Tensor emb;           // float [B, N, E]
  torch::Tensor pos;           // float [B, N, 7]
  torch::Tensor step;          // long [B, N]
  torch::Tensor type;          // long [B, N]: 0 STOP, 1 visited, 2 ghost
  torch::Tensor node_valid;    // bool [B, N]
  torch::Tensor selectable;    // bool [B, N]
  torch::Tensor dist;          // float [B, N, N]
  torch::Tensor best, second;  // long [B] (-1 = none)
};
PlannerBatch MakePlannerBatch(const std::vector<const PlannerSample*>& samples,
                              const PlannerModelConfig& c, bool with_tokens = true);

struct PlannerNetImpl : torch::nn::Module {
  explicit PlannerNetImpl(const PlannerModelConfig& c);
  // tokens [B, L], valid [B, L] -> [B, L, D]
  torch::Tensor EncodeText(const torch::Tensor& tokens, const torch::Tensor& valid);
  // Masked logits [B, N] (kMaskedLogit on non-selectable and padded nodes).
  torch::Tensor ScoreNodes(const PlannerBatch& b, const torch::Tensor& text,
                           const torch::Tensor& text_valid);
  torch::Tensor forward(const PlannerBatch& b) {
    return ScoreNodes(b, EncodeText(b.tokens, b.text_valid), b.text_valid);
  }

  PlannerModelConfig config;
  torch::nn::Embedding tok_emb{nullptr}, tok_pos{nullptr};
  torch::nn::LayerNorm text_ln{nullptr};
  torch::nn::TransformerEncoder text{nullptr};
  torch::nn::Linear emb_proj{nullptr}, pos_proj{nullptr};
  torch::nn::LayerNorm emb_ln{nullptr}, node_ln{nullptr};
  torch::nn::Embedding step_emb{nullptr}, type_emb{nullptr};
  torch::nn::ModuleList layers{nullptr};
  torch::nn::Linear head1{nullptr}, head2{nullptr};
};
TORCH_MODULE(PlannerNet);

struct TorchPlannerModel final : PlannerModel::Impl {
  mutable PlannerNet net{nullptr};

  void Save(const std::string& path, const nlohmann::json& meta) const override;
  EncodedInstruction EncodeInstruction(const std::vector<int>& tokens) const override;
  std::vector<float> Score(const PlannerSample& sample,
                           const EncodedInstruction& text) const override;
  std::vector<std::vector<float>> ScoreBatch(
      const std::vector<const PlannerSample*>& samples) const override;
  int64_t NumParameters() const override;
};

// The torch half of a planner (every PlannerModel is one).
inline TorchPlannerModel& TorchImpl(PlannerModel& model) {
  return static_cast<TorchPlannerModel&>(model.impl());
}

struct EncodedInstruction::Impl {
  torch::Tensor text;   // [1, L, D]
  torch::Tensor valid;  // [1, L]
};

// Safe-VLN loss per sample [B] from masked logits.
torch::Tensor PlannerLossTensor(const torch::Tensor& logits, const PlannerBatch& b,
                                const PlannerLossConfig& c);

}  // namespace safevln
