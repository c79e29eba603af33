#include "safevln/agent/candidate_agent.h"

#include <algorithm>
#include <numeric>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/median.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/safety/candidate_ranking.h"

namespace safevln {
namespace {

constexpr int kMaxInnerLoops = 64;  // guards Act() against plans that issue no action

double Ms(const Stopwatch& w) { return 1e3 * w.Seconds(); }

SafetyLayerConfig LayerConfig(const CandidateAgentConfig& c) {
  SafetyLayerConfig s = c.safety;
  s.use_mask = MaskOn(c.safe_vln);
  s.reselect = ReselectOn(c.safe_vln);
  return s;
}

}  // namespace

void CandidateAgentConfig::Validate() const {
  if (max_decisions < 1) throw ConfigError("candidate_agent.max_decisions", "must be >= 1");
  safety.Validate();
  occupancy.Validate();
  controller.Validate();
  dynamic.Validate();
}

CandidateAgent::CandidateAgent(const CandidateAgentConfig& config,
                               std::unique_ptr<CandidatePolicy> policy,
                               std::unique_ptr<HeatmapPredictor> predictor)
    : config_(config),
      policy_(std::move(policy)),
      predictor_(std::move(predictor)),
      safety_(LayerConfig(config)),
      controller_(config.controller),
      dynamic_(config.dynamic) {
  config_.Validate();
  SAFEVLN_CHECK(policy_ && predictor_);
}

void CandidateAgent::Reset(Simulator& sim, const EpisodeContext& ctx) {
  SAFEVLN_CHECK(ctx.episode != nullptr && !ctx.episode->goals.empty());
  dynamic_.Reset(sim);
  goal_ = ctx.episode->goals.front().position;
  start_yaw_ = sim.state().Yaw();
  policy_->Reset(sim, *ctx.episode);
  if (MaskOn(config_.safe_vln) || config_.track_occupancy) {
    occupancy_ = std::make_unique<OccupancySensor>(sim.config().panorama, config_.occupancy);
  } else {
    occupancy_.reset();
  }
  safety_.Reset();
  controller_ = PathController(
      config_.controller, TryoutEnabled(config_.controller.tryout, sim.config().allow_sliding));
  tryout_rng_ = Rng(DeriveSeed(ctx.seed, 1));
  dynamic_rng_ = Rng(DeriveSeed(ctx.seed, 2));
  mode_ = Mode::kDecide;
  candidates_.clear();
  logical_block_ = false;
  decisions_ = nav_collisions_ = 0;
  wc_ = WaypointCollisionRateMeter();
  decision_ms_.clear();
  sensor_ms_.clear();
  last_event_.clear();
}

Action CandidateAgent::Act(Simulator& sim) {
  const int stalls = safety_.stalls(), reselections = safety_.reselections(),
            decisions = decisions_, events = static_cast<int>(dynamic_.events().size());
  const Action a = ChooseAction(sim);
  last_event_ =
      JoinActEvents({{safety_.stalls() > stalls, "stall"},
                     {safety_.reselections() > reselections, "reselection"},
                     {decisions_ > decisions, "decision"},
                     {static_cast<int>(dynamic_.events().size()) > events, "dynamic_obstacle"}});
  return a;
}

Action CandidateAgent::ChooseAction(Simulator& sim) {
  const AgentState now = sim.state();
  for (int guard = 0; guard < kMaxInnerLoops; ++guard) {
    if (mode_ == Mode::kStopping) break;
    if (mode_ == Mode::kDecide) {
      Decide(sim);
      continue;
    }
    if (HandleFeedback(sim)) continue;
    std::optional<Action> a = controller_.Next(now, tryout_rng_);
    if (a && logical_block_) {
      // The move toward the waypoint "fails": the action is withheld.
      controller_.Abort();
      logical_block_ = false;
      Follow(sim, safety_.ReportFailure());
      continue;
    }
    if (a) return *a;
    mode_ = Mode::kDecide;  // arrived (or out of forward steps)
  }
  return Action::kStop;
}

void CandidateAgent::Decide(Simulator& sim) {
  if (decisions_ >= config_.max_decisions) {
    mode_ = Mode::kStopping;
    return;
  }
  const AgentState s = sim.state();
  const float yaw = s.Yaw();
  Stopwatch sensor_watch;
  const Panorama pano = sim.Observe();
  std::optional<PolarGrid> mask;
  // The LiDAR rig render + scan stands in for a physical sensor: sensor time, not decision.
  if (occupancy_) mask = occupancy_->Sense(sim.ray_scene(), s.position, yaw);
  sensor_ms_.push_back(Ms(sensor_watch));

  Stopwatch watch;
  const PanoramaConfig& rig = sim.config().panorama;
  HeatmapPrediction pred = predictor_->Predict(pano, rig);
  const SafeWaypointSet& set = safety_.Propose(pred.heatmap, mask ? &*mask : nullptr);
  DecisionObservation obs;
  obs.step = decisions_;
  obs.position = s.position;
  obs.yaw_rad = yaw;
  obs.heading_rad = static_cast<float>(WrapAngle(yaw - start_yaw_));
  obs.panorama = &pano;
  obs.rig = &rig;
  for (const SafeWaypoint& w : set.waypoints) {
    obs.candidates.push_back(PlaceInWorld(w, s.position, yaw));
    const int view = ViewFacing(w.rel_heading_rad, rig);
    obs.candidate_features.push_back(view < static_cast<int>(pred.view_embeddings.size())
                                         ? pred.view_embeddings[view]
                                         : std::vector<float>());
  }
  obs.view_embeddings = std::move(pred.view_embeddings);
  const std::vector<float> logits = policy_->Score(obs);
  SAFEVLN_CHECK(logits.size() == obs.candidates.size() + 1);
  ++decisions_;
  candidates_ = obs.candidates;
  const int choice = RankCandidates(logits, std::vector<bool>(logits.size(), true)).front();
  if (choice == 0) {
    mode_ = Mode::kStopping;
  } else {
    safety_.StartLeg(choice - 1, std::vector<float>(logits.begin() + 1, logits.end()));
    GoTo(sim, choice - 1);
  }
  decision_ms_.push_back(Ms(watch));

  // Evaluation only (privileged navmesh), outside the timed section.
  int bad = 0;
  for (const WaypointCandidate& c : candidates_) bad += !sim.navmesh().IsNavigable(c.position);
  wc_.Add(bad, static_cast<int>(candidates_.size()));
}

void CandidateAgent::GoTo(Simulator& sim, int candidate) {
  const Vec3f& p = candidates_[candidate].position;
  logical_block_ = false;
  if (dynamic_.OnSelect(sim, dynamic_rng_, p, sim.state().position, goal_)) {
    logical_block_ = config_.dynamic.mode == DynamicMode::kLogical;
  }
  controller_.Start({p});
  mode_ = Mode::kTravel;
}

bool CandidateAgent::HandleFeedback(Simulator& sim) {
  if (!controller_.Observe(sim.state())) return false;
  const StepFeedback fb = *controller_.last_feedback();
  if (fb.action != Action::kMoveForward) return false;
  if (fb.collided) ++nav_collisions_;
  if (fb.probe) return false;
  const LegAction action =
      safety_.ReportForwardStep(fb.collided, fb.distance_before, fb.distance_after);
  if (action == LegAction::kKeepGoing) return false;
  controller_.Abort();
  Follow(sim, action);
  return true;
}

void CandidateAgent::Follow(Simulator& sim, LegAction action) {
  if (action == LegAction::kNewWaypoint) {
    GoTo(sim, safety_.current_waypoint());
  } else {
    mode_ = Mode::kDecide;
  }
}

nlohmann::json CandidateAgent::EpisodeStats() const {
  nlohmann::json j;
  j["waypoint_collision"] = wc_.Mean();
  if (safety_.masked_steps() > 0) j["occupied_proportion"] = safety_.occupied_proportion();
  j["reselections"] = safety_.reselections();
  j["stalls"] = safety_.stalls();
  j["planning_steps"] = decisions_;
  j["decision_ms_median"] =
      decision_ms_.empty() ? nlohmann::json() : nlohmann::json(Median(decision_ms_));
  j["sensor_ms_median"] =
      sensor_ms_.empty() ? nlohmann::json() : nlohmann::json(Median(sensor_ms_));
  j["decision_ms_total"] = std::accumulate(decision_ms_.begin(), decision_ms_.end(), 0.0);
  j["navigation_collisions"] = nav_collisions_;
  AddDynamicStats(config_.dynamic, dynamic_, &j);
  j["safe_vln"] = SafeVlnModeName(config_.safe_vln);
  j["planner"] = policy_->Name();
  j["waypoints"] = predictor_->Name();
  return j;
}

}  // namespace safevln
