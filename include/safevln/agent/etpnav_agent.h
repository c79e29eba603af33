// The ETPNav-style agent with Safe-VLN's additions, composed from the non-learned parts:
// waypoint source (heatmap predictor + optional occupancy-mask fusion + NMS), topological
// graph, planner (teacher or learned), re-selection navigator, rotate-then-forward controller
// with Tryout, and the dynamic-obstacle protocol.
//
// One planning step ("decision"): observe the panorama at the current pose, compute the
// LiDAR occupancy mask M when it is fused or tracked, propose candidates (H* = norm(H +
// delta M) when the mask is on), localise the pose in the graph and add the candidates,
// score STOP + ghosts with the planner, record the stop probability of the current node, and
// act: STOP -> walk back to the visited node with the highest stop probability (ties: the most
// recently scored) and stop; a ghost -> walk the graph path to its nearest front node and on
// to the ghost. After the travel the ghost is deleted (ETPNav). After max_planning_steps the
// agent stops the same way as for STOP.
//
// Re-selection (safe_vln reselect/full), ReselectTrigger::kStall: a stall on the way blocks the
// (ghost, front node) pair (reselection.h rules 1-4), a logical dynamic failure the ghost; either
// sends the agent to the next best unblocked ghost of the same scores (at most
// max_per_planning_step times, then a new planning step). Rule 5 (off by default) first tries a JPS
// detour past a stall on the leg into the ghost. Without re-selection a stall is ignored (the
// controller keeps going) and a logical failure blocks the ghost and ends the planning step.
// ReselectTrigger::kTrapped (the released code): only a Tryout without a moving probe sends
// the agent on, and the ghost is deleted instead of blocked (reselection.h).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safevln/agent/controller.h"
#include "safevln/agent/dynamic_obstacles.h"
#include "safevln/agent/jps_navigator.h"
#include "safevln/agent/navigation_agent.h"
#include "safevln/agent/occupancy_sensor.h"
#include "safevln/agent/planner.h"
#include "safevln/agent/reselection.h"
#include "safevln/agent/safe_vln_mode.h"
#include "safevln/agent/topo_graph.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/safety/waypoint_collision_rate.h"

namespace safevln {

// Low-level controller that walks the legs: ETPNav's rotate-then-forward (kStraight) or the
// "ETPNav w/ JPS" baseline (kJps): every few steps the depth panorama is rendered, the 50 x 50
// egocentric grid built and JPS planned toward the leg target (controller.h local-planner
// mode). The JPS time (render + grid + search) counts toward the decision time of the
// planning step that chose the leg.
enum class LowLevelController { kStraight, kJps };
const char* LowLevelControllerName(LowLevelController c);
std::optional<LowLevelController> ParseLowLevelController(const std::string& s);

struct EtpNavConfig {
  SafeVlnMode safe_vln = SafeVlnMode::kOff;
  int max_planning_steps = 15;
  TopoGraphConfig graph;
  WaypointConfig waypoints;
  OccupancySensorConfig occupancy;
  // Compute M every step even when it is not fused, so p_o is reported for every mode (its
  // cost is not part of decision_ms then).
  bool track_occupancy = true;
  ControllerConfig controller;
  LowLevelController low_level = LowLevelController::kStraight;
  JpsNavigatorConfig jps;  // kJps: grid, lookahead_m, max_forward_per_decision, goal_radius_m
  ReselectionConfig reselection;
  DynamicObstacleConfig dynamic;
  void Validate() const;  // throws ConfigError
};

using PlannerFactory = std::function<std::unique_ptr<Planner>()>;

// What happened in one planning step (for tests, visualisation and debugging).
struct DecisionRecord {
  int planning_step = 0;
  int action_index = 0;  // simulator actions taken before this decision
  Vec3f position = Vec3f::Zero();
  float yaw_rad = 0.0f;
  int current_node = -1;
  std::vector<WaypointCandidate> candidates;
  double waypoint_collision = 0.0;  // fraction of candidates not navigable
  std::optional<double> occupied_proportion;
  bool stop = false;
  std::vector<int> targets;  // ghost ids travelled to, in order (re-selections append)
  std::vector<int> blocked;  // ghost ids blocked during this step
  int dynamic_events = 0;
  double decision_ms = 0.0;
};

class EtpNavAgent : public NavigationAgent {
 public:
  EtpNavAgent(const EtpNavConfig& config, std::unique_ptr<Planner> planner,
              std::unique_ptr<HeatmapPredictor> predictor);

  void Reset(Simulator& sim, const EpisodeContext& context) override;
  Action Act(Simulator& sim) override;
  // waypoint_collision, occupied_proportion (when tracked), reselections, dynamic_events,
  // planning_steps, decision_ms_median, sensor_ms_median, tryouts, trapped (tryouts without a
  // moving probe), consumed_waypoints (trapped trigger only), stalls, detours and detours_reached
  // (rule 5 on only), blocked_waypoints, navigation_collisions, dynamic_probability (0 when off),
  // and the strings safe_vln, planner, waypoints, dynamic_mode.
  nlohmann::json EpisodeStats() const override;
  std::string LastActEvent() const override { return last_event_; }

  const TopoGraph& graph() const { return graph_; }
  const std::vector<DecisionRecord>& decisions() const { return decisions_; }
  const DynamicObstacleInjector& dynamic() const { return dynamic_; }
  const EtpNavConfig& config() const { return config_; }
  int reselections() const { return reselections_; }

 private:
  enum class Mode { kDecide, kTravel, kStopping };
  // Act() without the event bookkeeping.
  Action ChooseAction(Simulator& sim);
  // The counters LastActEvent() compares before and after one Act().
  struct EventCounts {
    int stalls, reselections, planning_steps, dynamic_events, tryouts;
  };
  EventCounts CountEvents() const;
  void Decide(Simulator& sim);
  void GoToGhost(Simulator& sim, int ghost_id);
  void StartStopReturn();
  // Handles the feedback of the last action; true when the travel plan was changed.
  bool HandleFeedback(Simulator& sim);
  // `stall`: the controller stalled (blocks the ghost for its front node only, when
  // reselection.block_pairs); else a logical dynamic failure (blocks it for every route).
  void OnWaypointFailed(Simulator& sim, bool stall);
  // Rule 3 of reselection.h: re-scores with the per-front blocks dropped when only STOP is
  // selectable; returns the new ranking (or `ranked` unchanged).
  std::vector<int> FallBackToBlocked(const Vec3f& position, float yaw, std::vector<int> ranked);
  void FinishTravel(Simulator& sim);
  // Rule 5 of reselection.h after a stall on the last leg; false when it does not apply.
  // (The JPS render goes through jps_sim_, which Act() set to `sim`.)
  bool StartDetour(const Simulator& sim);
  bool DetourOn() const;          // rule 5 configured and re-selection on
  bool TrappedTriggerOn() const;  // re-selection on with ReselectTrigger::kTrapped
  // A local-planner leg of the JPS planner with this arrival radius and action budget.
  LocalPlannerConfig JpsLegConfig(float goal_radius_m, int max_actions) const;
  std::vector<Vec3f> LegsTo(int node_id, const Vec3f& position) const;
  // The depth panorama the JPS grid is built from, rendered at `now` (into jps_pano_).
  const std::vector<ImageF>& JpsDepth(const AgentState& now);
  // Rule 5: the egocentric depth grid has a path to `target` itself (not to a substitute).
  bool FreePathTo(const AgentState& now, const Vec3f& target);
  // kJps and detours: the aim point toward `target` from the JPS plan on the egocentric grid.
  std::optional<Vec2f> JpsAim(const AgentState& now, const Vec3f& target, int free_cells = 0);

  EtpNavConfig config_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<HeatmapPredictor> predictor_;
  std::unique_ptr<OccupancySensor> occupancy_;
  TopoGraph graph_;
  PathController controller_;
  StallDetector stall_;
  DynamicObstacleInjector dynamic_;
  std::unique_ptr<JpsLocalPlanner> jps_;
  Simulator* jps_sim_ = nullptr;  // the simulator of the running episode (kJps, detours)
  Panorama jps_pano_;
  double jps_ms_ = 0.0;  // JPS time since the last decision
  Rng tryout_rng_, dynamic_rng_;

  const Episode* episode_ = nullptr;
  Vec3f goal_ = Vec3f::Zero();
  Mode mode_ = Mode::kDecide;
  bool stop_after_travel_ = false;
  int target_ghost_ = -1;
  int target_front_ = -1;       // the front node the route to target_ghost_ passes
  bool after_stall_ = false;    // the next GoToGhost follows a stall (rule 4)
  bool logical_block_ = false;  // the current target failed logically (fires on its last leg)
  bool detouring_ = false;      // walking rule 5's detour to detour_target_
  Vec3f detour_target_ = Vec3f::Zero();
  int stall_leg_ = -1;
  PlannerInput input_;
  std::vector<float> logits_;
  std::vector<float> stop_score_;  // per graph id; -1 = never scored
  std::vector<int> stop_order_;    // per graph id; when its stop score was last written
  std::vector<int> tried_;         // ghosts travelled to in this planning step
  int reselections_in_step_ = 0;

  // Episode statistics.
  int planning_steps_ = 0, reselections_ = 0, stalls_ = 0, blocked_ = 0, nav_collisions_ = 0;
  int consumed_ = 0;  // ghosts deleted after a trapped Tryout (ReselectTrigger::kTrapped)
  int detours_ = 0, detours_reached_ = 0;
  int actions_ = 0;
  WaypointCollisionRateMeter wc_;
  OccupiedProportionMeter po_;
  std::vector<double> decision_ms_, sensor_ms_;
  std::vector<DecisionRecord> decisions_;
  std::string last_event_;  // of the last Act()
};

// The geometric waypoint source and the teacher planner unless factories are given.
std::unique_ptr<EtpNavAgent> MakeEtpNavAgent(const EtpNavConfig& config,
                                             const PlannerFactory& planner = {},
                                             const HeatmapPredictorFactory& predictor = {});

}  // namespace safevln
