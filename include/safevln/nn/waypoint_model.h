// The learned waypoint predictor (CWP / ETPNav, references.md section 7) behind a torch-free
// interface: a small CNN depth encoder per view, view tokens with orientation features, a
// transformer where each view attends to itself and its two neighbours, and a head giving
// 10 x 12 logits per view assembled into the 120 x 12 PolarGrid (view i covers heading rows
// 10i-5 .. 10i+4; row a is centred a * 3 deg clockwise from the agent heading).
//
// Model files: our checkpoints (magic "SVWPCKPT": JSON config + LibTorch archive), or a
// TorchScript module (a zip) with the same interface: forward(depth) where depth is a float
// tensor [B, 12, 1, R, R] (normalised depth, views in panorama order) and the result is the
// logits [B, 120, 12] in PolarGrid order; R is the module's int attribute `input_resolution`
// (64 when absent); an optional method encode(depth) -> [B, 12, E] gives EncodeDepth.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

struct WaypointModelConfig {
  int input_resolution = 64;                            // depth views are resampled to R x R
  std::vector<int> encoder_channels = {8, 16, 32, 32};  // stride-2 convs (first 5x5, then 3x3)
  int embedding_dim = 128;                              // per-view depth embedding (EncodeDepth)
  int d_model = 128;
  int num_layers = 2;
  int num_heads = 4;
  int ff_dim = 256;
  int neighbour_radius = 1;  // each view attends to views within this circular distance
  float dropout = 0.0f;      // costs ~30 % of a CPU training step (toolchain.md)
  // Output logits are multiplied by this before anything reads them (an inverse
  // temperature). It keeps the ranking of cells (NMS picks the same unless cells underflow to
  // 0), so it only sets the heatmap's sharpness against the mask's absolute delta
  // (`safevln calibrate waypoint`, docs/waypoint.md). Optional in checkpoints (1 if absent).
  float logit_scale = 1.0f;
  void Validate() const;  // throws ConfigError
  nlohmann::json ToJson() const;
  // Throws InputError(file, field) on a missing or mistyped field.
  static WaypointModelConfig FromJson(const nlohmann::json& j, const std::string& file);
};

class WaypointPredictor {
 public:
  static constexpr int kNumViews = 12;
  static constexpr int kPretrainBins = 10;  // range-profile groups per view (encoder pretraining)

  // A freshly initialised network (torch::manual_seed(seed)).
  static WaypointPredictor Create(const WaypointModelConfig& config, uint64_t seed = 1);
  // A checkpoint (SaveCheckpoint) or a TorchScript module. Throws InputError.
  static WaypointPredictor Load(const std::string& path);

  WaypointPredictor(WaypointPredictor&&) noexcept;
  WaypointPredictor& operator=(WaypointPredictor&&) noexcept;
  ~WaypointPredictor();

  // Writes the checkpoint atomically; `meta` is stored beside the config. Not for TorchScript.
  void Save(const std::string& path, const nlohmann::json& meta = {}) const;

  // Softmax over all 1440 cells of the logits (sums to 1). `depth_views`: 12 single-channel
  // views in panorama order, depth normalised to [0, 1] (0 = miss), any square resolution
  // (nearest-sampled to input_resolution()). When `embeddings` is given it also receives
  // EncodeDepth's result (computed in the same pass).
  PolarGrid Predict(const std::vector<ImageF>& depth_views,
                    std::vector<std::vector<float>>* embeddings = nullptr) const;
  PolarGrid PredictLogits(const std::vector<ImageF>& depth_views) const;
  // Batched logits, one grid per panorama.
  std::vector<PolarGrid> PredictLogitsBatch(
      const std::vector<std::vector<ImageF>>& panoramas) const;
  // Per-view depth embeddings (12 x embedding_dim), e.g. for the planner's view features.
  // Empty for a TorchScript module without an encode() method.
  std::vector<std::vector<float>> EncodeDepth(const std::vector<ImageF>& depth_views) const;

  int input_resolution() const;
  int embedding_dim() const;
  bool is_torchscript() const;
  // For TorchScript only input_resolution and logit_scale are real.
  const WaypointModelConfig& config() const;
  const nlohmann::json& meta() const;  // from the checkpoint ({} otherwise)
  // Replaces the logit scale (also for TorchScript modules); throws ConfigError unless > 0.
  void set_logit_scale(float scale);

  struct Impl;  // defined in src/nn (torch); the trainer uses it
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit WaypointPredictor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Number of threads torch uses for intra-op parallelism (global to the process).
void SetTorchThreads(int threads);

// Default model file, first existing of: $SAFEVLN_MODELS/waypoint/waypoint.ckpt,
// <dir of the executable>/../../models/waypoint/waypoint.ckpt (build-*/bin/ in the repo),
// <dir of the executable>/../models/..., ./models/waypoint/waypoint.ckpt; when none exists the
// first candidate (so an error message names where it was looked for).
std::string DefaultWaypointModelPath();

}  // namespace safevln
