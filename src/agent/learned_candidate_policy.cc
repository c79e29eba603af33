#include "safevln/agent/learned_candidate_policy.h"

#include <algorithm>
#include <cmath>

#include "safevln/agent/topo_graph.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/math.h"
#include "safevln/core/progress.h"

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

std::string DefaultCandidateModelDir(const std::string& agent) {
  return DefaultModelDir(agent, {kCandidatePolicyFile, kRgbEncoderFile, kDepthEncoderFile});
}

bool UsesGridMemory(const CandidatePolicyModel& policy) {
  return policy.config().architecture == "gridmm";
}

std::optional<std::array<float, 2>> PatchPosition(const DecisionObservation& obs, int view,
                                                  int column, int columns) {
  SAFEVLN_CHECK(obs.panorama && obs.rig && view < static_cast<int>(obs.panorama->depth.size()));
  const ImageF& depth = obs.panorama->depth[view];
  const RenderConfig& render = obs.rig->render;
  std::vector<float> z;
  const int x0 = column * depth.width / columns, x1 = (column + 1) * depth.width / columns;
  for (int y = depth.height / 3; y < 2 * depth.height / 3; ++y) {
    for (int x = x0; x < x1; ++x) {
      const float v = depth.at(x, y);
      if (v <= 0.0f) continue;  // no hit
      z.push_back(render.normalize_depth
                      ? render.min_depth_m + v * (render.max_depth_m - render.min_depth_m)
                      : v);
    }
  }
  if (z.empty()) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
  const float d = z[z.size() / 2];
  const float x_ndc = (2.0f * column + 1.0f) / columns - 1.0f;
  const float lateral = x_ndc * d * static_cast<float>(std::tan(DegToRad(obs.rig->hfov_deg) / 2));
  const float yaw = PanoramaViewYaw(obs.yaw_rad, view, *obs.rig);
  const Vec3f forward = ForwardFromYaw(yaw);
  const Vec3f right(std::cos(yaw), 0.0f, -std::sin(yaw));
  const Vec3f p = obs.position + forward * d + right * lateral;
  return std::array<float, 2>{p.x(), p.z()};
}

CandidateStepSample CandidateStepFromObservation(const DecisionObservation& obs,
                                                 const RgbEncoder* patches) {
  SAFEVLN_CHECK(obs.candidate_features.size() == obs.candidates.size());
  CandidateStepSample s;
  s.candidate_features = obs.candidate_features;
  for (const WaypointCandidate& c : obs.candidates) {
    s.candidate_geometry.push_back(CandidateGeometry(c.rel_heading_rad, c.distance_m));
  }
  s.heading = {std::sin(obs.heading_rad), std::cos(obs.heading_rad)};
  if (!patches) return s;
  SAFEVLN_CHECK(obs.panorama && !obs.panorama->rgb.empty());
  const auto views = patches->EncodePatches(obs.panorama->rgb);
  for (size_t v = 0; v < views.size(); ++v) {
    const int columns = static_cast<int>(views[v].size());
    for (int c = 0; c < columns; ++c) {
      const auto xz = PatchPosition(obs, static_cast<int>(v), c, columns);
      if (!xz) continue;
      s.patch_features.push_back(views[v][c]);
      s.patch_xz.push_back(*xz);
    }
  }
  s.pose = {obs.position.x(), obs.position.z(), obs.yaw_rad};
  int n = 0;
  for (const auto& e : obs.view_embeddings) {
    if (!e.empty()) UpdateRunningMean(&s.view_mean, e, ++n);
  }
  return s;
}

LearnedCandidatePolicy::LearnedCandidatePolicy(std::shared_ptr<const CandidatePolicyModel> model,
                                               std::shared_ptr<const RgbEncoder> rgb)
    : model_(std::move(model)), rgb_(std::move(rgb)) {
  SAFEVLN_CHECK(model_ != nullptr);
  SAFEVLN_CHECK(!UsesGridMemory(*model_) || rgb_ != nullptr);
}

void LearnedCandidatePolicy::Reset(const Simulator&, const Episode& episode) {
  state_ = model_->Begin(episode.instruction.instruction_tokens);
}

std::vector<float> LearnedCandidatePolicy::Score(const DecisionObservation& obs) {
  SAFEVLN_CHECK(state_.has_value());
  return model_->Step(
      CandidateStepFromObservation(obs, UsesGridMemory(*model_) ? rgb_.get() : nullptr), &*state_);
}

std::unique_ptr<CandidateAgent> MakeCandidateAgent(const CandidateAgentConfig& config,
                                                   const LearnedAgentModels& encoders,
                                                   std::unique_ptr<CandidatePolicy> policy,
                                                   const HeatmapPredictorFactory& inner) {
  return std::make_unique<CandidateAgent>(config, std::move(policy),
                                          LearnedWaypointSource(encoders, inner)());
}

}  // namespace safevln
