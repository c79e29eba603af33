// The privileged teacher of the candidate agents (references.md section 10): STOP when the
// geodesic to the goal is below 1.5 m, else the candidate whose execution ends nearest the
// goal by geodesic. The execution is simulated exactly as the agent would walk it
// (Simulator::Peek: the controller's turns, then floor(d / step) forward steps with the
// simulator's sliding), without dynamic obstacles placed later. Candidates whose end has no
// path to the goal rank after the others, by straight-line distance.
#pragma once

#include <string>
#include <vector>

#include "safevln/agent/candidate_agent.h"

namespace safevln {

struct CandidateTeacherConfig {
  float stop_distance_m = 1.5f;
  void Validate() const;  // throws ConfigError
};

// Where walking to `target` from `start` ends: the controller's rotate-then-forward leg.
AgentState SimulateLeg(const Simulator& sim, const AgentState& start, const Vec3f& target,
                       const ControllerConfig& controller = CandidateAgentConfig::NoTryout());

// The teacher's label for an observation: 0 = STOP, k + 1 = candidate k.
int CandidateTeacherLabel(const Simulator& sim, const Vec3f& goal,
                          const DecisionObservation& observation,
                          const CandidateTeacherConfig& config = {});

class CandidateTeacher : public CandidatePolicy {
 public:
  explicit CandidateTeacher(const CandidateTeacherConfig& config = {});
  void Reset(const Simulator& sim, const Episode& episode) override;
  // The label gets logit 1, every other entry 0.
  std::vector<float> Score(const DecisionObservation& observation) override;
  std::string Name() const override { return "teacher"; }

 private:
  CandidateTeacherConfig config_;
  const Simulator* sim_ = nullptr;
  Vec3f goal_ = Vec3f::Zero();
};

}  // namespace safevln
