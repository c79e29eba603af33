#include "checkpoint.h"

#include <cstring>
#include <sstream>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln::nn_internal {

void SaveCheckpoint(const std::string& path, const char (&magic)[8], uint32_t version,
                    const nlohmann::json& config, const nlohmann::json& meta,
                    const torch::nn::Module& net) {
  torch::serialize::OutputArchive archive;
  net.save(archive);
  std::ostringstream blob;
  archive.save_to(blob);
  const std::string header = nlohmann::json{{"config", config}, {"meta", meta}}.dump();
  std::string bytes(magic, sizeof(magic));
  const uint32_t n = static_cast<uint32_t>(header.size());
  bytes.append(reinterpret_cast<const char*>(&version), 4);
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  bytes += header;
  bytes += blob.str();
  WriteFileAtomic(path, bytes);
}

CheckpointContents ParseCheckpoint(const std::string& path, const std::string& bytes,
                                   const char (&magic)[8], uint32_t version,
                                   const std::string& expected) {
  if (bytes.size() < 16 || std::memcmp(bytes.data(), magic, 8) != 0) {
    ThrowInput(path, "magic", expected);
  }
  uint32_t file_version = 0, n = 0;
  std::memcpy(&file_version, bytes.data() + 8, 4);
  std::memcpy(&n, bytes.data() + 12, 4);
  if (file_version != version) ThrowInput(path, "version", "unsupported checkpoint version");
  if (16 + static_cast<size_t>(n) > bytes.size()) ThrowInput(path, "header", "truncated");
  const auto header = nlohmann::json::parse(bytes.substr(16, n), nullptr, false);
  if (header.is_discarded() || !header.contains("config")) {
    ThrowInput(path, "header", "invalid JSON");
  }
  return {header["config"], header.value("meta", nlohmann::json::object()), bytes.substr(16 + n)};
}

void LoadWeights(const std::string& path, const std::string& weights, torch::nn::Module& net) {
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(weights);
    archive.load_from(in);
    net.load(archive);
  } catch (const c10::Error& e) {
    ThrowInput(path, "weights", std::string("cannot load: ") + e.what_without_backtrace());
  }
}

torch::jit::Module LoadScriptModule(const std::string& path, const std::string& bytes) {
  try {
    std::istringstream in(bytes);
    return torch::jit::load(in);
  } catch (const c10::Error& e) {  // other LibTorch failures: LoadModelFile
    ThrowInput(path, "torchscript", std::string("cannot load: ") + e.what_without_backtrace());
  }
}

void SaveOptimizerState(torch::optim::Optimizer& optimizer, const std::string& path) {
  torch::serialize::OutputArchive archive;
  optimizer.save(archive);
  std::ostringstream blob;
  archive.save_to(blob);
  WriteFileAtomic(path, blob.str());
}

void LoadOptimizerState(torch::optim::Optimizer& optimizer, const std::string& path) {
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(ReadFileBytes(path));
    archive.load_from(in);
    optimizer.load(archive);
  } catch (const c10::Error& e) {
    ThrowInput(path, "optimizer", std::string("cannot load: ") + e.what_without_backtrace());
  }
}

int64_t CountParameters(const torch::nn::Module& net) {
  int64_t n = 0;
  for (const auto& p : net.parameters()) n += p.numel();
  return n;
}

std::vector<float> TensorRow(const torch::Tensor& t, int64_t i, int n) {
  const auto r = t[i].contiguous();
  const float* p = r.data_ptr<float>();
  return std::vector<float>(p, p + n);
}

}  // namespace safevln::nn_internal
