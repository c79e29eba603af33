#include "safevln/agent/reselection.h"

#include <algorithm>

#include "safevln/core/error.h"

namespace safevln {

void ReselectionConfig::Validate() const {
  if (collision_window < 1) throw ConfigError("reselection.collision_window", "must be >= 1");
  if (!(min_gain_m >= 0.0f)) throw ConfigError("reselection.min_gain_m", "must be >= 0");
  if (stall_window < 1) throw ConfigError("reselection.stall_window", "must be >= 1");
  if (!(return_after_stall_m >= 0.0f)) {
    throw ConfigError("reselection.return_after_stall_m", "must be >= 0");
  }
  if (!(detour_beyond_m >= 0.0f && detour_beyond_m <= kMaxDetourBeyondM)) {
    throw ConfigError("reselection.detour_beyond_m", "must be in [0, 3]");
  }
  if (detour_beyond_m > 0.0f && detour_beyond_m < detour_radius_m) {
    throw ConfigError("reselection.detour_beyond_m", "must be 0 or >= detour_radius_m");
  }
  if (!(detour_radius_m > 0.0f)) throw ConfigError("reselection.detour_radius_m", "must be > 0");
  if (detour_max_actions < 1) throw ConfigError("reselection.detour_max_actions", "must be >= 1");
  if (max_per_planning_step < 0) {
    throw ConfigError("reselection.max_per_planning_step", "must be >= 0");
  }
}

StallDetector::StallDetector(const ReselectionConfig& config) : config_(config) {
  config_.Validate();
}

void StallDetector::Reset() { history_.clear(); }

bool StallDetector::Add(bool collided, float distance_before, float distance_after) {
  history_.push_back({collided, distance_before - distance_after});
  const size_t keep = static_cast<size_t>(std::max(config_.collision_window, config_.stall_window));
  while (history_.size() > keep) history_.pop_front();
  auto recent = [&](int k, bool* all_collided) {
    float gain = 0.0f;
    *all_collided = true;
    for (size_t i = history_.size() - k; i < history_.size(); ++i) {
      gain += history_[i].gain;
      *all_collided = *all_collided && history_[i].collided;
    }
    return gain;
  };
  bool all = false;
  const int n = static_cast<int>(history_.size());
  if (n >= config_.collision_window) {
    const float gain = recent(config_.collision_window, &all);
    if (all && gain < config_.min_gain_m) return true;
  }
  if (n >= config_.stall_window && recent(config_.stall_window, &all) <= 0.0f) return true;
  return false;
}

int NextBestGhost(const std::vector<float>& logits, const PlannerInput& input,
                  const std::vector<int>& excluded) {
  for (int i : RankSelectable(logits, input)) {
    const PlannerNode& n = input.nodes[i];
    if (n.kind != PlannerNodeKind::kGhost) continue;
    if (std::find(excluded.begin(), excluded.end(), n.graph_id) != excluded.end()) continue;
    if (input.graph->node(n.graph_id).blocked || input.graph->node(n.graph_id).removed) continue;
    return i;
  }
  return -1;
}

}  // namespace safevln
