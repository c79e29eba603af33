// The RGB view encoder: network, checkpoints, TorchScript loading and label pretraining (the
// torch half of RgbEncoder, rgb_model.cc).
#include "safevln/nn/rgb_encoder.h"

#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <sstream>

#include "checkpoint.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "torch_backend_impl.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr char kCkptMagic[8] = {'S', 'V', 'R', 'G', 'B', 'C', 'K', 'P'};
constexpr uint32_t kCkptVersion = 1;

struct RgbNetImpl : nn::Module {
  explicit RgbNetImpl(const RgbEncoderConfig& c) : config(c) {
    convs = register_module("convs", nn::Sequential());
    int in = 3, size = c.input_resolution;
    for (int ch : c.channels) {
      convs->push_back(nn::Conv2d(nn::Conv2dOptions(in, ch, 3).stride(2).padding(1)));
      convs->push_back(nn::BatchNorm2d(ch));
      convs->push_back(nn::ReLU());
      in = ch;
      size = (size + 1) / 2;
    }
    fc = register_module("fc", nn::Linear(in * size * size, c.embedding_dim));
    objects = register_module(
        "objects", nn::Linear(c.embedding_dim, std::max<int>(1, c.object_classes.size())));
    rooms = register_module("rooms",
                            nn::Linear(c.embedding_dim, std::max<int>(1, c.room_types.size())));
    if (c.view_room_head) {
      view_rooms = register_module(
          "view_rooms", nn::Linear(c.embedding_dim, std::max<int>(1, c.room_types.size())));
    }
  }
  torch::Tensor Embed(const torch::Tensor& x) {
    return torch::relu(fc->forward(convs->forward(x).flatten(1)));
  }
  // Feature = [embedding, sigmoid(objects), softmax(rooms), softmax(view rooms)].
  torch::Tensor Features(const torch::Tensor& x) {
    const auto e = Embed(x);
    std::vector<torch::Tensor> parts{e};
    if (!config.object_classes.empty()) parts.push_back(torch::sigmoid(objects->forward(e)));
    if (!config.room_types.empty()) parts.push_back(torch::softmax(rooms->forward(e), 1));
    if (view_rooms && !config.room_types.empty()) {
      parts.push_back(torch::softmax(view_rooms->forward(e), 1));
    }
    return torch::cat(parts, 1);
  }
  RgbEncoderConfig config;
  nn::Sequential convs{nullptr};
  nn::Linear fc{nullptr}, objects{nullptr}, rooms{nullptr}, view_rooms{nullptr};
};
TORCH_MODULE(RgbNet);

torch::Tensor ViewsToTensor(const std::vector<ImageU8>& views, int r) {
  auto t = torch::empty({static_cast<int64_t>(views.size()), 3, r, r});
  float* out = t.data_ptr<float>();
  for (const ImageU8& img : views) {
    SAFEVLN_CHECK(img.channels == 3 && img.width > 0 && img.height > 0);
    for (int c = 0; c < 3; ++c) {
      for (int y = 0; y < r; ++y) {
        const int sy = std::min(img.height - 1, (2 * y + 1) * img.height / (2 * r));
        for (int x = 0; x < r; ++x) {
          const int sx = std::min(img.width - 1, (2 * x + 1) * img.width / (2 * r));
          *out++ = img.at(sx, sy, c) / 255.0f;
        }
      }
    }
  }
  return t;
}

std::vector<std::vector<float>> Rows(torch::Tensor t) {
  t = t.contiguous().to(torch::kFloat32);
  std::vector<std::vector<float>> out(static_cast<size_t>(t.size(0)));
  for (int64_t i = 0; i < t.size(0); ++i) {
    const float* p = t[i].data_ptr<float>();
    out[static_cast<size_t>(i)].assign(p, p + t.size(1));
  }
  return out;
}

struct TorchRgbEncoder final : RgbEncoder::Impl {
  mutable RgbNet net{nullptr};
  mutable std::optional<torch::jit::Module> script;
  torch::Tensor Forward(const torch::Tensor& x) const {
    if (script) {
      std::vector<torch::jit::IValue> in{x};
      return script->forward(in).toTensor();
    }
    return net->Features(x);
  }

  bool is_torchscript() const override { return script.has_value(); }
  void Save(const std::string& path, const nlohmann::json& meta) const override;
  std::vector<std::vector<float>> Encode(const std::vector<ImageU8>& views) const override;
  std::vector<RgbLabelPrediction> PredictLabels(const std::vector<ImageU8>& views) const override;
  std::vector<std::vector<std::vector<float>>> EncodePatches(
      const std::vector<ImageU8>& views) const override;
};

// The torch half of an encoder (every RgbEncoder is one).
const TorchRgbEncoder& TorchImpl(const RgbEncoder& encoder) {
  return static_cast<const TorchRgbEncoder&>(encoder.impl());
}

}  // namespace

std::unique_ptr<RgbEncoder::Impl> TorchBackendImpl::CreateRgbEncoder(const RgbEncoderConfig& config,
                                                                     uint64_t seed) const {
  torch::manual_seed(seed);
  auto impl = std::make_unique<TorchRgbEncoder>();
  impl->config = config;
  impl->feature_dim = config.feature_dim();
  impl->net = RgbNet(config);
  impl->net->eval();
  return impl;
}

void TorchRgbEncoder::Save(const std::string& path, const nlohmann::json& meta) const {
  SAFEVLN_CHECK(!script);
  nn_internal::SaveCheckpoint(path, kCkptMagic, kCkptVersion, config.ToJson(), meta, *net);
}

namespace {

std::unique_ptr<TorchRgbEncoder> LoadScript(const std::string& path, const std::string& bytes) {
  auto impl = std::make_unique<TorchRgbEncoder>();
  try {
    impl->script = nn_internal::LoadScriptModule(path, bytes);
    impl->script->eval();
    if (impl->script->hasattr("input_resolution")) {
      impl->config.input_resolution =
          static_cast<int>(impl->script->attr("input_resolution").toInt());
    }
    c10::InferenceMode guard;
    const int r = impl->config.input_resolution;
    const auto out = impl->Forward(torch::zeros({1, 3, r, r}));
    if (out.dim() != 2 || out.size(0) != 1) {
      ThrowInput(path, "forward", "expected features [N, F] for input [N, 3, R, R]");
    }
    impl->feature_dim = static_cast<int>(out.size(1));
  } catch (const c10::Error& e) {
    ThrowInput(path, "torchscript", std::string("cannot load: ") + e.what_without_backtrace());
  }
  return impl;
}

}  // namespace

std::unique_ptr<RgbEncoder::Impl> TorchBackendImpl::LoadRgbEncoder(const std::string& path) const {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] == 'K') return LoadScript(path, bytes);
  const nn_internal::CheckpointContents ckpt = nn_internal::ParseCheckpoint(
      path, bytes, kCkptMagic, kCkptVersion,
      "neither a safevln RGB encoder checkpoint nor a TorchScript zip");
  auto impl = std::make_unique<TorchRgbEncoder>();
  impl->config = RgbEncoderConfig::FromJson(ckpt.config, path);
  impl->feature_dim = impl->config.feature_dim();
  impl->meta = ckpt.meta;
  impl->net = RgbNet(impl->config);
  nn_internal::LoadWeights(path, ckpt.weights, *impl->net);
  impl->net->eval();
  return impl;
}

std::vector<std::vector<float>> TorchRgbEncoder::Encode(const std::vector<ImageU8>& views) const {
  if (views.empty()) return {};
  c10::InferenceMode guard;
  return Rows(Forward(ViewsToTensor(views, config.input_resolution)));
}

std::vector<std::vector<std::vector<float>>> TorchRgbEncoder::EncodePatches(
    const std::vector<ImageU8>& views) const {
  if (script) {
    ThrowInput("", "rgb_encoder",
               "image-patch features need a safevln RGB encoder checkpoint, not TorchScript");
  }
  if (views.empty()) return {};
  c10::InferenceMode guard;
  // [N, C, H, W] -> mean over the rows -> [N, W, C]
  const auto map = net->convs->forward(ViewsToTensor(views, config.input_resolution));
  const auto cols = map.mean(2).transpose(1, 2).contiguous();
  std::vector<std::vector<std::vector<float>>> out(views.size());
  for (size_t v = 0; v < views.size(); ++v) out[v] = Rows(cols[static_cast<int64_t>(v)]);
  return out;
}

std::vector<RgbLabelPrediction> TorchRgbEncoder::PredictLabels(
    const std::vector<ImageU8>& views) const {
  SAFEVLN_CHECK(!script);
  c10::InferenceMode guard;
  const auto e = net->Embed(ViewsToTensor(views, config.input_resolution));
  const auto obj = Rows(torch::sigmoid(net->objects->forward(e)));
  const auto room = Rows(torch::softmax(net->rooms->forward(e), 1));
  std::vector<RgbLabelPrediction> out(views.size());
  for (size_t i = 0; i < views.size(); ++i) out[i] = {obj[i], room[i]};
  return out;
}

namespace {

struct LabelTensors {
  torch::Tensor rgb;        // uint8 [N, 3, R, R]
  torch::Tensor objects;    // float [N, K]
  torch::Tensor room;       // long [N] (-1 none)
  torch::Tensor view_room;  // long [N] (-1 none)
};

LabelTensors MakeLabelTensors(const std::vector<RgbLabelSample>& s, const RgbEncoderConfig& c) {
  const int64_t n = static_cast<int64_t>(s.size()), r = c.input_resolution;
  const int64_t k = std::max<int64_t>(1, static_cast<int64_t>(c.object_classes.size()));
  LabelTensors t;
  auto hwc = torch::empty({n, r, r, 3}, torch::kUInt8);
  t.objects = torch::zeros({n, k});
  t.room = torch::full({n}, -1, torch::kLong);
  t.view_room = torch::full({n}, -1, torch::kLong);
  for (int64_t i = 0; i < n; ++i) {
    const RgbLabelSample& x = s[static_cast<size_t>(i)];
    SAFEVLN_CHECK(static_cast<int64_t>(x.rgb.size()) == r * r * 3);
    std::memcpy(hwc[i].data_ptr<uint8_t>(), x.rgb.data(), x.rgb.size());
    for (size_t j = 0; j < x.objects.size() && static_cast<int64_t>(j) < k; ++j) {
      t.objects[i][static_cast<int64_t>(j)] = static_cast<float>(x.objects[j]);
    }
    t.room[i] = x.room;
    t.view_room[i] = x.view_room;
  }
  t.rgb = hwc.permute({0, 3, 1, 2}).contiguous();
  return t;
}

torch::Tensor RoomLoss(nn::Linear head, const torch::Tensor& e, const torch::Tensor& room) {
  const auto has = room >= 0;
  if (!has.any().item<bool>()) return torch::zeros({});
  return torch::nn::functional::cross_entropy(head->forward(e).index({has}), room.index({has}));
}

torch::Tensor LabelLoss(RgbNet& net, const torch::Tensor& x, const torch::Tensor& obj,
                        const torch::Tensor& room, const torch::Tensor& view_room) {
  // Dropout on the embedding regularises the heads (the train houses are few).
  const auto e = torch::dropout(net->Embed(x), 0.2, true);
  auto loss = torch::binary_cross_entropy_with_logits(net->objects->forward(e), obj);
  loss = loss + RoomLoss(net->rooms, e, room);
  if (net->view_rooms) loss = loss + RoomLoss(net->view_rooms, e, view_room);
  return loss;
}

}  // namespace

nlohmann::json TorchBackendImpl::EvaluateRgbEncoder(const RgbEncoder& enc,
                                                    const std::vector<RgbLabelSample>& s) const {
  SAFEVLN_CHECK(!enc.is_torchscript());
  if (s.empty()) return {{"object_f1", 0.0}, {"object_accuracy", 0.0}, {"room_accuracy", 0.0}};
  c10::InferenceMode guard;
  const LabelTensors t = MakeLabelTensors(s, enc.config());
  auto& net = TorchImpl(enc).net;
  double tp = 0, fp = 0, fn = 0, correct_obj = 0, cells = 0, room_ok = 0, room_n = 0;
  double view_ok = 0, view_n = 0;
  for (int64_t k = 0; k < t.rgb.size(0); k += 256) {
    const int64_t end = std::min<int64_t>(t.rgb.size(0), k + 256);
    const auto x = t.rgb.slice(0, k, end).to(torch::kFloat32).div_(255.0f);
    const auto e = net->Embed(x);
    const auto pred = (net->objects->forward(e) > 0).to(torch::kFloat32);
    const auto gt = t.objects.slice(0, k, end);
    tp += (pred * gt).sum().item<double>();
    fp += (pred * (1 - gt)).sum().item<double>();
    fn += ((1 - pred) * gt).sum().item<double>();
    correct_obj += pred.eq(gt).sum().item<double>();
    cells += static_cast<double>(gt.numel());
    const auto room = t.room.slice(0, k, end);
    const auto has = room >= 0;
    room_ok += net->rooms->forward(e).argmax(1).eq(room).logical_and(has).sum().item<double>();
    room_n += has.sum().item<double>();
    if (net->view_rooms) {
      const auto vr = t.view_room.slice(0, k, end);
      const auto vh = vr >= 0;
      view_ok += net->view_rooms->forward(e).argmax(1).eq(vr).logical_and(vh).sum().item<double>();
      view_n += vh.sum().item<double>();
    }
  }
  return {{"object_f1", tp > 0 ? 2 * tp / (2 * tp + fp + fn) : 0.0},
          {"object_accuracy", correct_obj / std::max(1.0, cells)},
          {"room_accuracy", room_ok / std::max(1.0, room_n)},
          {"view_room_accuracy", view_ok / std::max(1.0, view_n)}};
}

nlohmann::json TorchBackendImpl::TrainRgbEncoder(RgbEncoder* encoder,
                                                 const std::vector<RgbLabelSample>& train,
                                                 const std::vector<RgbLabelSample>& val,
                                                 const RgbTrainConfig& config) const {
  SAFEVLN_CHECK(encoder && !encoder->is_torchscript());
  config.Validate();
  auto& net = TorchImpl(*encoder).net;
  const LabelTensors t = MakeLabelTensors(train, encoder->config());
  torch::manual_seed(config.seed);
  torch::optim::AdamW opt(net->parameters(),
                          torch::optim::AdamWOptions(config.lr).weight_decay(config.weight_decay));
  Rng rng(config.seed);
  nlohmann::json log = nlohmann::json::array();
  const int64_t n = t.rgb.size(0);
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    std::vector<int64_t> order(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.UniformInt(i)]);
    const double lr = config.lr * 0.5 * (1 + std::cos(M_PI * epoch / config.epochs));
    for (auto& g : opt.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
    net->train();
    double loss_sum = 0;
    int64_t seen = 0;
    ProgressBar bar("rgb epoch " + std::to_string(epoch + 1), static_cast<size_t>(n),
                    config.progress);
    for (int64_t k = 0; k < n; k += config.batch_size) {
      const int64_t end = std::min<int64_t>(n, k + config.batch_size);
      const auto idx = torch::tensor(std::vector<int64_t>(order.begin() + k, order.begin() + end));
      auto x = t.rgb.index_select(0, idx).to(torch::kFloat32).div_(255.0f);
      if (config.flip_augment && rng.Bernoulli(0.5)) x = x.flip({3});
      if (config.color_jitter > 0) {
        // Per-view channel gains and brightness: materials differ between houses.
        const auto b = x.size(0);
        const double j = config.color_jitter;
        const auto gain = 1.0 - j + 2.0 * j * torch::rand({b, 3, 1, 1});
        const auto bright = 1.0 - j + 2.0 * j * torch::rand({b, 1, 1, 1});
        x = (x * gain * bright).clamp(0.0, 1.0);
      }
      const auto loss = LabelLoss(net, x, t.objects.index_select(0, idx),
                                  t.room.index_select(0, idx), t.view_room.index_select(0, idx));
      opt.zero_grad();
      loss.backward();
      opt.step();
      loss_sum += loss.item<double>() * static_cast<double>(end - k);
      seen += end - k;
      bar.Advance(static_cast<size_t>(end - k));
    }
    bar.Finish();
    net->eval();
    nlohmann::json entry = EvaluateRgbEncoder(*encoder, val);
    entry["epoch"] = epoch + 1;
    entry["train_loss"] = loss_sum / std::max<int64_t>(1, seen);
    log.push_back(entry);
    if (config.progress) std::fprintf(stderr, "rgb encoder %s\n", entry.dump().c_str());
  }
  net->eval();
  return log;
}

}  // namespace safevln
