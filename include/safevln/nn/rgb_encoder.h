// The RGB view encoder of the learned agent, our stand-in for CLIP: a small CNN on low
// resolution views, pretrained on views rendered in the train houses to recognise which object
// classes are visible (multi-label, from the semantic image) and the room type the agent
// stands in (and, with view_room_head, the room type mostly in view). Its per-view feature =
// [ReLU embedding, sigmoid(object logits), softmax(room logits), softmax(view room logits)],
// so the planner sees label probabilities it can ground instruction words on.
//
// Model files: our checkpoints (magic "SVRGBCKP": JSON config + LibTorch archive) or a
// TorchScript module (a zip) with forward(x) where x is float [N, 3, R, R] (RGB in [0, 1],
// row 0 = top) and the result is the features [N, F]; R is the module's int attribute
// `input_resolution` (64 when absent); F is measured on load.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/core/image.h"

namespace safevln {

struct RgbEncoderConfig {
  int input_resolution = 64;                     // views are resampled to R x R
  std::vector<int> channels = {16, 32, 64, 64};  // stride-2 3x3 convs
  int embedding_dim = 64;
  std::vector<std::string> object_classes;  // multi-label outputs
  std::vector<std::string> room_types;      // single-label outputs
  // A second room head: the room type mostly in view (where a ghost in that view leads).
  bool view_room_head = true;
  void Validate() const;  // throws ConfigError
  nlohmann::json ToJson() const;
  static RgbEncoderConfig FromJson(const nlohmann::json& j, const std::string& file);
  int feature_dim() const {
    return embedding_dim +
           static_cast<int>(object_classes.size() + room_types.size() * (view_room_head ? 2 : 1));
  }
};

// One rendered training view with its labels.
struct RgbLabelSample {
  std::vector<uint8_t> rgb;      // R * R * 3, row-major HWC
  std::vector<uint8_t> objects;  // one 0/1 per object class
  int room = -1;                 // index into room_types; -1 = none (no room loss)
  int view_room = -1;            // room type of most of the visible floor and walls
};

struct RgbLabelPrediction {
  std::vector<float> objects;  // probabilities
  std::vector<float> rooms;    // probabilities (sum 1)
};

class RgbEncoder {
 public:
  static RgbEncoder Create(const RgbEncoderConfig& config, uint64_t seed = 1);
  static RgbEncoder Load(const std::string& path);  // checkpoint or TorchScript; InputError

  RgbEncoder(RgbEncoder&&) noexcept;
  RgbEncoder& operator=(RgbEncoder&&) noexcept;
  ~RgbEncoder();

  void Save(const std::string& path, const nlohmann::json& meta = {}) const;  // not TorchScript

  // Per view feature_dim() floats; views are 3-channel, any square size (nearest-sampled).
  std::vector<std::vector<float>> Encode(const std::vector<ImageU8>& views) const;
  // Image-patch features (our checkpoints only; InputError for TorchScript): per view, per
  // column of its last convolution map (left to right), the channels averaged over the rows,
  // so view v gives patch_columns() vectors of patch_dim() floats.
  std::vector<std::vector<std::vector<float>>> EncodePatches(
      const std::vector<ImageU8>& views) const;
  int patch_columns() const;
  int patch_dim() const;
  // Label probabilities (our checkpoints only).
  std::vector<RgbLabelPrediction> PredictLabels(const std::vector<ImageU8>& views) const;

  int input_resolution() const;
  int feature_dim() const;
  bool is_torchscript() const;
  const RgbEncoderConfig& config() const;
  const nlohmann::json& meta() const;

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit RgbEncoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct RgbTrainConfig {
  int epochs = 16;
  int batch_size = 64;
  float lr = 2e-3f;
  float weight_decay = 1e-4f;
  bool flip_augment = true;    // horizontal flips (labels are flip-invariant)
  float color_jitter = 0.25f;  // channel gains and brightness in [1 - j, 1 + j]
  uint64_t seed = 1;
  bool progress = true;
  void Validate() const;  // throws ConfigError
};

// Trains in place; returns the log: per epoch train loss, val object F1 (threshold 0.5) and
// val room accuracy.
nlohmann::json TrainRgbEncoder(RgbEncoder* encoder, const std::vector<RgbLabelSample>& train,
                               const std::vector<RgbLabelSample>& val,
                               const RgbTrainConfig& config);

// Validation metrics of an encoder on labelled samples: object_f1, object_accuracy,
// room_accuracy.
nlohmann::json EvaluateRgbEncoder(const RgbEncoder& encoder,
                                  const std::vector<RgbLabelSample>& samples);

}  // namespace safevln
