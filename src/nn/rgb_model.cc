// RgbEncoder's torch-free half: the configurations and the encoder calls, forwarded to the
// torch half (rgb_encoder.cc) through Torch().
#include "config_fields.h"
#include "safevln/core/error.h"
#include "safevln/nn/rgb_encoder.h"
#include "torch_backend.h"

namespace safevln {
namespace {

using nn_internal::GetInt;

// 3-channel views -> float [N, 3, R, R] in [0, 1] (nearest-sampled).
}  // namespace

void RgbEncoderConfig::Validate() const {
  if (input_resolution < 8 || input_resolution > 512) {
    throw ConfigError("rgb.input_resolution", "8..512");
  }
  if (channels.empty()) throw ConfigError("rgb.channels", "non-empty");
  for (int c : channels) {
    if (c < 1) throw ConfigError("rgb.channels", "positive");
  }
  if (embedding_dim < 1) throw ConfigError("rgb.embedding_dim", ">= 1");
}

nlohmann::json RgbEncoderConfig::ToJson() const {
  return {{"input_resolution", input_resolution},
          {"channels", channels},
          {"embedding_dim", embedding_dim},
          {"object_classes", object_classes},
          {"room_types", room_types},
          {"view_room_head", view_room_head}};
}

RgbEncoderConfig RgbEncoderConfig::FromJson(const nlohmann::json& j, const std::string& file) {
  RgbEncoderConfig c;
  c.input_resolution = GetInt(j, "input_resolution", file);
  c.embedding_dim = GetInt(j, "embedding_dim", file);
  for (const char* key : {"channels", "object_classes", "room_types"}) {
    if (!j.contains(key) || !j[key].is_array()) ThrowInput(file, key, "expected an array");
  }
  try {
    c.channels = j["channels"].get<std::vector<int>>();
    c.object_classes = j["object_classes"].get<std::vector<std::string>>();
    c.room_types = j["room_types"].get<std::vector<std::string>>();
    c.view_room_head = j.value("view_room_head", false);
    c.Validate();
  } catch (const nlohmann::json::exception& e) {
    ThrowInput(file, "config", e.what());
  } catch (const ConfigError& e) {
    ThrowInput(file, "config", e.what());
  }
  return c;
}

RgbEncoder::RgbEncoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RgbEncoder::RgbEncoder(RgbEncoder&&) noexcept = default;
RgbEncoder& RgbEncoder::operator=(RgbEncoder&&) noexcept = default;
RgbEncoder::~RgbEncoder() = default;

RgbEncoder RgbEncoder::Create(const RgbEncoderConfig& config, uint64_t seed) {
  config.Validate();
  return RgbEncoder(Torch().CreateRgbEncoder(config, seed));
}

RgbEncoder RgbEncoder::Load(const std::string& path) {
  return RgbEncoder(LoadModelFile(path, [&] { return Torch().LoadRgbEncoder(path); }));
}

void RgbEncoder::Save(const std::string& path, const nlohmann::json& meta) const {
  impl_->Save(path, meta);
}

std::vector<std::vector<std::vector<float>>> RgbEncoder::EncodePatches(
    const std::vector<ImageU8>& views) const {
  return impl_->EncodePatches(views);
}

int RgbEncoder::patch_columns() const {
  int size = impl_->config.input_resolution;
  for (size_t i = 0; i < impl_->config.channels.size(); ++i) size = (size + 1) / 2;
  return size;
}

int RgbEncoder::patch_dim() const {
  return impl_->config.channels.empty() ? 3 : impl_->config.channels.back();
}

std::vector<std::vector<float>> RgbEncoder::Encode(const std::vector<ImageU8>& views) const {
  return impl_->Encode(views);
}

std::vector<RgbLabelPrediction> RgbEncoder::PredictLabels(const std::vector<ImageU8>& views) const {
  return impl_->PredictLabels(views);
}

int RgbEncoder::input_resolution() const { return impl_->config.input_resolution; }
int RgbEncoder::feature_dim() const { return impl_->feature_dim; }
bool RgbEncoder::is_torchscript() const { return impl_->is_torchscript(); }
const RgbEncoderConfig& RgbEncoder::config() const { return impl_->config; }
const nlohmann::json& RgbEncoder::meta() const { return impl_->meta; }

void RgbTrainConfig::Validate() const {
  if (epochs < 0) throw ConfigError("rgb_train.epochs", ">= 0");
  if (batch_size < 1) throw ConfigError("rgb_train.batch_size", ">= 1");
  if (!(lr > 0)) throw ConfigError("rgb_train.lr", "> 0");
}

nlohmann::json TrainRgbEncoder(RgbEncoder* encoder, const std::vector<RgbLabelSample>& train,
                               const std::vector<RgbLabelSample>& val,
                               const RgbTrainConfig& config) {
  return Torch().TrainRgbEncoder(encoder, train, val, config);
}

nlohmann::json EvaluateRgbEncoder(const RgbEncoder& encoder,
                                  const std::vector<RgbLabelSample>& samples) {
  return Torch().EvaluateRgbEncoder(encoder, samples);
}

}  // namespace safevln
