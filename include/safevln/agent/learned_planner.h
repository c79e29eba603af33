// The learned planner plugged into the ETPNav agent (nn module behind torch-free headers):
//   - ViewFeaturePredictor wraps any HeatmapPredictor and replaces its view embeddings with the
//     learned view features [depth encoder embedding (the waypoint predictor's CNN), RGB encoder
//     features], so the graph's node embeddings (visited: mean over the 12 views, ghosts: the
//     view facing them) are what the planner was trained on;
//   - LearnedPlanner implements Planner: the instruction is encoded once in Reset(), Score()
//     turns the PlannerInput into a PlannerSample and runs the graph transformer. With several
//     planners (an ensemble on the same encoders) it returns the mean of their log-softmax
//     scores over the selectable nodes; one planner's raw logits pass through unchanged.
// Model directory (models/agent/): planner.ckpt, optional ensemble members planner_2.ckpt,
// planner_3.ckpt, ... (contiguous), rgb_encoder.ckpt (or a TorchScript module),
// depth_encoder.ckpt (a waypoint predictor checkpoint; only its depth CNN is used) and
// manifest.json.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "safevln/agent/etpnav_agent.h"
#include "safevln/agent/planner.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/data/vocab.h"
#include "safevln/nn/planner_model.h"
#include "safevln/nn/rgb_encoder.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {

struct LearnedAgentModels {
  std::shared_ptr<const PlannerModel> planner;  // null while collecting the first round
  // More planners on the same view features (planner_2.ckpt, ...); scored with `planner`.
  std::vector<std::shared_ptr<const PlannerModel>> ensemble;
  std::shared_ptr<const RgbEncoder> rgb;
  std::shared_ptr<const WaypointPredictor> depth;
  nlohmann::json manifest;  // {} when not loaded from a directory
  // The instruction vocabulary the planners were trained on (vocab.json); empty when the
  // directory has none (models exported before it was recorded).
  std::optional<Vocab> vocab;
  // Size of one view feature: depth embedding + RGB features.
  int view_feature_dim() const;
  // planner followed by the ensemble members.
  std::vector<std::shared_ptr<const PlannerModel>> planners() const;
};

constexpr const char* kPlannerFile = "planner.ckpt";
constexpr const char* kRgbEncoderFile = "rgb_encoder.ckpt";
constexpr const char* kDepthEncoderFile = "depth_encoder.ckpt";
// The training vocabulary: an R2R-CE episode file with no episodes, only its instruction_vocab.
constexpr const char* kVocabFile = "vocab.json";
// File of ensemble member k >= 2: planner_<k>.ckpt.
std::string EnsemblePlannerFile(int k);

// Loads <dir>/{planner,rgb_encoder,depth_encoder}.ckpt, planner_2.ckpt ... while they exist,
// and manifest.json when present. Throws InputError naming a missing or bad file, or a planner
// whose embedding size does not match the encoders.
LearnedAgentModels LoadLearnedAgentModels(const std::string& dir);
// Only the view encoders (rgb_encoder.ckpt, depth_encoder.ckpt) and manifest.json / vocab.json
// when present; a missing encoder is an InputError whose message ends in `how_to_train`.
LearnedAgentModels LoadViewEncoders(const std::string& dir, const std::string& how_to_train);
bool LearnedAgentModelsExist(const std::string& dir);
// First existing of $SAFEVLN_MODELS/agent, <exe dir>/../../models/agent, <exe dir>/../models/
// agent, ./models/agent (the first candidate when none exists).
std::string DefaultAgentModelDir();
// The same search for models/<name> holding every one of `files`.
std::string DefaultModelDir(const std::string& name, const std::vector<std::string>& files);

// The renderer settings the encoders expect: RGB on at the RGB encoder's resolution, depth at
// the depth encoder's resolution.
void ConfigureSimForLearnedAgent(const LearnedAgentModels& models, SimConfig* sim);

// Per panorama view: [depth embedding, RGB features]. Needs depth and RGB views.
std::vector<std::vector<float>> ComputeViewFeatures(const LearnedAgentModels& models,
                                                    const Panorama& panorama);

class ViewFeaturePredictor : public HeatmapPredictor {
 public:
  ViewFeaturePredictor(std::unique_ptr<HeatmapPredictor> inner, LearnedAgentModels models);
  HeatmapPrediction Predict(const Panorama& panorama, const PanoramaConfig& rig) override;
  std::string Name() const override { return inner_->Name(); }

 private:
  std::unique_ptr<HeatmapPredictor> inner_;
  LearnedAgentModels models_;
};

// The planner's view of one planning step (labels unset).
PlannerSample PlannerSampleFromInput(const PlannerInput& input);

// Mean over members of log_softmax(logits) restricted to the selectable entries (others stay
// kMaskedLogit). Every member must give the same number of logits.
std::vector<float> AverageLogProbabilities(const std::vector<std::vector<float>>& member_logits);

class LearnedPlanner : public Planner {
 public:
  explicit LearnedPlanner(std::shared_ptr<const PlannerModel> model);
  explicit LearnedPlanner(std::vector<std::shared_ptr<const PlannerModel>> members);
  void Reset(const Simulator& sim, const Episode& episode) override;
  std::vector<float> Score(const PlannerInput& input) override;
  std::string Name() const override { return "learned"; }

 private:
  std::vector<std::shared_ptr<const PlannerModel>> members_;
  std::vector<EncodedInstruction> texts_;  // one per member, after Reset()
};

// The learned agent's waypoint source: `inner` (default: the geometric one) whose view
// embeddings are replaced by the encoders' view features.
HeatmapPredictorFactory LearnedWaypointSource(const LearnedAgentModels& models,
                                              const HeatmapPredictorFactory& inner = {});

// The ETPNav agent with the learned planner and view features around `inner` (default: the
// geometric waypoint source). Call ConfigureSimForLearnedAgent on the simulator config.
std::unique_ptr<EtpNavAgent> MakeLearnedEtpNavAgent(const EtpNavConfig& config,
                                                    const LearnedAgentModels& models,
                                                    const HeatmapPredictorFactory& inner = {});

}  // namespace safevln
