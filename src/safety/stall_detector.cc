#include "safevln/safety/stall_detector.h"

#include <algorithm>

#include "safevln/core/error.h"

namespace safevln {

void StallConfig::Validate() const {
  if (collision_window < 1) throw ConfigError("stall.collision_window", "must be >= 1");
  if (!(min_gain_m >= 0.0f)) throw ConfigError("stall.min_gain_m", "must be >= 0");
  if (stall_window < 1) throw ConfigError("stall.stall_window", "must be >= 1");
}

StallDetector::StallDetector(const StallConfig& config) : config_(config) { config_.Validate(); }

void StallDetector::Reset() { history_.clear(); }

bool StallDetector::Add(bool collided, float distance_before_m, float distance_after_m) {
  history_.push_back({collided, distance_before_m - distance_after_m});
  const size_t keep = static_cast<size_t>(std::max(config_.collision_window, config_.stall_window));
  while (history_.size() > keep) history_.pop_front();
  auto recent = [&](int k, bool* all_collided) {
    float gain = 0.0f;
    *all_collided = true;
    for (size_t i = history_.size() - k; i < history_.size(); ++i) {
      gain += history_[i].gain_m;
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

}  // namespace safevln
