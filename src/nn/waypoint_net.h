// Torch internals of the waypoint predictor, shared by the model and the trainer (src/nn only).
#pragma once

#include <torch/script.h>
#include <torch/torch.h>

#include <optional>

#include "safevln/nn/waypoint_model.h"
#include "torch_backend.h"

namespace safevln {

struct DepthEncoderImpl : torch::nn::Module {
  explicit DepthEncoderImpl(const WaypointModelConfig& c);
  // [N, 1, R, R] -> [N, embedding_dim]
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Sequential convs{nullptr};
  torch::nn::Linear fc{nullptr};
};
TORCH_MODULE(DepthEncoder);

struct WaypointNetImpl : torch::nn::Module {
  explicit WaypointNetImpl(const WaypointModelConfig& c);
  // [B, 12, 1, R, R] -> [B, 12, E]
  torch::Tensor Embed(const torch::Tensor& depth);
  // [B, 12, E] -> logits [B, 120, 12] in PolarGrid order.
  torch::Tensor Predict(const torch::Tensor& embeddings);
  torch::Tensor forward(const torch::Tensor& depth) { return Predict(Embed(depth)); }
  // Range profile of each view for encoder pretraining: [N, E] -> [N, 10].
  torch::Tensor Pretrain(const torch::Tensor& embeddings) { return pretrain_head(embeddings); }

  WaypointModelConfig config;
  DepthEncoder encoder{nullptr};
  torch::nn::Linear pretrain_head{nullptr};
  torch::nn::Linear input_proj{nullptr};
  torch::nn::TransformerEncoder transformer{nullptr};
  torch::nn::Linear head{nullptr};
  torch::Tensor attn_mask;    // [12, 12], 0 = attend, -inf = masked
  torch::Tensor orientation;  // [12, 2] cos/sin of each view's heading
};
TORCH_MODULE(WaypointNet);

struct TorchWaypointPredictor final : WaypointPredictor::Impl {
  mutable WaypointNet net{nullptr};                         // our network, or
  mutable std::optional<torch::jit::Module> script;         // a TorchScript module
  torch::Tensor Forward(const torch::Tensor& depth) const;  // logits, times config.logit_scale
  torch::Tensor Scaled(const torch::Tensor& raw_logits) const;

  bool is_torchscript() const override { return script.has_value(); }
  void Save(const std::string& path, const nlohmann::json& meta) const override;
  PolarGrid Predict(const std::vector<ImageF>& depth_views,
                    std::vector<std::vector<float>>* embeddings) const override;
  PolarGrid PredictLogits(const std::vector<ImageF>& depth_views) const override;
  std::vector<PolarGrid> PredictLogitsBatch(
      const std::vector<std::vector<ImageF>>& panoramas) const override;
  std::vector<std::vector<float>> EncodeDepth(
      const std::vector<ImageF>& depth_views) const override;
};

// The torch half of a predictor (every WaypointPredictor is one).
inline TorchWaypointPredictor& TorchImpl(WaypointPredictor& model) {
  return static_cast<TorchWaypointPredictor&>(model.impl());
}
inline const TorchWaypointPredictor& TorchImpl(const WaypointPredictor& model) {
  return static_cast<const TorchWaypointPredictor&>(model.impl());
}

// Depth views -> [1, 12, 1, R, R] (nearest-sampled to R).
torch::Tensor DepthViewsToTensor(const std::vector<ImageF>& views, int resolution);
PolarGrid LogitsToGrid(const torch::Tensor& logits_120x12);

}  // namespace safevln
