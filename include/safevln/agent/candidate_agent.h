// The CWP-style environment (references.md sections 10 and 11): every decision the agent
// observes the panorama, proposes at most 5 candidate waypoints (heatmap predictor, then the
// safety layer: occupancy-mask fusion when the mask is on, ETPNav's NMS), a policy scores
// [STOP; candidates], and the agent turns toward the chosen candidate and walks
// int(d / 0.25) forward steps (rotate-then-forward controller, sliding on, no tryout). No
// graph, no backtracking; at most max_decisions decisions, then STOP.
//
// Safe-VLN plugs in without retraining the policy: with the mask on the candidates come from
// the fused heatmap; with re-selection on a stall on the way (safety/stall_detector.h) sends the
// agent to the next best candidate of the same step's scores, never one that already failed in
// this step (at most 3 times, then it decides again where it stands). Dynamic obstacles follow
// the ETPNav agent's protocol (dynamic_obstacles.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "safevln/agent/controller.h"
#include "safevln/agent/dynamic_obstacles.h"
#include "safevln/agent/navigation_agent.h"
#include "safevln/agent/occupancy_sensor.h"
#include "safevln/agent/safe_vln_mode.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/safety/safety_layer.h"
#include "safevln/safety/waypoint_collision_rate.h"

namespace safevln {

struct CandidateAgentConfig {
  SafeVlnMode safe_vln = SafeVlnMode::kOff;
  int max_decisions = 20;  // CWP's episode limit
  // Waypoints, stall rule and re-selection limit; use_mask / reselect come from safe_vln.
  SafetyLayerConfig safety;
  OccupancySensorConfig occupancy;
  bool track_occupancy = true;  // compute M every decision, so p_o is reported in every mode
  ControllerConfig controller = NoTryout();
  DynamicObstacleConfig dynamic;
  void Validate() const;  // throws ConfigError

  static ControllerConfig NoTryout() {
    ControllerConfig c;
    c.tryout = TryoutMode::kOff;
    return c;
  }
};

// What a policy sees at one decision.
struct DecisionObservation {
  int step = 0;  // 0-based decision index
  Vec3f position = Vec3f::Zero();
  float yaw_rad = 0.0f;
  float heading_rad = 0.0f;                   // yaw relative to the episode's start yaw (CCW)
  std::vector<WaypointCandidate> candidates;  // world frame
  std::vector<std::vector<float>> candidate_features;  // view embedding of each candidate
  std::vector<std::vector<float>> view_embeddings;     // every panorama view
  const Panorama* panorama = nullptr;                  // valid during Score() only
  const PanoramaConfig* rig = nullptr;
};

class CandidatePolicy {
 public:
  virtual ~CandidatePolicy() = default;
  // Once per episode after the simulator was reset; learned policies must not look at the
  // goal, the teacher does.
  virtual void Reset(const Simulator& sim, const Episode& episode) {}
  // One logit per [STOP; candidates]; the agent takes the argmax (ties: the lower index).
  virtual std::vector<float> Score(const DecisionObservation& observation) = 0;
  virtual std::string Name() const = 0;
};

class CandidateAgent : public NavigationAgent {
 public:
  CandidateAgent(const CandidateAgentConfig& config, std::unique_ptr<CandidatePolicy> policy,
                 std::unique_ptr<HeatmapPredictor> predictor);

  void Reset(Simulator& sim, const EpisodeContext& context) override;
  Action Act(Simulator& sim) override;
  // waypoint_collision, occupied_proportion (when tracked), reselections, stalls,
  // planning_steps, decision_ms_median, sensor_ms_median, navigation_collisions, the dynamic
  // statistics (AddDynamicStats), and the strings safe_vln, planner, waypoints.
  nlohmann::json EpisodeStats() const override;
  std::string LastActEvent() const override { return last_event_; }

  const CandidateAgentConfig& config() const { return config_; }
  int decisions() const { return decisions_; }

 private:
  enum class Mode { kDecide, kTravel, kStopping };
  Action ChooseAction(Simulator& sim);
  void Decide(Simulator& sim);
  void GoTo(Simulator& sim, int candidate);
  // The feedback of the last forward step; true when the travel plan changed.
  bool HandleFeedback(Simulator& sim);
  void Follow(Simulator& sim, LegAction action);

  CandidateAgentConfig config_;
  std::unique_ptr<CandidatePolicy> policy_;
  std::unique_ptr<HeatmapPredictor> predictor_;
  std::unique_ptr<OccupancySensor> occupancy_;
  SafetyLayer safety_;
  PathController controller_;
  DynamicObstacleInjector dynamic_;
  Rng tryout_rng_, dynamic_rng_;

  Vec3f goal_ = Vec3f::Zero();
  float start_yaw_ = 0.0f;
  Mode mode_ = Mode::kDecide;
  std::vector<WaypointCandidate> candidates_;  // of the current decision
  bool logical_block_ = false;                 // the current target fails logically on its last leg

  int decisions_ = 0, nav_collisions_ = 0;
  WaypointCollisionRateMeter wc_;
  std::vector<double> decision_ms_, sensor_ms_;
  std::string last_event_;
};

}  // namespace safevln
