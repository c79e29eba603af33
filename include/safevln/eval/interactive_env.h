// A step-by-step environment over an episode source, for agents that live outside the episode
// runner (the Python package's Env): reset to an episode, step with Habitat's actions or walk to
// a waypoint, observe the panorama, and score each finished episode with the evaluator's own
// recorder, so the numbers and result files equal those of `safevln eval` for the same actions.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safevln/agent/controller.h"
#include "safevln/eval/episode_recorder.h"
#include "safevln/eval/episode_source.h"
#include "safevln/scene/mesh.h"
#include "safevln/sim/greedy_follower.h"

namespace safevln {

struct InteractiveEnvConfig {
  EpisodeSourceSpec source;
  int max_episodes = -1;       // first N episodes by id; -1 = all
  bool build_navmesh = false;  // ignore .navmesh files
  SimConfig sim;               // sim.panorama.modalities: what Observe() renders
  MetricsConfig metrics;
  ControllerConfig controller;  // waypoint steps: rotate-then-forward, tryout per its mode
  void Validate() const;        // throws ConfigError
};

// What a waypoint step did.
struct WaypointStepResult {
  std::vector<Action> actions;
  int collisions = 0;  // colliding forward steps
  StepResult last;     // the state after the last action
};

class InteractiveEnv {
 public:
  // Reads and checks the episodes, the ground truth and the scenes (InputError / ConfigError)
  // before anything runs.
  explicit InteractiveEnv(const InteractiveEnvConfig& config);
  ~InteractiveEnv();

  // The episodes in run order (by id, the first max_episodes).
  const std::vector<const Episode*>& episodes() const { return order_; }

  // Starts the next episode in run order (the first after the last one started; wraps around).
  const Episode& Reset();
  // Starts the episode with this id; throws InputError (field "episode_id") for an unknown id.
  const Episode& ResetTo(int episode_id);

  // One action. Throws ConfigError (field "env") before Reset or after the episode is over.
  StepResult Step(Action action);
  // Turns toward the waypoint at `heading_rad` (CCW from the agent heading) and `distance_m`,
  // rounded to the turn angle, and walks floor(distance / step) forward steps, as the
  // candidate agents execute a decision; stops early when the episode ends.
  WaypointStepResult StepWaypoint(float heading_rad, float distance_m);
  // The R2R-CE teacher's next action (Habitat's greedy geodesic follower to the goal); the
  // follower keeps its state for the episode, like `safevln eval --agent oracle`.
  Action OracleAction();

  Panorama Observe();
  // Geodesic distance from the agent to the episode's goal (+inf when unreachable).
  float DistanceToGoal() const;

  bool episode_over() const;
  const Episode& episode() const;  // the current episode; ConfigError before Reset
  Simulator& simulator();
  // The current episode's result so far (metrics as if it ended now).
  EpisodeResult CurrentResult() const;
  // Every finished episode (over, i.e. STOP or the action limit), by id; an episode run again
  // replaces its earlier result.
  const std::map<int, EpisodeResult>& finished() const { return finished_; }
  // The evaluator's files for the finished episodes (WriteRunOutputs): results.json that
  // `safevln compare` reads, trajectories.jsonl, metrics.json with `meta`. Throws ConfigError
  // when no episode has finished.
  void WriteResults(const std::string& dir, const std::string& name, nlohmann::json meta) const;
  const InteractiveEnvConfig& config() const { return config_; }
  const EpisodeSourcePaths& source() const { return source_.paths; }

 private:
  const Episode& Start(size_t index);
  void EnsureScene(const std::string& scene_id);
  void RequireRunning(const char* what) const;
  void AfterStep();

  InteractiveEnvConfig config_;
  LoadedEpisodeSource source_;
  std::vector<const Episode*> order_;
  std::optional<size_t> current_;
  std::string scene_id_;
  std::shared_ptr<const Mesh> mesh_;
  std::unique_ptr<Simulator> sim_;
  EpisodeRecorder recorder_;
  std::optional<GreedyGeodesicFollower> follower_;
  std::map<int, EpisodeResult> finished_;
};

}  // namespace safevln
