// The seam between the two halves of the nn module (src/nn only; no torch in this header).
//
// libsafevln_nn.so is torch-free: configs, data sets, checkpoints' file names, and the public
// model classes (WaypointPredictor, PlannerModel, RgbEncoder, PlannerTrainer), whose Impl is
// the abstract interface below. libsafevln_nn_torch.so holds everything that runs LibTorch
// (the networks, their training) and implements these interfaces. It is loaded with dlopen the
// first time a model is created or loaded, so a process that never uses a network never maps
// libtorch (about 0.7 s and 160 MB at start-up, docs/architecture.md).
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/core/error.h"
#include "safevln/core/image.h"
#include "safevln/core/printable.h"
#include "safevln/nn/candidate_policy_model.h"
#include "safevln/nn/planner_model.h"
#include "safevln/nn/planner_train.h"
#include "safevln/nn/rgb_encoder.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/nn/waypoint_train.h"

namespace safevln {

// What WaypointPredictor forwards to; the torch half derives from it.
struct WaypointPredictor::Impl {
  virtual ~Impl() = default;
  virtual bool is_torchscript() const = 0;
  virtual void Save(const std::string& path, const nlohmann::json& meta) const = 0;
  virtual PolarGrid Predict(const std::vector<ImageF>& depth_views,
                            std::vector<std::vector<float>>* embeddings) const = 0;
  virtual PolarGrid PredictLogits(const std::vector<ImageF>& depth_views) const = 0;
  virtual std::vector<PolarGrid> PredictLogitsBatch(
      const std::vector<std::vector<ImageF>>& panoramas) const = 0;
  virtual std::vector<std::vector<float>> EncodeDepth(
      const std::vector<ImageF>& depth_views) const = 0;

  WaypointModelConfig config;
  nlohmann::json meta;
};

struct PlannerModel::Impl {
  virtual ~Impl() = default;
  virtual void Save(const std::string& path, const nlohmann::json& meta) const = 0;
  virtual EncodedInstruction EncodeInstruction(const std::vector<int>& tokens) const = 0;
  virtual std::vector<float> Score(const PlannerSample& sample,
                                   const EncodedInstruction& text) const = 0;
  virtual std::vector<std::vector<float>> ScoreBatch(
      const std::vector<const PlannerSample*>& samples) const = 0;
  virtual int64_t NumParameters() const = 0;

  PlannerModelConfig config;
  nlohmann::json meta;
};

struct RgbEncoder::Impl {
  virtual ~Impl() = default;
  virtual bool is_torchscript() const = 0;
  virtual void Save(const std::string& path, const nlohmann::json& meta) const = 0;
  virtual std::vector<std::vector<float>> Encode(const std::vector<ImageU8>& views) const = 0;
  virtual std::vector<RgbLabelPrediction> PredictLabels(
      const std::vector<ImageU8>& views) const = 0;
  virtual std::vector<std::vector<std::vector<float>>> EncodePatches(
      const std::vector<ImageU8>& views) const = 0;

  RgbEncoderConfig config;
  nlohmann::json meta;
  int feature_dim = 0;
};

struct PlannerTrainer::Impl {
  virtual ~Impl() = default;
  virtual PlannerEpochStats TrainEpoch(const std::vector<PlannerSample>& samples, uint64_t seed,
                                       bool progress) = 0;
  virtual PlannerEpochStats Evaluate(const std::vector<PlannerSample>& samples) const = 0;
  virtual void SaveState(const std::string& path) const = 0;
  virtual void LoadState(const std::string& path) = 0;
};

struct CandidatePolicyModel::Impl {
  virtual ~Impl() = default;
  virtual void Save(const std::string& path, const nlohmann::json& meta) const = 0;
  virtual CandidatePolicyState Begin(const std::vector<int>& tokens) const = 0;
  virtual std::vector<float> Step(const CandidateStepSample& step,
                                  CandidatePolicyState* state) const = 0;
  virtual std::vector<std::vector<float>> ScoreEpisode(
      const CandidateEpisodeSample& episode) const = 0;
  virtual int64_t NumParameters() const = 0;
  CandidatePolicyConfig config;
  nlohmann::json meta;
};

struct CandidatePolicyTrainer::Impl {
  virtual ~Impl() = default;
  virtual CandidatePolicyEpochStats TrainEpoch(const std::vector<CandidateEpisodeSample>& episodes,
                                               uint64_t seed, bool progress) = 0;
  virtual CandidatePolicyEpochStats Evaluate(
      const std::vector<CandidateEpisodeSample>& episodes) const = 0;
  virtual void SaveState(const std::string& path) const = 0;
  virtual void LoadState(const std::string& path) = 0;
};

// The torch half's entry points: the factories of the interfaces above and the functions of
// the public headers that run torch.
class TorchBackend {
 public:
  virtual ~TorchBackend() = default;
  virtual void SetThreads(int threads) const = 0;

  virtual std::unique_ptr<WaypointPredictor::Impl> CreateWaypointPredictor(
      const WaypointModelConfig& config, uint64_t seed) const = 0;
  virtual std::unique_ptr<WaypointPredictor::Impl> LoadWaypointPredictor(
      const std::string& path) const = 0;
  virtual std::unique_ptr<PlannerModel::Impl> CreatePlannerModel(const PlannerModelConfig& config,
                                                                 uint64_t seed) const = 0;
  virtual std::unique_ptr<PlannerModel::Impl> LoadPlannerModel(const std::string& path) const = 0;
  virtual std::unique_ptr<RgbEncoder::Impl> CreateRgbEncoder(const RgbEncoderConfig& config,
                                                             uint64_t seed) const = 0;
  virtual std::unique_ptr<RgbEncoder::Impl> LoadRgbEncoder(const std::string& path) const = 0;
  virtual std::unique_ptr<PlannerTrainer::Impl> CreatePlannerTrainer(
      PlannerModel* model, const PlannerOptimConfig& config) const = 0;

  virtual std::unique_ptr<CandidatePolicyModel::Impl> CreateCandidatePolicy(
      const CandidatePolicyConfig& config, uint64_t seed) const = 0;
  virtual std::unique_ptr<CandidatePolicyModel::Impl> LoadCandidatePolicy(
      const std::string& path) const = 0;
  virtual std::unique_ptr<CandidatePolicyTrainer::Impl> CreateCandidatePolicyTrainer(
      CandidatePolicyModel* model, const CandidatePolicyOptimConfig& config) const = 0;
  virtual double HeatmapLossOf(const PolarGrid& logits, const PolarGrid& target,
                               WaypointLoss loss) const = 0;
  virtual WaypointTrainResult TrainWaypointPredictor(const WaypointDataset& train,
                                                     const WaypointDataset& val,
                                                     const WaypointTrainConfig& config,
                                                     const WaypointValidator& validate) const = 0;
  virtual nlohmann::json TrainRgbEncoder(RgbEncoder* encoder,
                                         const std::vector<RgbLabelSample>& train,
                                         const std::vector<RgbLabelSample>& val,
                                         const RgbTrainConfig& config) const = 0;
  virtual nlohmann::json EvaluateRgbEncoder(const RgbEncoder& encoder,
                                            const std::vector<RgbLabelSample>& samples) const = 0;
};

// The torch half of this process: libsafevln_nn_torch.so from the directory of
// libsafevln_nn.so, loaded on the first call. Throws InputError(<library path>, ...) with the
// loader's message when it cannot be loaded (not installed, or its LibTorch is missing).
const TorchBackend& Torch();

// The name of the function libsafevln_nn_torch.so exports (extern "C", returns the backend).
constexpr const char* kTorchBackendEntry = "safevln_torch_backend_v1";
constexpr const char* kTorchBackendLibrary = "libsafevln_nn_torch.so";

// Runs a backend's model loader for `path`: LibTorch's own failures on a damaged file (c10::Error,
// torch::jit::ErrorReport from TorchScript code compiled lazily after loading, ...) become one
// InputError naming the file; safevln's InputError and ConfigError pass unchanged.
template <typename Load>
auto LoadModelFile(const std::string& path, Load&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const InputError&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();
    const size_t start = what.find_first_not_of('\n');
    what = start == std::string::npos ? "" : what.substr(start, what.find('\n', start) - start);
    ThrowInput(path, "model", "cannot load: " + PrintableExcerpt(what, 160));
  }
}

}  // namespace safevln
