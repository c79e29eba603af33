// What an episode produced, recorded step by step: the trace the metrics need (positions,
// collision flags, STOP), the step log of the trajectory file, and at the end the episode's
// metrics. The episode runner and the Python environment both record through it, so an episode
// driven from Python gets exactly the numbers `safevln eval` computes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/sim/simulator.h"

namespace safevln {

class EpisodeRecorder {
 public:
  // Starts `episode` with the simulator already at its start pose (and any agent reset, which
  // removes the previous episode's dynamic obstacles). Throws InputError when the episode has
  // no goal.
  void Begin(const Simulator& sim, const Episode& episode);
  // The check Begin makes, for callers that must make it before resetting anything (an agent's
  // Reset reads the goal).
  static void CheckEpisode(const Episode& episode);
  // One action and what the simulator did with it; `event` is the agent's LastActEvent().
  void Record(Action action, const StepResult& step, std::string event = "");
  // The result of the episode so far: its trace, step log and metrics (SPL's d0 is the geodesic
  // measured at Begin). `gt` may be null (see RunEpisodes).
  EpisodeResult Finish(const Simulator& sim, const GroundTruth* gt, const MetricsConfig& metrics,
                       nlohmann::json agent_stats = nlohmann::json::object()) const;

  bool started() const { return episode_ != nullptr; }
  const Episode& episode() const { return *episode_; }
  const EpisodeTrace& trace() const { return result_.trace; }

 private:
  const Episode* episode_ = nullptr;
  EpisodeResult result_;
};

// The reference path of `episode` for nDTW: the ground truth's locations when `gt` has the
// episode, else the reference path densified every 0.25 m.
std::vector<Vec3f> ReferencePathFor(const Episode& episode, const GroundTruth* gt);

}  // namespace safevln
