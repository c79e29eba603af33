// The waypoint predictor network, checkpoints and TorchScript loading (the torch half of
// WaypointPredictor, waypoint_model.cc).
#include "waypoint_net.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "checkpoint.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "torch_backend_impl.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr char kCkptMagic[8] = {'S', 'V', 'W', 'P', 'C', 'K', 'P', 'T'};
constexpr uint32_t kCkptVersion = 1;

}  // namespace

DepthEncoderImpl::DepthEncoderImpl(const WaypointModelConfig& c) {
  convs = register_module("convs", nn::Sequential());
  int in = 1, size = c.input_resolution;
  for (size_t i = 0; i < c.encoder_channels.size(); ++i) {
    const int k = i == 0 ? 5 : 3;
    convs->push_back(
        nn::Conv2d(nn::Conv2dOptions(in, c.encoder_channels[i], k).stride(2).padding(k / 2)));
    convs->push_back(nn::ReLU());
    in = c.encoder_channels[i];
    size = (size + 1) / 2;
  }
  fc = register_module("fc", nn::Linear(in * size * size, c.embedding_dim));
}

torch::Tensor DepthEncoderImpl::forward(torch::Tensor x) {
  x = convs->forward(x);
  return torch::relu(fc->forward(x.flatten(1)));
}

WaypointNetImpl::WaypointNetImpl(const WaypointModelConfig& c) : config(c) {
  constexpr int kViews = WaypointPredictor::kNumViews;
  encoder = register_module("encoder", DepthEncoder(c));
  pretrain_head = register_module("pretrain_head",
                                  nn::Linear(c.embedding_dim, WaypointPredictor::kPretrainBins));
  input_proj = register_module("input_proj", nn::Linear(c.embedding_dim + 2, c.d_model));
  nn::TransformerEncoderLayerOptions layer(c.d_model, c.num_heads);
  layer.dim_feedforward(c.ff_dim).dropout(c.dropout);
  transformer = register_module(
      "transformer", nn::TransformerEncoder(nn::TransformerEncoderOptions(layer, c.num_layers)));
  const int per_view = PolarGrid::kSize / kViews;  // 10 headings x 12 ranges
  head = register_module("head", nn::Linear(c.d_model, per_view));
  auto mask = torch::full({kViews, kViews}, -std::numeric_limits<float>::infinity());
  auto orient = torch::zeros({kViews, 2});
  for (int i = 0; i < kViews; ++i) {
    for (int j = 0; j < kViews; ++j) {
      const int d = std::min(std::abs(i - j), kViews - std::abs(i - j));
      if (d <= c.neighbour_radius) mask[i][j] = 0.0f;
    }
    // View i looks i * 30 deg clockwise: CCW yaw -i * 30 deg.
    const double yaw = -2.0 * M_PI * i / kViews;
    orient[i][0] = static_cast<float>(std::cos(yaw));
    orient[i][1] = static_cast<float>(std::sin(yaw));
  }
  attn_mask = register_buffer("attn_mask", mask);
  orientation = register_buffer("orientation", orient);
}

torch::Tensor WaypointNetImpl::Embed(const torch::Tensor& depth) {
  const int64_t b = depth.size(0), v = depth.size(1);
  const auto r = depth.size(3);
  return encoder->forward(depth.reshape({b * v, 1, r, r})).reshape({b, v, -1});
}

torch::Tensor WaypointNetImpl::Predict(const torch::Tensor& embeddings) {
  const int64_t b = embeddings.size(0), v = embeddings.size(1);
  auto tokens = torch::cat({embeddings, orientation.unsqueeze(0).expand({b, v, 2})}, 2);
  auto x = input_proj->forward(tokens).transpose(0, 1);    // [V, B, D]
  x = transformer->forward(x, attn_mask).transpose(0, 1);  // [B, V, D]
  auto raw = head->forward(x).reshape({b, PolarGrid::kNumHeadings, PolarGrid::kNumRanges});
  // Raw row 10i + j is view i's local row j, centred (30 i + 3 (j - 5)) deg clockwise, i.e.
  // PolarGrid row 10i + j - 5: out[a] = raw[a + 5].
  return torch::roll(raw, {-5}, {1});
}

torch::Tensor TorchWaypointPredictor::Forward(const torch::Tensor& depth) const {
  if (script) {
    std::vector<torch::jit::IValue> in{depth};
    return Scaled(script->forward(in).toTensor());
  }
  return Scaled(net->forward(depth));
}

torch::Tensor TorchWaypointPredictor::Scaled(const torch::Tensor& raw_logits) const {
  return raw_logits * config.logit_scale;
}

torch::Tensor DepthViewsToTensor(const std::vector<ImageF>& views, int resolution) {
  SAFEVLN_CHECK(views.size() == static_cast<size_t>(WaypointPredictor::kNumViews));
  auto t = torch::empty({1, WaypointPredictor::kNumViews, 1, resolution, resolution});
  float* out = t.data_ptr<float>();
  for (const ImageF& img : views) {
    SAFEVLN_CHECK(img.channels == 1 && img.width > 0 && img.height > 0);
    if (img.width == resolution && img.height == resolution) {
      std::memcpy(out, img.data.data(), sizeof(float) * img.data.size());
      out += img.data.size();
      continue;
    }
    for (int y = 0; y < resolution; ++y) {
      const int sy = std::min(img.height - 1, (2 * y + 1) * img.height / (2 * resolution));
      for (int x = 0; x < resolution; ++x) {
        const int sx = std::min(img.width - 1, (2 * x + 1) * img.width / (2 * resolution));
        *out++ = img.at(sx, sy);
      }
    }
  }
  return t;
}

PolarGrid LogitsToGrid(const torch::Tensor& logits) {
  PolarGrid g;
  const auto c = logits.contiguous().to(torch::kFloat32);
  SAFEVLN_CHECK(c.numel() == PolarGrid::kSize);
  std::memcpy(g.data.data(), c.data_ptr<float>(), sizeof(float) * PolarGrid::kSize);
  return g;
}

std::unique_ptr<WaypointPredictor::Impl> TorchBackendImpl::CreateWaypointPredictor(
    const WaypointModelConfig& config, uint64_t seed) const {
  torch::manual_seed(seed);
  auto impl = std::make_unique<TorchWaypointPredictor>();
  impl->config = config;
  impl->net = WaypointNet(config);
  impl->net->eval();
  return impl;
}

void TorchWaypointPredictor::Save(const std::string& path, const nlohmann::json& meta) const {
  SAFEVLN_CHECK(!script);
  nn_internal::SaveCheckpoint(path, kCkptMagic, kCkptVersion, config.ToJson(), meta, *net);
}

std::unique_ptr<WaypointPredictor::Impl> TorchBackendImpl::LoadWaypointPredictor(
    const std::string& path) const {
  const std::string bytes = ReadFileBytes(path);
  auto impl = std::make_unique<TorchWaypointPredictor>();
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] == 'K') {
    impl->script = nn_internal::LoadScriptModule(path, bytes);
    impl->script->eval();
    if (impl->script->hasattr("input_resolution")) {
      impl->config.input_resolution =
          static_cast<int>(impl->script->attr("input_resolution").toInt());
    }
    return impl;
  }
  const nn_internal::CheckpointContents ckpt =
      nn_internal::ParseCheckpoint(path, bytes, kCkptMagic, kCkptVersion,
                                   "neither a safevln waypoint checkpoint nor a TorchScript zip");
  impl->config = WaypointModelConfig::FromJson(ckpt.config, path);
  impl->meta = ckpt.meta;
  impl->net = WaypointNet(impl->config);
  nn_internal::LoadWeights(path, ckpt.weights, *impl->net);
  impl->net->eval();
  return impl;
}

PolarGrid TorchWaypointPredictor::PredictLogits(const std::vector<ImageF>& depth_views) const {
  c10::InferenceMode guard;
  const auto logits = Forward(DepthViewsToTensor(depth_views, config.input_resolution));
  return LogitsToGrid(logits[0]);
}

namespace {
std::vector<std::vector<float>> EmbeddingRows(torch::Tensor emb) {
  emb = emb.contiguous().to(torch::kFloat32);
  std::vector<std::vector<float>> out(static_cast<size_t>(emb.size(0)));
  for (int64_t v = 0; v < emb.size(0); ++v) {
    const float* p = emb[v].data_ptr<float>();
    out[static_cast<size_t>(v)].assign(p, p + emb.size(1));
  }
  return out;
}
}  // namespace

PolarGrid TorchWaypointPredictor::Predict(const std::vector<ImageF>& depth_views,
                                          std::vector<std::vector<float>>* embeddings) const {
  c10::InferenceMode guard;
  const auto depth = DepthViewsToTensor(depth_views, config.input_resolution);
  torch::Tensor logits;
  if (script) {
    logits = Forward(depth);
    if (embeddings) *embeddings = EncodeDepth(depth_views);
  } else {
    const auto emb = net->Embed(depth);
    logits = Scaled(net->Predict(emb));
    if (embeddings) *embeddings = EmbeddingRows(emb[0]);
  }
  return LogitsToGrid(torch::softmax(logits[0].flatten(), 0));
}

std::vector<PolarGrid> TorchWaypointPredictor::PredictLogitsBatch(
    const std::vector<std::vector<ImageF>>& panoramas) const {
  c10::InferenceMode guard;
  std::vector<torch::Tensor> parts;
  for (const auto& p : panoramas) parts.push_back(DepthViewsToTensor(p, config.input_resolution));
  std::vector<PolarGrid> out;
  if (parts.empty()) return out;
  const auto logits = Forward(torch::cat(parts, 0));
  for (int64_t i = 0; i < logits.size(0); ++i) out.push_back(LogitsToGrid(logits[i]));
  return out;
}

std::vector<std::vector<float>> TorchWaypointPredictor::EncodeDepth(
    const std::vector<ImageF>& depth_views) const {
  c10::InferenceMode guard;
  const auto depth = DepthViewsToTensor(depth_views, config.input_resolution);
  torch::Tensor emb;
  if (script) {
    if (!script->find_method("encode")) return {};
    std::vector<torch::jit::IValue> in{depth};
    emb = script->get_method("encode")(in).toTensor();
  } else {
    emb = net->Embed(depth);
  }
  return EmbeddingRows(emb[0]);
}

void TorchBackendImpl::SetThreads(int threads) const {
  torch::set_num_threads(std::max(1, threads));
}

}  // namespace safevln
