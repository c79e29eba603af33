// WaypointPredictor's torch-free half: the configuration, the default model path, and the
// model calls, forwarded to the torch half (waypoint_net.cc) through Torch().
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "config_fields.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "torch_backend.h"

namespace safevln {
using nn_internal::GetInt;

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

WaypointPredictor::WaypointPredictor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WaypointPredictor::WaypointPredictor(WaypointPredictor&&) noexcept = default;
WaypointPredictor& WaypointPredictor::operator=(WaypointPredictor&&) noexcept = default;
WaypointPredictor::~WaypointPredictor() = default;

WaypointPredictor WaypointPredictor::Create(const WaypointModelConfig& config, uint64_t seed) {
  config.Validate();
  return WaypointPredictor(Torch().CreateWaypointPredictor(config, seed));
}

WaypointPredictor WaypointPredictor::Load(const std::string& path) {
  return WaypointPredictor(
      LoadModelFile(path, [&] { return Torch().LoadWaypointPredictor(path); }));
}

void WaypointPredictor::Save(const std::string& path, const nlohmann::json& meta) const {
  impl_->Save(path, meta);
}

PolarGrid WaypointPredictor::Predict(const std::vector<ImageF>& depth_views,
                                     std::vector<std::vector<float>>* embeddings) const {
  return impl_->Predict(depth_views, embeddings);
}

PolarGrid WaypointPredictor::PredictLogits(const std::vector<ImageF>& depth_views) const {
  return impl_->PredictLogits(depth_views);
}

std::vector<PolarGrid> WaypointPredictor::PredictLogitsBatch(
    const std::vector<std::vector<ImageF>>& panoramas) const {
  return impl_->PredictLogitsBatch(panoramas);
}

std::vector<std::vector<float>> WaypointPredictor::EncodeDepth(
    const std::vector<ImageF>& depth_views) const {
  return impl_->EncodeDepth(depth_views);
}

int WaypointPredictor::input_resolution() const { return impl_->config.input_resolution; }
int WaypointPredictor::embedding_dim() const {
  return impl_->is_torchscript() ? 0 : impl_->config.embedding_dim;
}
bool WaypointPredictor::is_torchscript() const { return impl_->is_torchscript(); }
const WaypointModelConfig& WaypointPredictor::config() const { return impl_->config; }
const nlohmann::json& WaypointPredictor::meta() const { return impl_->meta; }

void WaypointPredictor::set_logit_scale(float scale) {
  if (!(scale > 0 && std::isfinite(scale))) {
    throw ConfigError("model.logit_scale", "finite and > 0");
  }
  impl_->config.logit_scale = scale;
}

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
