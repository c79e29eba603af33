// CandidatePolicyModel's torch-free half: the configuration and the calls, forwarded to the
// torch half (candidate_policy_net.cc, candidate_policy_train.cc) through Torch().
#include "safevln/nn/candidate_policy_model.h"

#include "config_fields.h"
#include "safevln/core/error.h"
#include "torch_backend.h"

namespace safevln {
using nn_internal::GetInt;

void CandidatePolicyConfig::Validate() const {
  if (vocab_size < 2) throw ConfigError("cwp.vocab_size", ">= 2");
  if (max_tokens < 1) throw ConfigError("cwp.max_tokens", ">= 1");
  if (feature_dim < 1) throw ConfigError("cwp.feature_dim", ">= 1");
  if (d_model < 1 || num_heads < 1 || d_model % num_heads != 0) {
    throw ConfigError("cwp.num_heads", "must divide d_model");
  }
  if (text_layers < 1) throw ConfigError("cwp.text_layers", ">= 1");
  if (cross_layers < 1) throw ConfigError("cwp.cross_layers", ">= 1");
  if (ff_dim < 1) throw ConfigError("cwp.ff_dim", ">= 1");
  if (!(dropout >= 0 && dropout < 1)) throw ConfigError("cwp.dropout", "[0, 1)");
  if (!(feature_dropout >= 0 && feature_dropout < 1)) {
    throw ConfigError("cwp.feature_dropout", "[0, 1)");
  }
  if (architecture != "cwp" && architecture != "gridmm") {
    throw ConfigError("cwp.architecture", "cwp or gridmm");
  }
  if (patch_dim < 1) throw ConfigError("gridmm.patch_dim", ">= 1");
  if (grid_size < 1 || grid_size > 64) throw ConfigError("gridmm.grid_size", "[1, 64]");
  if (max_patches < 1) throw ConfigError("gridmm.max_patches", ">= 1");
  if (grid_layers < 1) throw ConfigError("gridmm.grid_layers", ">= 1");
}

nlohmann::json CandidatePolicyConfig::ToJson() const {
  nlohmann::json j = {{"architecture", architecture},
                      {"vocab_size", vocab_size},
                      {"max_tokens", max_tokens},
                      {"feature_dim", feature_dim},
                      {"d_model", d_model},
                      {"num_heads", num_heads},
                      {"text_layers", text_layers},
                      {"cross_layers", cross_layers},
                      {"ff_dim", ff_dim},
                      {"dropout", dropout},
                      {"feature_dropout", feature_dropout}};
  if (architecture == "gridmm") {
    j.update({{"patch_dim", patch_dim},
              {"grid_size", grid_size},
              {"max_patches", max_patches},
              {"grid_layers", grid_layers}});
  }
  return j;
}

CandidatePolicyConfig CandidatePolicyConfig::FromJson(const nlohmann::json& j,
                                                      const std::string& file) {
  CandidatePolicyConfig c;
  c.architecture = j.value("architecture", std::string());
  if (c.architecture != "cwp" && c.architecture != "gridmm") {
    ThrowInput(file, "config.architecture", "expected \"cwp\" or \"gridmm\"");
  }
  if (c.architecture == "gridmm") {
    c.patch_dim = GetInt(j, "patch_dim", file);
    c.grid_size = GetInt(j, "grid_size", file);
    c.max_patches = GetInt(j, "max_patches", file);
    c.grid_layers = GetInt(j, "grid_layers", file);
  }
  c.vocab_size = GetInt(j, "vocab_size", file);
  c.max_tokens = GetInt(j, "max_tokens", file);
  c.feature_dim = GetInt(j, "feature_dim", file);
  c.d_model = GetInt(j, "d_model", file);
  c.num_heads = GetInt(j, "num_heads", file);
  c.text_layers = GetInt(j, "text_layers", file);
  c.cross_layers = GetInt(j, "cross_layers", file);
  c.ff_dim = GetInt(j, "ff_dim", file);
  c.dropout = j.value("dropout", 0.0f);
  c.feature_dropout = j.value("feature_dropout", 0.0f);
  try {
    c.Validate();
  } catch (const ConfigError& e) {
    ThrowInput(file, "config", e.what());
  }
  return c;
}

void CandidatePolicyOptimConfig::Validate() const {
  if (batch_episodes < 1) throw ConfigError("cwp.batch_episodes", ">= 1");
  if (!(lr > 0)) throw ConfigError("cwp.lr", "> 0");
  if (!(weight_decay >= 0)) throw ConfigError("cwp.weight_decay", ">= 0");
}

CandidatePolicyModel::CandidatePolicyModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CandidatePolicyModel::CandidatePolicyModel(CandidatePolicyModel&&) noexcept = default;
CandidatePolicyModel& CandidatePolicyModel::operator=(CandidatePolicyModel&&) noexcept = default;
CandidatePolicyModel::~CandidatePolicyModel() = default;

CandidatePolicyModel CandidatePolicyModel::Create(const CandidatePolicyConfig& config,
                                                  uint64_t seed) {
  config.Validate();
  return CandidatePolicyModel(Torch().CreateCandidatePolicy(config, seed));
}

CandidatePolicyModel CandidatePolicyModel::Load(const std::string& path) {
  return CandidatePolicyModel(
      LoadModelFile(path, [&] { return Torch().LoadCandidatePolicy(path); }));
}

void CandidatePolicyModel::Save(const std::string& path, const nlohmann::json& meta) const {
  impl_->Save(path, meta);
}

CandidatePolicyState CandidatePolicyModel::Begin(const std::vector<int>& tokens) const {
  return impl_->Begin(tokens);
}

std::vector<float> CandidatePolicyModel::Step(const CandidateStepSample& step,
                                              CandidatePolicyState* state) const {
  step.CheckConsistent();
  return impl_->Step(step, state);
}

std::vector<std::vector<float>> CandidatePolicyModel::ScoreEpisode(
    const CandidateEpisodeSample& episode) const {
  return impl_->ScoreEpisode(episode);
}

const CandidatePolicyConfig& CandidatePolicyModel::config() const { return impl_->config; }
const nlohmann::json& CandidatePolicyModel::meta() const { return impl_->meta; }
int64_t CandidatePolicyModel::NumParameters() const { return impl_->NumParameters(); }

CandidatePolicyTrainer::CandidatePolicyTrainer(CandidatePolicyModel* model,
                                               const CandidatePolicyOptimConfig& config) {
  config.Validate();
  impl_ = Torch().CreateCandidatePolicyTrainer(model, config);
}
CandidatePolicyTrainer::~CandidatePolicyTrainer() = default;

CandidatePolicyEpochStats CandidatePolicyTrainer::TrainEpoch(
    const std::vector<CandidateEpisodeSample>& episodes, uint64_t seed, bool progress) {
  return impl_->TrainEpoch(episodes, seed, progress);
}

CandidatePolicyEpochStats CandidatePolicyTrainer::Evaluate(
    const std::vector<CandidateEpisodeSample>& episodes) const {
  return impl_->Evaluate(episodes);
}

void CandidatePolicyTrainer::SaveState(const std::string& path) const { impl_->SaveState(path); }
void CandidatePolicyTrainer::LoadState(const std::string& path) { impl_->LoadState(path); }

}  // namespace safevln
