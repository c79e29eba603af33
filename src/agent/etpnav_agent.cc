#include "safevln/agent/etpnav_agent.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/median.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"

namespace safevln {
namespace {

constexpr int kMaxInnerLoops = 64;  // guards Act() against plans that issue no action
// A stalled agent touches the obstacle, so the inflated grid walls it in: a detour plans
// with the cells within 1 of the agent's cell free.
constexpr int kDetourFreeCells = 1;

double Ms(const Stopwatch& w) { return 1e3 * w.Seconds(); }

std::vector<float> MeanEmbedding(const std::vector<std::vector<float>>& views) {
  std::vector<float> mean;
  int n = 0;
  for (const auto& v : views) {
    if (v.empty()) continue;
    UpdateRunningMean(&mean, v, ++n);
  }
  return mean;
}

}  // namespace

const char* LowLevelControllerName(LowLevelController c) {
  return c == LowLevelController::kJps ? "jps" : "straight";
}

std::optional<LowLevelController> ParseLowLevelController(const std::string& s) {
  for (LowLevelController c : {LowLevelController::kStraight, LowLevelController::kJps}) {
    if (s == LowLevelControllerName(c)) return c;
  }
  return std::nullopt;
}

void EtpNavConfig::Validate() const {
  if (max_planning_steps < 1) throw ConfigError("etpnav.max_planning_steps", "must be >= 1");
  graph.Validate();
  waypoints.Validate();
  occupancy.Validate();
  controller.Validate();
  jps.Validate();
  reselection.Validate();
  dynamic.Validate();
}

EtpNavAgent::EtpNavAgent(const EtpNavConfig& config, std::unique_ptr<Planner> planner,
                         std::unique_ptr<HeatmapPredictor> predictor)
    : config_(config),
      planner_(std::move(planner)),
      predictor_(std::move(predictor)),
      graph_(config.graph),
      controller_(config.controller),
      stall_(config.reselection.stall),
      dynamic_(config.dynamic) {
  config_.Validate();
  SAFEVLN_CHECK(planner_ && predictor_);
}

void EtpNavAgent::Reset(Simulator& sim, const EpisodeContext& ctx) {
  SAFEVLN_CHECK(ctx.episode != nullptr && !ctx.episode->goals.empty());
  dynamic_.Reset(sim);
  episode_ = ctx.episode;
  goal_ = ctx.episode->goals.front().position;
  planner_->Reset(sim, *ctx.episode);
  if (MaskOn(config_.safe_vln) || config_.track_occupancy) {
    occupancy_ = std::make_unique<OccupancySensor>(sim.config().panorama, config_.occupancy);
  } else {
    occupancy_.reset();
  }
  graph_.Clear();
  controller_ = PathController(
      config_.controller, TryoutEnabled(config_.controller.tryout, sim.config().allow_sliding));
  if (TrappedTriggerOn() &&
      (!controller_.tryout_enabled() || config_.low_level != LowLevelController::kStraight)) {
    throw ConfigError("reselection.trigger",
                      "trapped needs Tryout: the straight controller with tryout motion, or "
                      "collision / auto without sliding");
  }
  jps_sim_ = &sim;
  if (config_.low_level == LowLevelController::kJps || DetourOn()) {
    PanoramaConfig depth_rig = sim.config().panorama;
    depth_rig.modalities = kModalityDepth;
    jps_ = std::make_unique<JpsLocalPlanner>(depth_rig, config_.jps.grid);
  } else {
    jps_.reset();
  }
  if (config_.low_level == LowLevelController::kJps) {
    controller_.SetLocalPlanner(
        [this](const AgentState& now, const Vec3f& target) { return JpsAim(now, target); },
        JpsLegConfig(config_.jps.goal_radius_m, config_.jps.max_actions));
  }
  jps_ms_ = 0.0;
  stall_.Reset();
  tryout_rng_ = Rng(DeriveSeed(ctx.seed, 1));
  dynamic_rng_ = Rng(DeriveSeed(ctx.seed, 2));
  mode_ = Mode::kDecide;
  stop_after_travel_ = false;
  target_ghost_ = -1;
  target_front_ = -1;
  after_stall_ = false;
  logical_block_ = false;
  detouring_ = false;
  stall_leg_ = -1;
  stop_score_.clear();
  stop_order_.clear();
  tried_.clear();
  reselections_in_step_ = 0;
  planning_steps_ = reselections_ = stalls_ = blocked_ = consumed_ = nav_collisions_ = actions_ = 0;
  detours_ = detours_reached_ = 0;
  wc_ = WaypointCollisionRateMeter();
  po_ = OccupiedProportionMeter();
  decision_ms_.clear();
  sensor_ms_.clear();
  decisions_.clear();
  last_event_.clear();
}

Action EtpNavAgent::Act(Simulator& sim) {
  const EventCounts before = CountEvents();
  const Action a = ChooseAction(sim);
  const EventCounts after = CountEvents();
  last_event_ = JoinActEvents({{after.stalls > before.stalls, "stall"},
                               {after.reselections > before.reselections, "reselection"},
                               {after.planning_steps > before.planning_steps, "decision"},
                               {after.dynamic_events > before.dynamic_events, "dynamic_obstacle"},
                               {after.tryouts > before.tryouts, "tryout"}});
  return a;
}

EtpNavAgent::EventCounts EtpNavAgent::CountEvents() const {
  return {stalls_, reselections_, planning_steps_, static_cast<int>(dynamic_.events().size()),
          controller_.tryouts()};
}

Action EtpNavAgent::ChooseAction(Simulator& sim) {
  const AgentState now = sim.state();
  jps_sim_ = &sim;
  for (int guard = 0; guard < kMaxInnerLoops; ++guard) {
    if (mode_ == Mode::kStopping) break;
    if (mode_ == Mode::kDecide) {
      Decide(sim);
      continue;
    }
    if (HandleFeedback(sim)) continue;
    const int legs = controller_.num_legs();
    std::optional<Action> a = controller_.Next(now, tryout_rng_);
    if (a && logical_block_ && !stop_after_travel_ && controller_.leg() == legs - 1) {
      // The move toward the waypoint "fails": the action is withheld and the agent re-plans.
      controller_.Abort();
      OnWaypointFailed(sim, /*stall=*/false);
      continue;
    }
    if (jps_ms_ > 0.0 && !decisions_.empty()) {
      decisions_.back().decision_ms += jps_ms_;
      decision_ms_.back() += jps_ms_;
      jps_ms_ = 0.0;
    }
    if (a) {
      ++actions_;
      return *a;
    }
    FinishTravel(sim);
  }
  ++actions_;
  return Action::kStop;
}

bool EtpNavAgent::HandleFeedback(Simulator& sim) {
  if (!controller_.Observe(sim.state())) return false;
  const StepFeedback fb = *controller_.last_feedback();
  if (fb.action != Action::kMoveForward) return false;
  if (fb.collided) ++nav_collisions_;
  if (stop_after_travel_) return false;
  if (fb.trapped && TrappedTriggerOn() && target_ghost_ >= 0) {
    controller_.Abort();
    OnWaypointFailed(sim, /*stall=*/true);
    return true;
  }
  if (fb.probe) return false;
  if (fb.leg != stall_leg_) {
    stall_.Reset();
    stall_leg_ = fb.leg;
  }
  if (!stall_.Add(fb.collided, fb.distance_before, fb.distance_after)) return false;
  ++stalls_;
  stall_.Reset();
  if (!ReselectOn(config_.safe_vln) || target_ghost_ < 0 || TrappedTriggerOn()) return false;
  const bool last_leg = fb.leg == controller_.num_legs() - 1;
  controller_.Abort();
  if (!detouring_ && last_leg && StartDetour(sim)) return true;
  detouring_ = false;
  OnWaypointFailed(sim, /*stall=*/true);
  return true;
}

bool EtpNavAgent::TrappedTriggerOn() const {
  return ReselectOn(config_.safe_vln) && config_.reselection.trigger == ReselectTrigger::kTrapped;
}

bool EtpNavAgent::DetourOn() const {
  return ReselectOn(config_.safe_vln) && config_.reselection.detour_beyond_m > 0.0f;
}

LocalPlannerConfig EtpNavAgent::JpsLegConfig(float goal_radius_m, int max_actions) const {
  LocalPlannerConfig local;
  local.max_forward = config_.jps.max_forward_per_decision;
  local.goal_radius_m = goal_radius_m;
  local.max_actions_per_leg = max_actions;
  return local;
}

bool EtpNavAgent::StartDetour(const Simulator& sim) {
  const ReselectionConfig& r = config_.reselection;
  if (!DetourOn() || !jps_) return false;
  const Vec3f& ghost = graph_.node(target_ghost_).position;
  const Vec3f& at = sim.state().position;
  const Vec3f along(ghost.x() - at.x(), 0.0f, ghost.z() - at.z());
  const float n = along.norm();
  if (n < 1e-3f) return false;
  detour_target_ = ghost + along * (r.detour_beyond_m / n);
  if (!FreePathTo(sim.state(), detour_target_)) return false;
  controller_.Start(
      {detour_target_},
      [this](const AgentState& now, const Vec3f& target) {
        return JpsAim(now, target, kDetourFreeCells);
      },
      JpsLegConfig(r.detour_radius_m, r.detour_max_actions));
  detouring_ = true;
  ++detours_;
  stall_.Reset();
  stall_leg_ = -1;
  return true;
}

void EtpNavAgent::Decide(Simulator& sim) {
  const AgentState s = sim.state();
  const float yaw = s.Yaw();
  if (planning_steps_ >= config_.max_planning_steps) {
    StartStopReturn();
    return;
  }
  Stopwatch sensor_watch;
  const Panorama pano = sim.Observe();
  std::optional<PolarGrid> mask;
  if (occupancy_) {
    // The LiDAR rig render + scan stands in for a physical sensor: sensor time, not decision.
    mask = occupancy_->Sense(sim.ray_scene(), s.position, yaw);
    po_.Add(*mask);
  }
  sensor_ms_.push_back(Ms(sensor_watch));

  Stopwatch watch;
  const bool fuse = MaskOn(config_.safe_vln);
  const PanoramaConfig& rig = sim.config().panorama;
  const WaypointProposal prop = ProposeWaypoints(
      *predictor_, pano, rig, s.position, yaw, fuse && mask ? &*mask : nullptr, config_.waypoints);
  graph_.UpdateCurrent(s.position, MeanEmbedding(prop.view_embeddings), planning_steps_);
  std::vector<CandidateObservation> obs;
  for (const WaypointCandidate& c : prop.candidates) {
    CandidateObservation o;
    o.position = c.position;
    const int view = ViewFacing(c.rel_heading_rad, rig);
    if (view < static_cast<int>(prop.view_embeddings.size())) {
      o.embedding = prop.view_embeddings[view];
    }
    obs.push_back(std::move(o));
  }
  graph_.AddCandidates(obs, planning_steps_);
  input_ = BuildPlannerInput(graph_, s.position, yaw, planning_steps_,
                             &episode_->instruction.instruction_tokens);
  logits_ = planner_->Score(input_);
  SAFEVLN_CHECK(logits_.size() == input_.nodes.size());
  const std::vector<float> probs = MaskedSoftmax(logits_, input_);
  const int cur = graph_.current();
  if (static_cast<int>(stop_score_.size()) < graph_.num_nodes()) {
    stop_score_.resize(graph_.num_nodes(), -1.0f);
    stop_order_.resize(graph_.num_nodes(), -1);
  }
  stop_score_[cur] = probs[0];
  stop_order_[cur] = planning_steps_;

  DecisionRecord rec;
  rec.planning_step = planning_steps_;
  rec.action_index = actions_;
  rec.position = s.position;
  rec.yaw_rad = yaw;
  rec.current_node = cur;
  rec.candidates = prop.candidates;
  ++planning_steps_;
  tried_.clear();
  reselections_in_step_ = 0;
  const std::vector<int> ranked =
      FallBackToBlocked(s.position, yaw, RankSelectable(logits_, input_));
  const int choice = ranked.empty() ? 0 : ranked.front();
  rec.stop = choice == 0;
  decisions_.push_back(rec);
  if (choice == 0) {
    StartStopReturn();
  } else {
    GoToGhost(sim, input_.nodes[choice].graph_id);
  }
  const double ms = Ms(watch);
  decisions_.back().decision_ms = ms;
  decision_ms_.push_back(ms);

  // Evaluation only (privileged navmesh), outside the timed section.
  if (!prop.candidates.empty()) {
    int bad = 0;
    for (const WaypointCandidate& c : prop.candidates)
      bad += !sim.navmesh().IsNavigable(c.position);
    decisions_.back().waypoint_collision = static_cast<double>(bad) / prop.candidates.size();
    wc_.Add(bad, static_cast<int>(prop.candidates.size()));
  }
  if (mask) decisions_.back().occupied_proportion = OccupiedProportion(*mask);
}

std::vector<int> EtpNavAgent::FallBackToBlocked(const Vec3f& position, float yaw,
                                                std::vector<int> ranked) {
  const bool only_stop = ranked.size() == 1 && ranked.front() == 0;
  if (!only_stop || !ReselectOn(config_.safe_vln) || !config_.reselection.fallback_to_blocked ||
      graph_.ClearFrontBlocks() == 0) {
    return ranked;
  }
  input_ = BuildPlannerInput(graph_, position, yaw, input_.planning_step,
                             &episode_->instruction.instruction_tokens);
  logits_ = planner_->Score(input_);
  SAFEVLN_CHECK(logits_.size() == input_.nodes.size());
  return RankSelectable(logits_, input_);
}

std::vector<Vec3f> EtpNavAgent::LegsTo(int node_id, const Vec3f& position) const {
  const std::vector<int> path = graph_.Path(graph_.current(), node_id);
  std::vector<Vec3f> legs;
  const float back = config_.reselection.return_after_stall_m;
  if (after_stall_ && back > 0.0f && !path.empty() &&
      PlanarDistance(position, graph_.node(path.front()).position) > back) {
    legs.push_back(graph_.node(path.front()).position);  // rule 4: back to the decision node
  }
  // The agent stands at (or, after a stall, near) the current node: skip it.
  for (size_t i = 1; i < path.size(); ++i) legs.push_back(graph_.node(path[i]).position);
  if (path.empty()) legs.push_back(graph_.node(node_id).position);  // unreachable: go straight
  return legs;
}

void EtpNavAgent::GoToGhost(Simulator& sim, int ghost_id) {
  target_ghost_ = ghost_id;
  detouring_ = false;
  tried_.push_back(ghost_id);
  decisions_.back().targets.push_back(ghost_id);
  stop_after_travel_ = false;
  logical_block_ = false;
  const Vec3f& p = graph_.node(ghost_id).position;
  if (auto ev = dynamic_.OnSelect(sim, dynamic_rng_, p, sim.state().position, goal_)) {
    ++decisions_.back().dynamic_events;
    logical_block_ = config_.dynamic.mode == DynamicMode::kLogical;
  }
  target_front_ = graph_.NearestFront(graph_.current(), ghost_id);
  controller_.Start(LegsTo(ghost_id, sim.state().position));
  after_stall_ = false;
  stall_.Reset();
  stall_leg_ = -1;
  mode_ = Mode::kTravel;
}

const std::vector<ImageF>& EtpNavAgent::JpsDepth(const AgentState& now) {
  PanoramaConfig depth_rig = jps_sim_->config().panorama;
  depth_rig.modalities = kModalityDepth;
  RenderPanorama(jps_sim_->ray_scene(), now.position, now.Yaw(), depth_rig, &jps_pano_);
  return jps_pano_.depth;
}

std::optional<Vec2f> EtpNavAgent::JpsAim(const AgentState& now, const Vec3f& target,
                                         int free_cells) {
  Stopwatch watch;
  const Vec2f local = WorldToEgocentric(now.position, now.Yaw(), target);
  const std::optional<Vec2f> aim =
      jps_->AimPoint(JpsDepth(now), local, config_.jps.lookahead_m, free_cells);
  jps_ms_ += Ms(watch);
  return aim;
}

bool EtpNavAgent::FreePathTo(const AgentState& now, const Vec3f& target) {
  Stopwatch watch;
  // A target beyond the grid is checked where the ray to it leaves the grid, so that a
  // substituted goal means a blocked or unreachable one.
  Vec2f local = WorldToEgocentric(now.position, now.Yaw(), target);
  const OccupancyGrid& grid = jps_->grid();
  const float limit = static_cast<float>((0.5 * grid.width() - 1.0) * grid.cell_size());
  const float extent = std::max(std::fabs(local.x()), std::fabs(local.y()));
  if (extent > limit) local *= limit / extent;
  const auto plan = jps_->PlanTo(JpsDepth(now), local, kDetourFreeCells);
  jps_ms_ += Ms(watch);
  return plan && !plan->goal_substituted;
}

void EtpNavAgent::StartStopReturn() {
  int best = graph_.current();
  for (int id : graph_.VisitedIds()) {
    if (id >= static_cast<int>(stop_score_.size()) || stop_order_[id] < 0) continue;
    if (best < 0 || stop_order_[best] < 0 || stop_score_[id] > stop_score_[best] ||
        (stop_score_[id] == stop_score_[best] && stop_order_[id] > stop_order_[best])) {
      best = id;
    }
  }
  target_ghost_ = -1;
  logical_block_ = false;
  detouring_ = false;
  if (best < 0 || best == graph_.current()) {
    mode_ = Mode::kStopping;
    return;
  }
  controller_.Start(LegsTo(best, graph_.node(graph_.current()).position));
  stop_after_travel_ = true;
  mode_ = Mode::kTravel;
}

void EtpNavAgent::OnWaypointFailed(Simulator& sim, bool stall) {
  const bool consume = stall && TrappedTriggerOn();
  if (consume && target_ghost_ >= 0 && !graph_.node(target_ghost_).removed) {
    graph_.RemoveGhost(target_ghost_);  // a later sighting adds it again
    ++consumed_;
  } else if (target_ghost_ >= 0 && !graph_.node(target_ghost_).removed) {
    if (stall && config_.reselection.block_pairs && target_front_ >= 0) {
      graph_.BlockGhostFrom(target_ghost_, target_front_);
    } else {
      graph_.BlockGhost(target_ghost_);
    }
    ++blocked_;
    decisions_.back().blocked.push_back(target_ghost_);
  }
  if (ReselectOn(config_.safe_vln) &&
      reselections_in_step_ < config_.reselection.max_per_planning_step) {
    const int next = NextBestGhost(logits_, input_, tried_);
    if (next >= 0) {
      ++reselections_;
      ++reselections_in_step_;
      after_stall_ = stall && !consume;  // rule 4 belongs to the stall trigger
      GoToGhost(sim, input_.nodes[next].graph_id);
      return;
    }
  }
  controller_.Abort();
  target_ghost_ = -1;
  logical_block_ = false;
  mode_ = Mode::kDecide;
}

void EtpNavAgent::FinishTravel(Simulator& sim) {
  if (stop_after_travel_) {
    mode_ = Mode::kStopping;
    return;
  }
  if (detouring_) {
    detouring_ = false;
    const float miss_m = PlanarDistance(sim.state().position, detour_target_);
    if (!(miss_m < config_.reselection.detour_radius_m)) {  // out of actions: rules 1-4
      OnWaypointFailed(sim, /*stall=*/true);
      return;
    }
    ++detours_reached_;
  }
  if (target_ghost_ >= 0) {
    const GraphNode& g = graph_.node(target_ghost_);
    if (!g.removed && !g.blocked) graph_.RemoveGhost(target_ghost_);
  }
  target_ghost_ = -1;
  mode_ = Mode::kDecide;
}

nlohmann::json EtpNavAgent::EpisodeStats() const {
  nlohmann::json j;
  j["waypoint_collision"] = wc_.Mean();
  if (po_.steps() > 0) j["occupied_proportion"] = po_.Mean();
  j["reselections"] = reselections_;
  AddDynamicStats(config_.dynamic, dynamic_, &j);
  j["planning_steps"] = planning_steps_;
  // Undefined (null) in an episode without a decision (max_planning_steps 0).
  j["decision_ms_median"] =
      decision_ms_.empty() ? nlohmann::json() : nlohmann::json(Median(decision_ms_));
  j["sensor_ms_median"] =
      sensor_ms_.empty() ? nlohmann::json() : nlohmann::json(Median(sensor_ms_));
  j["decision_ms_total"] = std::accumulate(decision_ms_.begin(), decision_ms_.end(), 0.0);
  j["tryouts"] = controller_.tryouts();
  j["trapped"] = controller_.trapped();
  if (TrappedTriggerOn()) j["consumed_waypoints"] = consumed_;
  j["stalls"] = stalls_;
  if (DetourOn()) {
    j["detours"] = detours_;
    j["detours_reached"] = detours_reached_;
  }
  j["blocked_waypoints"] = blocked_;
  j["navigation_collisions"] = nav_collisions_;
  j["safe_vln"] = SafeVlnModeName(config_.safe_vln);
  j["controller"] = LowLevelControllerName(config_.low_level);
  j["planner"] = planner_->Name();
  j["waypoints"] = predictor_->Name();
  return j;
}

std::unique_ptr<EtpNavAgent> MakeEtpNavAgent(const EtpNavConfig& config,
                                             const PlannerFactory& planner,
                                             const HeatmapPredictorFactory& predictor) {
  return std::make_unique<EtpNavAgent>(
      config, planner ? planner() : std::make_unique<TeacherPlanner>(),
      predictor ? predictor() : std::make_unique<GeometricHeatmapPredictor>());
}

}  // namespace safevln
