// The torch half's TorchBackend (libsafevln_nn_torch.so only). Each member is defined in the
// file of what it makes: waypoint_net.cc, waypoint_train.cc, planner_net.cc, planner_train.cc,
// candidate_policy_net.cc, candidate_policy_train.cc, rgb_encoder.cc; torch_backend_impl.cc exports
// it.
#pragma once

#include "torch_backend.h"

namespace safevln {

class TorchBackendImpl final : public TorchBackend {
 public:
  void SetThreads(int threads) const override;

  std::unique_ptr<WaypointPredictor::Impl> CreateWaypointPredictor(
      const WaypointModelConfig& config, uint64_t seed) const override;
  std::unique_ptr<WaypointPredictor::Impl> LoadWaypointPredictor(
      const std::string& path) const override;
  std::unique_ptr<PlannerModel::Impl> CreatePlannerModel(const PlannerModelConfig& config,
                                                         uint64_t seed) const override;
  std::unique_ptr<PlannerModel::Impl> LoadPlannerModel(const std::string& path) const override;
  std::unique_ptr<RgbEncoder::Impl> CreateRgbEncoder(const RgbEncoderConfig& config,
                                                     uint64_t seed) const override;
  std::unique_ptr<RgbEncoder::Impl> LoadRgbEncoder(const std::string& path) const override;
  std::unique_ptr<PlannerTrainer::Impl> CreatePlannerTrainer(
      PlannerModel* model, const PlannerOptimConfig& config) const override;
  std::unique_ptr<CandidatePolicyModel::Impl> CreateCandidatePolicy(
      const CandidatePolicyConfig& config, uint64_t seed) const override;
  std::unique_ptr<CandidatePolicyModel::Impl> LoadCandidatePolicy(
      const std::string& path) const override;
  std::unique_ptr<CandidatePolicyTrainer::Impl> CreateCandidatePolicyTrainer(
      CandidatePolicyModel* model, const CandidatePolicyOptimConfig& config) const override;

  double HeatmapLossOf(const PolarGrid& logits, const PolarGrid& target,
                       WaypointLoss loss) const override;
  WaypointTrainResult TrainWaypointPredictor(const WaypointDataset& train,
                                             const WaypointDataset& val,
                                             const WaypointTrainConfig& config,
                                             const WaypointValidator& validate) const override;
  nlohmann::json TrainRgbEncoder(RgbEncoder* encoder, const std::vector<RgbLabelSample>& train,
                                 const std::vector<RgbLabelSample>& val,
                                 const RgbTrainConfig& config) const override;
  nlohmann::json EvaluateRgbEncoder(const RgbEncoder& encoder,
                                    const std::vector<RgbLabelSample>& samples) const override;
};

}  // namespace safevln
