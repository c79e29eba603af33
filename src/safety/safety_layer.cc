#include "safevln/safety/safety_layer.h"

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

void SafetyLayerConfig::Validate() const {
  waypoints.Validate();
  stall.Validate();
  if (max_reselections_per_step < 0) {
    throw ConfigError("safety.max_reselections_per_step", "must be >= 0");
  }
}

SafetyLayer::SafetyLayer(const SafetyLayerConfig& config) : config_(config), stall_(config.stall) {
  config_.Validate();
}

void SafetyLayer::Reset() {
  stall_.Reset();
  proposal_ = SafeWaypointSet();
  scores_.clear();
  tried_.clear();
  current_ = -1;
  reselections_in_step_ = 0;
  po_ = OccupiedProportionMeter();
  stalls_ = reselections_ = 0;
}

const SafeWaypointSet& SafetyLayer::Propose(const Heatmap& heatmap, const PolarGrid* mask) {
  if (mask) po_.Add(*mask);
  proposal_ = ProposeSafeWaypoints(heatmap, config_.use_mask ? mask : nullptr, config_.waypoints);
  scores_.clear();
  tried_.clear();
  current_ = -1;
  reselections_in_step_ = 0;
  return proposal_;
}

void SafetyLayer::StartLeg(int waypoint, std::vector<float> scores) {
  SAFEVLN_CHECK(scores.size() == proposal_.waypoints.size());
  SAFEVLN_CHECK(waypoint >= 0 && waypoint < static_cast<int>(scores.size()));
  scores_ = std::move(scores);
  current_ = waypoint;
  tried_.push_back(waypoint);
  stall_.Reset();
}

LegAction SafetyLayer::ReportForwardStep(bool collided, float before_m, float after_m) {
  if (current_ < 0) return LegAction::kKeepGoing;
  if (!stall_.Add(collided, before_m, after_m)) return LegAction::kKeepGoing;
  ++stalls_;
  stall_.Reset();
  if (!config_.reselect) return LegAction::kKeepGoing;
  return Reselect();
}

LegAction SafetyLayer::ReportFailure() {
  if (current_ < 0) return LegAction::kReplan;
  if (!config_.reselect) {
    current_ = -1;
    return LegAction::kReplan;
  }
  return Reselect();
}

LegAction SafetyLayer::Reselect() {
  const std::vector<bool> every(scores_.size(), true);
  const int next = reselections_in_step_ < config_.max_reselections_per_step
                       ? NextBestCandidate(scores_, every, tried_)
                       : -1;
  if (next < 0) {
    current_ = -1;
    return LegAction::kReplan;
  }
  ++reselections_;
  ++reselections_in_step_;
  current_ = next;
  tried_.push_back(next);
  stall_.Reset();
  return LegAction::kNewWaypoint;
}

}  // namespace safevln
