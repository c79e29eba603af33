#include "safevln/agent/learned_candidate_policy.h"

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {

CandidateAgentModels LoadCandidateAgentModels(const std::string& dir) {
  const std::string how = "train with `safevln train cwp`";
  const std::string policy = dir + "/" + kCandidatePolicyFile;
  if (!FileExists(policy)) ThrowInput(policy, "model", "file not found; " + how);
  CandidateAgentModels m;
  m.encoders = LoadViewEncoders(dir, how);
  m.policy = std::make_shared<const CandidatePolicyModel>(CandidatePolicyModel::Load(policy));
  if (m.policy->config().feature_dim != m.encoders.view_feature_dim()) {
    ThrowInput(policy, "feature_dim",
               "the policy expects " + std::to_string(m.policy->config().feature_dim) +
                   " floats per candidate, the encoders give " +
                   std::to_string(m.encoders.view_feature_dim()));
  }
  return m;
}

std::string DefaultCwpModelDir() {
  return DefaultModelDir("cwp", {kCandidatePolicyFile, kRgbEncoderFile, kDepthEncoderFile});
}

CandidateStepSample CandidateStepFromObservation(const DecisionObservation& obs) {
  SAFEVLN_CHECK(obs.candidate_features.size() == obs.candidates.size());
  CandidateStepSample s;
  s.candidate_features = obs.candidate_features;
  for (const WaypointCandidate& c : obs.candidates) {
    s.candidate_geometry.push_back(CandidateGeometry(c.rel_heading_rad, c.distance_m));
  }
  s.heading = {std::sin(obs.heading_rad), std::cos(obs.heading_rad)};
  return s;
}

LearnedCandidatePolicy::LearnedCandidatePolicy(std::shared_ptr<const CandidatePolicyModel> model)
    : model_(std::move(model)) {
  SAFEVLN_CHECK(model_ != nullptr);
}

void LearnedCandidatePolicy::Reset(const Simulator&, const Episode& episode) {
  state_ = model_->Begin(episode.instruction.instruction_tokens);
}

std::vector<float> LearnedCandidatePolicy::Score(const DecisionObservation& obs) {
  SAFEVLN_CHECK(state_.has_value());
  return model_->Step(CandidateStepFromObservation(obs), &*state_);
}

std::unique_ptr<CandidateAgent> MakeCandidateAgent(const CandidateAgentConfig& config,
                                                   const LearnedAgentModels& encoders,
                                                   std::unique_ptr<CandidatePolicy> policy,
                                                   const HeatmapPredictorFactory& inner) {
  return std::make_unique<CandidateAgent>(config, std::move(policy),
                                          LearnedWaypointSource(encoders, inner)());
}

}  // namespace safevln
