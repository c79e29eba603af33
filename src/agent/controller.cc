#include "safevln/agent/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

constexpr int kProbeOffsetsDeg[] = {90, 60, 30, -30, -60, -90};
constexpr int kNumProbes = 6;

}  // namespace

void ControllerConfig::Validate() const {
  if (!(turn_deg > 0.0 && turn_deg <= 180.0)) {
    throw ConfigError("controller.turn_deg", "must be in (0, 180]");
  }
  if (!(step_m > 0.0f)) throw ConfigError("controller.step_m", "must be > 0");
  if (!(probe_moved_fraction > 0.0f && probe_moved_fraction <= 1.0f)) {
    throw ConfigError("controller.probe_moved_fraction", "must be in (0, 1]");
  }
}

float PlanarDistance(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

bool ForwardCollided(const Vec3f& before, const Vec3f& after, float step_m) {
  return (after - before).squaredNorm() + 1e-5f < step_m * step_m;
}

const char* TryoutModeName(TryoutMode mode) {
  switch (mode) {
    case TryoutMode::kAuto:
      return "auto";
    case TryoutMode::kOn:
      return "collision";
    case TryoutMode::kMotion:
      return "motion";
    case TryoutMode::kOff:
      return "off";
  }
  return "auto";
}

std::optional<TryoutMode> ParseTryoutMode(const std::string& name) {
  for (TryoutMode m : {TryoutMode::kAuto, TryoutMode::kOn, TryoutMode::kMotion, TryoutMode::kOff}) {
    if (name == TryoutModeName(m)) return m;
  }
  return std::nullopt;
}

bool TryoutEnabled(TryoutMode mode, bool allow_sliding) {
  return mode == TryoutMode::kOn || mode == TryoutMode::kMotion ||
         (mode == TryoutMode::kAuto && !allow_sliding);
}

PathController::PathController(const ControllerConfig& config, bool tryout_enabled)
    : config_(config), tryout_enabled_(tryout_enabled) {
  config_.Validate();
}

void PathController::Start(const std::vector<Vec3f>& targets) {
  Start(targets, default_aim_, default_local_);
}

void PathController::Start(const std::vector<Vec3f>& targets, LocalAimFn aim,
                           const LocalPlannerConfig& config) {
  check_after_tryout_ = false;
  aim_ = std::move(aim);
  local_ = config;
  targets_ = targets;
  leg_ = 0;
  leg_started_ = false;
  queue_.clear();
  pending_.reset();
  start_tryout_ = false;
}

void PathController::Abort() {
  check_after_tryout_ = false;
  targets_.clear();
  leg_ = 0;
  leg_started_ = false;
  queue_.clear();
  pending_.reset();
  start_tryout_ = false;
}

void PathController::SetLocalPlanner(LocalAimFn aim, const LocalPlannerConfig& config) {
  default_aim_ = std::move(aim);
  default_local_ = config;
  aim_ = default_aim_;
  local_ = default_local_;
  tryout_enabled_ = tryout_enabled_ && !default_aim_;
}

bool PathController::PlanLocalPiece(const AgentState& now) {
  const Vec3f& target = targets_[leg_];
  if (PlanarDistance(now.position, target) < local_.goal_radius_m ||
      leg_actions_ >= local_.max_actions_per_leg) {
    return false;
  }
  const Vec2f straight = WorldToEgocentric(now.position, now.Yaw(), target);
  const Vec2f aim = aim_(now, target).value_or(straight);
  for (Action a : TurnActions(std::atan2(-aim.x(), aim.y()), config_.turn_deg)) {
    queue_.push_back(a);
  }
  const long wanted = std::lround(aim.norm() / config_.step_m);
  forward_left_ = static_cast<int>(std::clamp<long>(wanted, 1, local_.max_forward));
  return true;
}

void PathController::StartLeg(const AgentState& now) {
  if (aim_) {
    queue_.clear();
    phase_ = Phase::kMain;
    tryout_used_ = true;
    leg_actions_ = 0;
    leg_started_ = true;
    forward_left_ = 0;
    PlanLocalPiece(now);  // when the leg is already done, Next() moves on to the next one
    return;
  }
  const Vec3f& target = targets_[leg_];
  const float d = PlanarDistance(now.position, target);
  queue_.clear();
  if (d > 1e-4f) {
    const float rel = static_cast<float>(WrapAngle(YawTowards(now.position, target) - now.Yaw()));
    for (Action a : TurnActions(rel, config_.turn_deg)) queue_.push_back(a);
  }
  // The epsilon keeps d = k * step (up to float noise) at k steps.
  forward_left_ = static_cast<int>(std::floor(d / config_.step_m + 1e-4f));
  phase_ = Phase::kMain;
  tryout_used_ = false;
  leg_started_ = true;
}

void PathController::StartProbe(int index, int from_offset_deg) {
  probe_ = index;
  const int to = side_ * kProbeOffsetsDeg[index];
  for (Action a :
       TurnActions(static_cast<float>(DegToRad(to - from_offset_deg)), config_.turn_deg)) {
    queue_.push_back(a);
  }
  queue_.push_back(Action::kMoveForward);
}

bool PathController::OnForwardResult(bool collided, float moved_m) {
  const bool moved = moved_m >= config_.probe_moved_fraction * config_.step_m;
  if (phase_ == Phase::kMain) {
    if (collided && aim_) forward_left_ = 0;  // replan from the deviated pose
    if (check_after_tryout_) {                // the first step back on the leg after a tryout
      check_after_tryout_ = false;
      if (!moved) {
        ++trapped_;
        return true;
      }
    }
    const bool trigger = config_.tryout == TryoutMode::kMotion ? !moved : collided;
    if (trigger && tryout_enabled_ && !tryout_used_ && forward_left_ > 0) {
      tryout_used_ = true;
      ++tryouts_;
      phase_ = Phase::kProbe;
      start_tryout_ = true;  // Next() draws the side and queues the first probe
    }
    return false;
  }
  const int offset = side_ * kProbeOffsetsDeg[probe_];
  if (moved || probe_ + 1 == kNumProbes) {
    for (Action a : TurnActions(static_cast<float>(DegToRad(-offset)), config_.turn_deg)) {
      queue_.push_back(a);
    }
    phase_ = Phase::kMain;
    if (!moved) ++trapped_;
    check_after_tryout_ = moved && forward_left_ > 0;
    return !moved;
  }
  StartProbe(probe_ + 1, offset);
  return false;
}

bool PathController::Observe(const AgentState& now) {
  if (!pending_) return false;
  const Pending p = *pending_;
  pending_.reset();
  StepFeedback f;
  f.action = p.action;
  f.probe = p.probe;
  f.leg = p.leg;
  const Vec3f& target =
      targets_.empty() ? now.position : targets_[std::min<size_t>(p.leg, targets_.size() - 1)];
  f.distance_before = PlanarDistance(p.before.position, target);
  f.distance_after = PlanarDistance(now.position, target);
  if (p.action == Action::kMoveForward) {
    f.collided = ForwardCollided(p.before.position, now.position, config_.step_m);
    if (p.leg == leg_ && active()) {
      f.trapped = OnForwardResult(f.collided, PlanarDistance(p.before.position, now.position));
    }
  }
  feedback_ = f;
  return true;
}

std::optional<Action> PathController::Next(const AgentState& now, Rng& rng) {
  Observe(now);
  if (start_tryout_ && active()) {
    start_tryout_ = false;
    side_ = rng.Bernoulli(0.5) ? 1 : -1;
    StartProbe(0, 0);
  }
  while (active()) {
    if (!leg_started_) StartLeg(now);
    Action a;
    bool probe = phase_ == Phase::kProbe;
    if (!queue_.empty()) {
      a = queue_.front();
      queue_.pop_front();
    } else if (phase_ == Phase::kMain && forward_left_ > 0) {
      a = Action::kMoveForward;
      --forward_left_;
      probe = false;
    } else if (aim_ && PlanLocalPiece(now)) {
      continue;
    } else {
      ++leg_;
      leg_started_ = false;
      continue;
    }
    pending_ = Pending{a, probe, now, leg_};
    ++leg_actions_;
    return a;
  }
  return std::nullopt;
}

}  // namespace safevln
