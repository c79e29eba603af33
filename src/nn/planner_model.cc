// PlannerModel's torch-free half: the configuration and the model calls, forwarded to the
// torch half (planner_net.cc) through Torch().
#include "safevln/nn/planner_model.h"

#include "config_fields.h"
#include "safevln/core/error.h"
#include "torch_backend.h"

namespace safevln {
using nn_internal::GetInt;

void PlannerModelConfig::Validate() const {
  if (vocab_size < 2) throw ConfigError("planner.vocab_size", ">= 2");
  if (max_tokens < 1) throw ConfigError("planner.max_tokens", ">= 1");
  if (embedding_dim < 1) throw ConfigError("planner.embedding_dim", ">= 1");
  if (feature_offset < 0 || feature_count < 0 || input_dim() < 1 ||
      feature_offset + input_dim() > embedding_dim) {
    throw ConfigError("planner.feature_offset", "slice must lie inside the embedding");
  }
  if (!(input_dropout >= 0 && input_dropout < 1)) {
    throw ConfigError("planner.input_dropout", "[0, 1)");
  }
  if (num_heads < 1 || d_model % num_heads != 0) {
    throw ConfigError("planner.num_heads", "must divide d_model");
  }
  if (text_layers < 1) throw ConfigError("planner.text_layers", ">= 1");
  if (graph_layers < 1) throw ConfigError("planner.graph_layers", ">= 1");
  if (ff_dim < 1) throw ConfigError("planner.ff_dim", ">= 1");
  if (max_step_id < 1) throw ConfigError("planner.max_step_id", ">= 1");
  if (!(dropout >= 0 && dropout < 1)) throw ConfigError("planner.dropout", "[0, 1)");
}

nlohmann::json PlannerModelConfig::ToJson() const {
  return {{"vocab_size", vocab_size},         {"max_tokens", max_tokens},
          {"embedding_dim", embedding_dim},   {"d_model", d_model},
          {"num_heads", num_heads},           {"text_layers", text_layers},
          {"graph_layers", graph_layers},     {"ff_dim", ff_dim},
          {"max_step_id", max_step_id},       {"dropout", dropout},
          {"feature_offset", feature_offset}, {"feature_count", feature_count},
          {"input_dropout", input_dropout}};
}

PlannerModelConfig PlannerModelConfig::FromJson(const nlohmann::json& j, const std::string& file) {
  PlannerModelConfig c;
  c.vocab_size = GetInt(j, "vocab_size", file);
  c.max_tokens = GetInt(j, "max_tokens", file);
  c.embedding_dim = GetInt(j, "embedding_dim", file);
  c.d_model = GetInt(j, "d_model", file);
  c.num_heads = GetInt(j, "num_heads", file);
  c.text_layers = GetInt(j, "text_layers", file);
  c.graph_layers = GetInt(j, "graph_layers", file);
  c.ff_dim = GetInt(j, "ff_dim", file);
  c.max_step_id = GetInt(j, "max_step_id", file);
  c.dropout = j.value("dropout", 0.0f);
  c.feature_offset = j.value("feature_offset", 0);
  c.feature_count = j.value("feature_count", 0);
  c.input_dropout = j.value("input_dropout", 0.0f);
  try {
    c.Validate();
  } catch (const ConfigError& e) {
    ThrowInput(file, "config", e.what());
  }
  return c;
}

PlannerModel::PlannerModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PlannerModel::PlannerModel(PlannerModel&&) noexcept = default;
PlannerModel& PlannerModel::operator=(PlannerModel&&) noexcept = default;
PlannerModel::~PlannerModel() = default;

PlannerModel PlannerModel::Create(const PlannerModelConfig& config, uint64_t seed) {
  config.Validate();
  return PlannerModel(Torch().CreatePlannerModel(config, seed));
}

PlannerModel PlannerModel::Load(const std::string& path) {
  return PlannerModel(LoadModelFile(path, [&] { return Torch().LoadPlannerModel(path); }));
}

void PlannerModel::Save(const std::string& path, const nlohmann::json& meta) const {
  impl_->Save(path, meta);
}

EncodedInstruction PlannerModel::EncodeInstruction(const std::vector<int>& tokens) const {
  return impl_->EncodeInstruction(tokens);
}

std::vector<float> PlannerModel::Score(const PlannerSample& sample,
                                       const EncodedInstruction& text) const {
  return impl_->Score(sample, text);
}

std::vector<float> PlannerModel::Score(const PlannerSample& sample) const {
  return ScoreBatch({&sample}).front();
}

std::vector<std::vector<float>> PlannerModel::ScoreBatch(
    const std::vector<const PlannerSample*>& samples) const {
  return impl_->ScoreBatch(samples);
}

const PlannerModelConfig& PlannerModel::config() const { return impl_->config; }
const nlohmann::json& PlannerModel::meta() const { return impl_->meta; }
int64_t PlannerModel::NumParameters() const { return impl_->NumParameters(); }

}  // namespace safevln
