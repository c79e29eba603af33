// Internal: the container shared by every safevln checkpoint (waypoint predictor, planner, RGB
// encoder): 8-byte magic, uint32 version, uint32 header length, a JSON header {config, meta},
// then the LibTorch archive of the module's parameters and buffers.
#pragma once

#include <torch/script.h>
#include <torch/torch.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace safevln::nn_internal {

void SaveCheckpoint(const std::string& path, const char (&magic)[8], uint32_t version,
                    const nlohmann::json& config, const nlohmann::json& meta,
                    const torch::nn::Module& net);

struct CheckpointContents {
  nlohmann::json config;
  nlohmann::json meta;
  std::string weights;  // the LibTorch archive
};

// Throws InputError(path, ...) on a wrong magic (`expected` says what the file should be), an
// unsupported version, truncation or an invalid header.
CheckpointContents ParseCheckpoint(const std::string& path, const std::string& bytes,
                                   const char (&magic)[8], uint32_t version,
                                   const std::string& expected);

// Loads `weights` into `net`; throws InputError(path, "weights", ...) on mismatch.
void LoadWeights(const std::string& path, const std::string& weights, torch::nn::Module& net);

// A TorchScript module from a file's bytes; a c10::Error of LibTorch's loader becomes one
// InputError naming `path` (the model loaders' LoadModelFile maps every other exception, such
// as torch::jit::ErrorReport for an archive whose code names unknown types).
torch::jit::Module LoadScriptModule(const std::string& path, const std::string& bytes);

// An optimiser's state written atomically to `path` / read back (InputError(path, "optimizer")
// when the file is not a matching state).
void SaveOptimizerState(torch::optim::Optimizer& optimizer, const std::string& path);
void LoadOptimizerState(torch::optim::Optimizer& optimizer, const std::string& path);

// Number of parameter values of `net`.
int64_t CountParameters(const torch::nn::Module& net);

// The first n values of row i of a [B, N] tensor.
std::vector<float> TensorRow(const torch::Tensor& t, int64_t i, int n);

}  // namespace safevln::nn_internal
