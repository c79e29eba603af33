// The learned CWP-style policy plugged into the candidate agent (nn module behind torch-free
// headers): the instruction is encoded once in Reset(), every decision turns the observation
// into a CandidateStepSample (the candidates' view features [depth embedding, RGB features],
// their geometry, the heading) and advances the recurrent state.
//
// Model directory (models/cwp/): policy.ckpt, rgb_encoder.ckpt and depth_encoder.ckpt (the view
// encoders, the same files as the ETPNav-style agent's), vocab.json and manifest.json.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "safevln/agent/candidate_agent.h"
#include "safevln/agent/learned_planner.h"
#include "safevln/nn/candidate_policy_model.h"

namespace safevln {

constexpr const char* kCandidatePolicyFile = "policy.ckpt";

struct CandidateAgentModels {
  std::shared_ptr<const CandidatePolicyModel> policy;  // null while collecting the first round
  LearnedAgentModels encoders;                         // rgb, depth, manifest, vocab
};

// Loads <dir>/{policy,rgb_encoder,depth_encoder}.ckpt (+ manifest.json, vocab.json). Throws
// InputError naming a missing or bad file, or a policy whose feature size does not match the
// encoders.
CandidateAgentModels LoadCandidateAgentModels(const std::string& dir);
// DefaultModelDir(agent, ...) for agent cwp or gridmm (the same files).
std::string DefaultCandidateModelDir(const std::string& agent);
// Whether the policy reads the grid memory (architecture gridmm).
bool UsesGridMemory(const CandidatePolicyModel& policy);

// The policy's view of one decision (label unset). With `patches` (the GridMM-style policy)
// also the grid-memory inputs: the RGB encoder's patch features of every view, each placed in
// the world at the median depth of its image column's middle third (no-hit pixels ignored; a
// column without hits gives no patch), the pose and the mean view feature.
CandidateStepSample CandidateStepFromObservation(const DecisionObservation& observation,
                                                 const RgbEncoder* patches = nullptr);

// World (x, z) of the patch at column `column` of `columns` of depth view `view`: the median
// depth of the column's middle third of rows, laterally offset by x_ndc * z * tan(hfov / 2);
// nullopt when the column has no hit.
std::optional<std::array<float, 2>> PatchPosition(const DecisionObservation& observation, int view,
                                                  int column, int columns);

class LearnedCandidatePolicy : public CandidatePolicy {
 public:
  // `rgb`: the encoder whose patch features a gridmm policy reads (unused by cwp, and then
  // may be null); always the agent's own encoder, so no caller can forget it.
  LearnedCandidatePolicy(std::shared_ptr<const CandidatePolicyModel> model,
                         std::shared_ptr<const RgbEncoder> rgb);
  void Reset(const Simulator& sim, const Episode& episode) override;
  std::vector<float> Score(const DecisionObservation& observation) override;
  std::string Name() const override { return "learned"; }

 private:
  std::shared_ptr<const CandidatePolicyModel> model_;
  std::shared_ptr<const RgbEncoder> rgb_;
  std::optional<CandidatePolicyState> state_;
};

// The candidate agent with `policy` and the encoders' view features around `inner` (default:
// the geometric waypoint source). Call ConfigureSimForLearnedAgent on the simulator config.
std::unique_ptr<CandidateAgent> MakeCandidateAgent(const CandidateAgentConfig& config,
                                                   const LearnedAgentModels& encoders,
                                                   std::unique_ptr<CandidatePolicy> policy,
                                                   const HeatmapPredictorFactory& inner = {});

}  // namespace safevln
