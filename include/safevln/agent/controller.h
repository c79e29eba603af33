// ETPNav's low-level controller (references.md section 8) as an action-at-a-time state machine,
// so that it fits NavigationAgent::Act: a path is a list of legs (graph nodes, then the
// ghost); each leg is one rotation toward the leg target rounded to the turn angle, then
// floor(d / step) forward steps (d horizontal, the remainder dropped), planned from the pose
// at the start of the leg.
//
// Tryout (reference: only without sliding): on the first colliding forward step of a leg,
// turn 90 deg to a random side and probe the offsets s*90, s*60, s*30, -s*30, -s*60, -s*90 deg
// (s = the side, relative to the leg heading) with one forward step each; the first probe that
// moves (covers at least `probe_moved_fraction` of a step) ends the search: turn back to the
// leg heading and continue the remaining forward steps (the colliding step counts as taken).
// The agent is trapped (StepFeedback::trapped, trapped()) when no probe moves, or when one did
// but the first forward step back on the leg heading does not move either (the probe got
// nowhere that helps): it continues anyway; an agent may re-select instead (reselection.h,
// ReselectTrigger::kTrapped).
// At most one tryout per leg.
//
// What starts a tryout: the reference starts it on a colliding forward step, which with
// sliding on is every step that grazes a wall. TryoutMode::kMotion (the authors' released
// code, references.md section 12) starts it on a forward step that moved less than
// probe_moved_fraction of a step, so it works with sliding on: a slide along a wall moves on,
// a step into one does not.
//
// Local-planner mode (SetLocalPlanner for every path, the "ETPNav w/ JPS" row; or the
// Start overload for one path, re-selection's detour): each leg is walked in short
// replanned pieces instead: ask the local planner for an aim point (egocentric, see
// grid/egocentric_grid.h) toward the leg target, turn toward it (rounded to the turn angle),
// take round(|aim| / step) forward steps clamped to [1, max_forward], and replan; a colliding
// step replans at once. The leg ends within goal_radius_m of its target or after
// max_actions_per_leg actions. No tryout in this mode.
//
// Collisions are recognised from the poses alone with the reference rule
// |f - p|^2 + 1e-5 < step^2 (p = pose before, f = pose after the forward step).
#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/sim/simulator.h"

namespace safevln {

// kAuto: on exactly when the simulator does not slide; kOn: on, started by a colliding step;
// kMotion: on, started by a step that did not move; kOff.
enum class TryoutMode { kAuto, kOn, kMotion, kOff };
const char* TryoutModeName(TryoutMode mode);  // "auto", "collision", "motion", "off"
std::optional<TryoutMode> ParseTryoutMode(const std::string& name);

struct ControllerConfig {
  double turn_deg = 15.0;
  float step_m = 0.25f;
  TryoutMode tryout = TryoutMode::kAuto;
  float probe_moved_fraction = 0.5f;
  void Validate() const;  // throws ConfigError
};

// Whether `mode` turns Tryout on for a simulator that does (not) slide along walls.
bool TryoutEnabled(TryoutMode mode, bool allow_sliding);

// What the previously returned action did, known once the pose after it is observed.
struct StepFeedback {
  Action action = Action::kStop;
  bool probe = false;     // a tryout probe (or one of its turns)
  bool collided = false;  // forward steps only
  bool trapped = false;   // this step confirmed a tryout trapped (see above)
  int leg = 0;
  float distance_before = 0.0f;  // horizontal distance to the leg target
  float distance_after = 0.0f;
};

// Aim point (egocentric metres: x right, y forward) from pose `now` toward world `target`;
// nullopt when the planner has no path (the controller then heads straight for the target).
using LocalAimFn = std::function<std::optional<Vec2f>(const AgentState& now, const Vec3f& target)>;

struct LocalPlannerConfig {
  int max_forward = 2;           // forward steps before replanning
  float goal_radius_m = 0.25f;   // a leg is done this close to its target
  int max_actions_per_leg = 60;  // budget of one leg
};

class PathController {
 public:
  PathController(const ControllerConfig& config = {}, bool tryout_enabled = false);

  // Replaces any running path by legs to `targets` in order.
  void Start(const std::vector<Vec3f>& targets);
  // The same, but this path only is walked in local-planner mode with `aim` and `config`;
  // the next Start(targets) returns to the mode SetLocalPlanner chose.
  void Start(const std::vector<Vec3f>& targets, LocalAimFn aim, const LocalPlannerConfig& config);
  void Abort();
  // Switches to local-planner mode (empty `aim` = back to rotate-then-forward).
  void SetLocalPlanner(LocalAimFn aim, const LocalPlannerConfig& config = {});
  bool active() const { return leg_ < static_cast<int>(targets_.size()); }

  // Feeds the pose after the previously returned action; true when that produced new
  // feedback (false when nothing was pending). Next() calls it too.
  bool Observe(const AgentState& now);
  // Next primitive from `now`; nullopt when every leg is done. `rng` draws the tryout side.
  std::optional<Action> Next(const AgentState& now, Rng& rng);

  const std::optional<StepFeedback>& last_feedback() const { return feedback_; }
  int leg() const { return leg_; }
  int num_legs() const { return static_cast<int>(targets_.size()); }
  const Vec3f& leg_target() const { return targets_[leg_]; }
  bool tryout_enabled() const { return tryout_enabled_; }
  int tryouts() const { return tryouts_; }  // tryouts started since construction
  int trapped() const { return trapped_; }  // tryouts in which no probe moved

 private:
  enum class Phase { kMain, kProbe };
  void StartLeg(const AgentState& now);
  void StartProbe(int index, int from_offset_deg);
  // Returns true when it ended a tryout in which no probe moved.
  bool OnForwardResult(bool collided, float moved_m);
  // Local-planner mode: queues the next replanned piece; false when the leg is done.
  bool PlanLocalPiece(const AgentState& now);

  ControllerConfig config_;
  bool tryout_enabled_;
  std::vector<Vec3f> targets_;
  int leg_ = 0;
  bool leg_started_ = false;
  std::deque<Action> queue_;  // pending turns (and a probe's forward)
  int forward_left_ = 0;
  Phase phase_ = Phase::kMain;
  bool tryout_used_ = false;
  bool start_tryout_ = false;
  bool check_after_tryout_ = false;  // a probe moved: is the next forward step free?
  int side_ = 1;
  int probe_ = 0;
  int tryouts_ = 0;
  int trapped_ = 0;
  LocalAimFn aim_;  // of the running path
  LocalPlannerConfig local_;
  LocalAimFn default_aim_;  // SetLocalPlanner's
  LocalPlannerConfig default_local_;
  int leg_actions_ = 0;

  struct Pending {
    Action action;
    bool probe;
    AgentState before;
    int leg;
  };
  std::optional<Pending> pending_;
  std::optional<StepFeedback> feedback_;
};

// Horizontal (x, z) distance.
float PlanarDistance(const Vec3f& a, const Vec3f& b);
// The reference collided rule for a forward step from `before` to `after`.
bool ForwardCollided(const Vec3f& before, const Vec3f& after, float step_m);

}  // namespace safevln
