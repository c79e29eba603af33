// The waypoint predictor network, checkpoints and TorchScript loading.
#include "waypoint_net.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "checkpoint.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr char kCkptMagic[8] = {'S', 'V', 'W', 'P', 'C', 'K', 'P', 'T'};
constexpr uint32_t kCkptVersion = 1;

int GetInt(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_number_integer()) ThrowInput(file, key, "expected integer");
  return j[key].get<int>();
}

}  // namespace

void WaypointModelConfig::Validate() const {
  if (input_resolution < 16 || input_resolution > 512) {
    throw ConfigError("model.input_resolution", "16..512");
  }
  if (encoder_channels.empty()) throw ConfigError("model.encoder_channels", "non-empty");
  for (int c : encoder_channels) {
    if (c < 1) throw ConfigError("model.encoder_channels", "positive");
  }
  if ((input_resolution >> encoder_channels.size()) < 1) {
    throw ConfigError("model.encoder_channels", "too many stride-2 layers for the resolution");
  }
  if (embedding_dim < 1) throw ConfigError("model.embedding_dim", ">= 1");
  if (num_heads < 1 || d_model % num_heads != 0) {
    throw ConfigError("model.num_heads", "must divide d_model");
  }
  if (num_layers < 1) throw ConfigError("model.num_layers", ">= 1");
  if (ff_dim < 1) throw ConfigError("model.ff_dim", ">= 1");
  if (neighbour_radius < 0 || neighbour_radius > 6) {
    throw ConfigError("model.neighbour_radius", "0..6");
  }
  if (!(dropout >= 0 && dropout < 1)) throw ConfigError("model.dropout", "[0, 1)");
  if (!(logit_scale > 0 && std::isfinite(logit_scale))) {
    throw ConfigError("model.logit_scale", "finite and > 0");
  }
}

nlohmann::json WaypointModelConfig::ToJson() const {
  return {{"input_resolution", input_resolution},
          {"encoder_channels", encoder_channels},
          {"embedding_dim", embedding_dim},
          {"d_model", d_model},
          {"num_layers", num_layers},
          {"num_heads", num_heads},
          {"ff_dim", ff_dim},
          {"neighbour_radius", neighbour_radius},
          {"dropout", dropout},
          {"logit_scale", logit_scale}};
}

WaypointModelConfig WaypointModelConfig::FromJson(const nlohmann::json& j,
                                                  const std::string& file) {
  WaypointModelConfig c;
  c.input_resolution = GetInt(j, "input_resolution", file);
  if (!j.contains("encoder_channels") || !j["encoder_channels"].is_array()) {
    ThrowInput(file, "encoder_channels", "expected an array of integers");
  }
  c.encoder_channels = j["encoder_channels"].get<std::vector<int>>();
  c.embedding_dim = GetInt(j, "embedding_dim", file);
  c.d_model = GetInt(j, "d_model", file);
  c.num_layers = GetInt(j, "num_layers", file);
  c.num_heads = GetInt(j, "num_heads", file);
  c.ff_dim = GetInt(j, "ff_dim", file);
  c.neighbour_radius = GetInt(j, "neighbour_radius", file);
  c.dropout = j.value("dropout", 0.0f);
  if (j.contains("logit_scale")) {
    const double s = j["logit_scale"].is_number() ? j["logit_scale"].get<double>() : -1.0;
    if (!(s > 0 && s <= std::numeric_limits<float>::max())) {
      ThrowInput(file, "logit_scale", "expected a finite number > 0");
    }
    c.logit_scale = static_cast<float>(s);
  }
  try {
    c.Validate();
  } catch (const ConfigError& e) {
    ThrowInput(file, "model", e.what());
  }
  return c;
}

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

torch::Tensor WaypointPredictor::Impl::Forward(const torch::Tensor& depth) const {
  if (script) {
    std::vector<torch::jit::IValue> in{depth};
    return Scaled(script->forward(in).toTensor());
  }
  return Scaled(net->forward(depth));
}

torch::Tensor WaypointPredictor::Impl::Scaled(const torch::Tensor& raw_logits) const {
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

WaypointPredictor::WaypointPredictor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WaypointPredictor::WaypointPredictor(WaypointPredictor&&) noexcept = default;
WaypointPredictor& WaypointPredictor::operator=(WaypointPredictor&&) noexcept = default;
WaypointPredictor::~WaypointPredictor() = default;

WaypointPredictor WaypointPredictor::Create(const WaypointModelConfig& config, uint64_t seed) {
  config.Validate();
  torch::manual_seed(seed);
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->net = WaypointNet(config);
  impl->net->eval();
  return WaypointPredictor(std::move(impl));
}

void WaypointPredictor::Save(const std::string& path, const nlohmann::json& meta) const {
  SAFEVLN_CHECK(!impl_->script);
  nn_internal::SaveCheckpoint(path, kCkptMagic, kCkptVersion, impl_->config.ToJson(), meta,
                              *impl_->net);
}

WaypointPredictor WaypointPredictor::Load(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  auto impl = std::make_unique<Impl>();
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] == 'K') {
    try {
      std::istringstream in(bytes);
      impl->script = torch::jit::load(in);
    } catch (const c10::Error& e) {
      ThrowInput(path, "torchscript", std::string("cannot load: ") + e.what_without_backtrace());
    }
    impl->script->eval();
    if (impl->script->hasattr("input_resolution")) {
      impl->config.input_resolution =
          static_cast<int>(impl->script->attr("input_resolution").toInt());
    }
    return WaypointPredictor(std::move(impl));
  }
  const nn_internal::CheckpointContents ckpt =
      nn_internal::ParseCheckpoint(path, bytes, kCkptMagic, kCkptVersion,
                                   "neither a safevln waypoint checkpoint nor a TorchScript zip");
  impl->config = WaypointModelConfig::FromJson(ckpt.config, path);
  impl->meta = ckpt.meta;
  impl->net = WaypointNet(impl->config);
  nn_internal::LoadWeights(path, ckpt.weights, *impl->net);
  impl->net->eval();
  return WaypointPredictor(std::move(impl));
}

PolarGrid WaypointPredictor::PredictLogits(const std::vector<ImageF>& depth_views) const {
  c10::InferenceMode guard;
  const auto logits = impl_->Forward(DepthViewsToTensor(depth_views, input_resolution()));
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

PolarGrid WaypointPredictor::Predict(const std::vector<ImageF>& depth_views,
                                     std::vector<std::vector<float>>* embeddings) const {
  c10::InferenceMode guard;
  const auto depth = DepthViewsToTensor(depth_views, input_resolution());
  torch::Tensor logits;
  if (impl_->script) {
    logits = impl_->Forward(depth);
    if (embeddings) *embeddings = EncodeDepth(depth_views);
  } else {
    const auto emb = impl_->net->Embed(depth);
    logits = impl_->Scaled(impl_->net->Predict(emb));
    if (embeddings) *embeddings = EmbeddingRows(emb[0]);
  }
  return LogitsToGrid(torch::softmax(logits[0].flatten(), 0));
}

std::vector<PolarGrid> WaypointPredictor::PredictLogitsBatch(
    const std::vector<std::vector<ImageF>>& panoramas) const {
  c10::InferenceMode guard;
  std::vector<torch::Tensor> parts;
  for (const auto& p : panoramas) parts.push_back(DepthViewsToTensor(p, input_resolution()));
  std::vector<PolarGrid> out;
  if (parts.empty()) return out;
  const auto logits = impl_->Forward(torch::cat(parts, 0));
  for (int64_t i = 0; i < logits.size(0); ++i) out.push_back(LogitsToGrid(logits[i]));
  return out;
}

std::vector<std::vector<float>> WaypointPredictor::EncodeDepth(
    const std::vector<ImageF>& depth_views) const {
  c10::InferenceMode guard;
  const auto depth = DepthViewsToTensor(depth_views, input_resolution());
  torch::Tensor emb;
  if (impl_->script) {
    if (!impl_->script->find_method("encode")) return {};
    std::vector<torch::jit::IValue> in{depth};
    emb = impl_->script->get_method("encode")(in).toTensor();
  } else {
    emb = impl_->net->Embed(depth);
  }
  return EmbeddingRows(emb[0]);
}

int WaypointPredictor::input_resolution() const { return impl_->config.input_resolution; }
int WaypointPredictor::embedding_dim() const {
  return impl_->script ? 0 : impl_->config.embedding_dim;
}
bool WaypointPredictor::is_torchscript() const { return impl_->script.has_value(); }
const WaypointModelConfig& WaypointPredictor::config() const { return impl_->config; }
const nlohmann::json& WaypointPredictor::meta() const { return impl_->meta; }

void WaypointPredictor::set_logit_scale(float scale) {
  if (!(scale > 0 && std::isfinite(scale))) {
    throw ConfigError("model.logit_scale", "finite and > 0");
  }
  impl_->config.logit_scale = scale;
}

void SetTorchThreads(int threads) { torch::set_num_threads(std::max(1, threads)); }

std::string DefaultWaypointModelPath() {
  const std::string rel = "waypoint/waypoint.ckpt";
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SAFEVLN_MODELS"); env && *env) {
    candidates.push_back(std::string(env) + "/" + rel);
  }
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    std::string exe(buf, static_cast<size_t>(n));
    const std::string dir = exe.substr(0, exe.find_last_of('/'));
    candidates.push_back(dir + "/../../models/" + rel);
    candidates.push_back(dir + "/../models/" + rel);
  }
  candidates.push_back("models/" + rel);
  for (const auto& c : candidates) {
    if (FileExists(c)) return c;
  }
  return candidates.front();
}

}  // namespace safevln
