#include "safevln/agent/candidate_teacher.h"

#include <cmath>
#include <limits>

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

void CandidateTeacherConfig::Validate() const {
  if (!(stop_distance_m >= 0.0f)) throw ConfigError("teacher.stop_distance_m", "must be >= 0");
}

AgentState SimulateLeg(const Simulator& sim, const AgentState& start, const Vec3f& target,
                       const ControllerConfig& controller) {
  AgentState s = start;
  const float d = PlanarDistance(start.position, target);
  if (d > 1e-4f) {
    const float rel =
        static_cast<float>(WrapAngle(YawTowards(start.position, target) - start.Yaw()));
    for (Action a : TurnActions(rel, controller.turn_deg)) s = sim.Peek(s, a).state;
  }
  // As PathController: floor(d / step) forward steps, planned at the start of the leg.
  const int forward = static_cast<int>(std::floor(d / controller.step_m + 1e-4f));
  for (int i = 0; i < forward; ++i) s = sim.Peek(s, Action::kMoveForward).state;
  return s;
}

int CandidateTeacherLabel(const Simulator& sim, const Vec3f& goal, const DecisionObservation& obs,
                          const CandidateTeacherConfig& config) {
  const NavMesh& nav = sim.navmesh();
  const float here = nav.GeodesicDistance(obs.position, goal);
  if (obs.candidates.empty() || (std::isfinite(here) && here < config.stop_distance_m)) return 0;
  AgentState start = sim.state();
  start.position = obs.position;
  int best = -1;
  bool best_reachable = false;
  float best_distance = std::numeric_limits<float>::infinity();
  for (size_t k = 0; k < obs.candidates.size(); ++k) {
    const Vec3f end = SimulateLeg(sim, start, obs.candidates[k].position).position;
    const float g = nav.GeodesicDistance(end, goal);
    const bool reachable = std::isfinite(g);
    const float d = reachable ? g : (end - goal).norm();
    if (best < 0 || (reachable && !best_reachable) ||
        (reachable == best_reachable && d < best_distance)) {
      best = static_cast<int>(k);
      best_reachable = reachable;
      best_distance = d;
    }
  }
  return best + 1;
}

CandidateTeacher::CandidateTeacher(const CandidateTeacherConfig& config) : config_(config) {
  config_.Validate();
}

void CandidateTeacher::Reset(const Simulator& sim, const Episode& episode) {
  SAFEVLN_CHECK(!episode.goals.empty());
  sim_ = &sim;
  goal_ = episode.goals.front().position;
}

std::vector<float> CandidateTeacher::Score(const DecisionObservation& obs) {
  SAFEVLN_CHECK(sim_ != nullptr);
  std::vector<float> logits(obs.candidates.size() + 1, 0.0f);
  logits[CandidateTeacherLabel(*sim_, goal_, obs, config_)] = 1.0f;
  return logits;
}

}  // namespace safevln
