// The learned planner adapter and the view-feature waypoint source.
#include "safevln/agent/learned_planner.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"

namespace safevln {

int LearnedAgentModels::view_feature_dim() const {
  SAFEVLN_CHECK(rgb && depth);
  return depth->embedding_dim() + rgb->feature_dim();
}

std::vector<std::shared_ptr<const PlannerModel>> LearnedAgentModels::planners() const {
  std::vector<std::shared_ptr<const PlannerModel>> all;
  if (planner) all.push_back(planner);
  all.insert(all.end(), ensemble.begin(), ensemble.end());
  return all;
}

std::string EnsemblePlannerFile(int k) {
  SAFEVLN_CHECK(k >= 2);
  return "planner_" + std::to_string(k) + ".ckpt";
}

bool LearnedAgentModelsExist(const std::string& dir) {
  return FileExists(dir + "/" + kPlannerFile) && FileExists(dir + "/" + kRgbEncoderFile) &&
         FileExists(dir + "/" + kDepthEncoderFile);
}

namespace {

std::shared_ptr<const PlannerModel> LoadMatchingPlanner(const std::string& path,
                                                        int view_feature_dim) {
  auto p = std::make_shared<const PlannerModel>(PlannerModel::Load(path));
  if (p->config().embedding_dim != view_feature_dim) {
    ThrowInput(path, "embedding_dim",
               "planner expects " + std::to_string(p->config().embedding_dim) +
                   " floats per node, the encoders give " + std::to_string(view_feature_dim));
  }
  return p;
}

}  // namespace

LearnedAgentModels LoadViewEncoders(const std::string& dir, const std::string& how_to_train) {
  for (const char* f : {kRgbEncoderFile, kDepthEncoderFile}) {
    if (!FileExists(dir + "/" + f))
      ThrowInput(dir + "/" + f, "model", "file not found; " + how_to_train);
  }
  LearnedAgentModels m;
  m.depth = std::make_shared<const WaypointPredictor>(
      WaypointPredictor::Load(dir + "/" + kDepthEncoderFile));
  if (m.depth->embedding_dim() <= 0) {
    ThrowInput(dir + "/" + kDepthEncoderFile, "encode", "the depth model has no depth encoder");
  }
  m.rgb = std::make_shared<const RgbEncoder>(RgbEncoder::Load(dir + "/" + kRgbEncoderFile));
  if (FileExists(dir + "/manifest.json")) m.manifest = ReadJsonFile(dir + "/manifest.json");
  if (FileExists(dir + "/" + kVocabFile)) m.vocab = ReadEpisodes(dir + "/" + kVocabFile).vocab;
  return m;
}

LearnedAgentModels LoadLearnedAgentModels(const std::string& dir) {
  const std::string how = "train with `safevln train agent`";
  if (!FileExists(dir + "/" + kPlannerFile)) {
    ThrowInput(dir + "/" + kPlannerFile, "model", "file not found; " + how);
  }
  LearnedAgentModels m = LoadViewEncoders(dir, how);
  m.planner = LoadMatchingPlanner(dir + "/" + kPlannerFile, m.view_feature_dim());
  for (int k = 2; FileExists(dir + "/" + EnsemblePlannerFile(k)); ++k) {
    m.ensemble.push_back(
        LoadMatchingPlanner(dir + "/" + EnsemblePlannerFile(k), m.view_feature_dim()));
  }
  return m;
}

std::string DefaultModelDir(const std::string& name, const std::vector<std::string>& files) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SAFEVLN_MODELS"); env && *env) {
    candidates.push_back(std::string(env) + "/" + name);
  }
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    const std::string exe(buf, static_cast<size_t>(n));
    const std::string d = exe.substr(0, exe.find_last_of('/'));
    candidates.push_back(d + "/../../models/" + name);
    candidates.push_back(d + "/../models/" + name);
  }
  candidates.push_back("models/" + name);
  for (const auto& c : candidates) {
    if (std::all_of(files.begin(), files.end(),
                    [&](const std::string& f) { return FileExists(c + "/" + f); })) {
      return c;
    }
  }
  return candidates.front();
}

std::string DefaultAgentModelDir() {
  return DefaultModelDir("agent", {kPlannerFile, kRgbEncoderFile, kDepthEncoderFile});
}

void ConfigureSimForLearnedAgent(const LearnedAgentModels& models, SimConfig* sim) {
  SAFEVLN_CHECK(models.rgb && models.depth);
  sim->panorama.modalities |= kModalityDepth | kModalityRgb;
  sim->panorama.rgb_resolution = models.rgb->input_resolution();
  sim->panorama.depth_resolution = models.depth->input_resolution();
}

std::vector<std::vector<float>> ComputeViewFeatures(const LearnedAgentModels& models,
                                                    const Panorama& panorama) {
  SAFEVLN_CHECK(models.rgb && models.depth);
  SAFEVLN_CHECK(!panorama.rgb.empty() && panorama.rgb.size() == panorama.depth.size());
  std::vector<std::vector<float>> depth = models.depth->EncodeDepth(panorama.depth);
  const std::vector<std::vector<float>> rgb = models.rgb->Encode(panorama.rgb);
  SAFEVLN_CHECK(depth.size() == rgb.size());
  for (size_t i = 0; i < depth.size(); ++i)
    depth[i].insert(depth[i].end(), rgb[i].begin(), rgb[i].end());
  return depth;
}

ViewFeaturePredictor::ViewFeaturePredictor(std::unique_ptr<HeatmapPredictor> inner,
                                           LearnedAgentModels models)
    : inner_(std::move(inner)), models_(std::move(models)) {
  SAFEVLN_CHECK(inner_ && models_.rgb && models_.depth);
}

HeatmapPrediction ViewFeaturePredictor::Predict(const Panorama& panorama,
                                                const PanoramaConfig& rig) {
  HeatmapPrediction p = inner_->Predict(panorama, rig);
  p.view_embeddings = ComputeViewFeatures(models_, panorama);
  return p;
}

PlannerSample PlannerSampleFromInput(const PlannerInput& input) {
  SAFEVLN_CHECK(input.graph != nullptr);
  PlannerSample s;
  const size_t n = input.nodes.size();
  s.node_embeddings.resize(n);
  s.position_features.resize(n);
  s.step_ids.resize(n);
  s.selectable.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const PlannerNode& node = input.nodes[i];
    if (node.graph_id >= 0) s.node_embeddings[i] = input.graph->node(node.graph_id).embedding;
    s.position_features[i] = node.position_features;
    s.step_ids[i] = node.step_id;
    s.selectable[i] = node.selectable ? 1 : 0;
  }
  s.pair_distances = input.pair_distances;
  if (input.instruction_tokens) s.tokens = *input.instruction_tokens;
  return s;
}

std::vector<float> AverageLogProbabilities(const std::vector<std::vector<float>>& member_logits) {
  SAFEVLN_CHECK(!member_logits.empty());
  const size_t n = member_logits.front().size();
  std::vector<float> mean(n, kMaskedLogit);
  std::vector<double> sum(n, 0.0);
  for (const std::vector<float>& logits : member_logits) {
    SAFEVLN_CHECK(logits.size() == n);
    double max_logit = -std::numeric_limits<double>::infinity();
    for (float l : logits) {
      if (l > kMaskedLogit) max_logit = std::max(max_logit, static_cast<double>(l));
    }
    double z = 0.0;
    for (float l : logits) {
      if (l > kMaskedLogit) z += std::exp(l - max_logit);
    }
    const double log_z = max_logit + std::log(z);
    for (size_t i = 0; i < n; ++i) {
      if (logits[i] > kMaskedLogit) sum[i] += logits[i] - log_z;
    }
  }
  const double members = static_cast<double>(member_logits.size());
  for (size_t i = 0; i < n; ++i) {
    if (member_logits.front()[i] > kMaskedLogit) mean[i] = static_cast<float>(sum[i] / members);
  }
  return mean;
}

LearnedPlanner::LearnedPlanner(std::shared_ptr<const PlannerModel> model)
    : LearnedPlanner(std::vector<std::shared_ptr<const PlannerModel>>{std::move(model)}) {}

LearnedPlanner::LearnedPlanner(std::vector<std::shared_ptr<const PlannerModel>> members)
    : members_(std::move(members)) {
  SAFEVLN_CHECK(!members_.empty());
  for (const auto& m : members_) SAFEVLN_CHECK(m != nullptr);
}

void LearnedPlanner::Reset(const Simulator&, const Episode& episode) {
  texts_.clear();
  for (const auto& m : members_) {
    texts_.push_back(m->EncodeInstruction(episode.instruction.instruction_tokens));
  }
}

std::vector<float> LearnedPlanner::Score(const PlannerInput& input) {
  const PlannerSample s = PlannerSampleFromInput(input);
  std::vector<std::vector<float>> logits;
  for (size_t k = 0; k < members_.size(); ++k) {
    logits.push_back(texts_.empty() ? members_[k]->Score(s) : members_[k]->Score(s, texts_[k]));
  }
  if (logits.size() == 1) return logits.front();
  return AverageLogProbabilities(logits);
}

HeatmapPredictorFactory LearnedWaypointSource(const LearnedAgentModels& models,
                                              const HeatmapPredictorFactory& inner) {
  return [models, inner]() -> std::unique_ptr<HeatmapPredictor> {
    std::unique_ptr<HeatmapPredictor> base =
        inner ? inner() : std::make_unique<GeometricHeatmapPredictor>();
    return std::make_unique<ViewFeaturePredictor>(std::move(base), models);
  };
}

std::unique_ptr<EtpNavAgent> MakeLearnedEtpNavAgent(const EtpNavConfig& config,
                                                    const LearnedAgentModels& models,
                                                    const HeatmapPredictorFactory& inner) {
  SAFEVLN_CHECK(models.planner != nullptr);
  auto planners = models.planners();
  return MakeEtpNavAgent(
      config, [planners] { return std::make_unique<LearnedPlanner>(planners); },
      LearnedWaypointSource(models, inner));
}

}  // namespace safevln
