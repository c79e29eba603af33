#include "safevln/eval/episode_recorder.h"

#include <utility>

#include "safevln/core/error.h"

namespace safevln {

std::vector<Vec3f> ReferencePathFor(const Episode& episode, const GroundTruth* gt) {
  if (gt) {
    auto it = gt->find(episode.episode_id);
    if (it != gt->end()) return it->second.locations;
  }
  return Densify(episode.reference_path, 0.25f);
}

void EpisodeRecorder::CheckEpisode(const Episode& episode) {
  if (episode.goals.empty()) ThrowInput(episode.scene_id, "goals", "episode has no goal");
}

void EpisodeRecorder::Begin(const Simulator& sim, const Episode& episode) {
  CheckEpisode(episode);
  episode_ = &episode;
  result_ = EpisodeResult();
  result_.episode_id = episode.episode_id;
  result_.scene_id = episode.scene_id;
  result_.instruction_text = episode.instruction.instruction_text;
  result_.trace.positions.push_back(sim.state().position);
  result_.steps.headings_rad.push_back(sim.state().Yaw());
  result_.trace.initial_geodesic_m =
      sim.navmesh().GeodesicDistance(episode.start_position, episode.goals.front().position);
}

void EpisodeRecorder::Record(Action action, const StepResult& step, std::string event) {
  result_.trace.positions.push_back(step.state.position);
  result_.trace.collided.push_back(step.collided);
  result_.trace.called_stop = action == Action::kStop;
  result_.steps.headings_rad.push_back(step.state.Yaw());
  result_.steps.actions.push_back(action);
  result_.steps.events.push_back(std::move(event));
}

EpisodeResult EpisodeRecorder::Finish(const Simulator& sim, const GroundTruth* gt,
                                      const MetricsConfig& metrics,
                                      nlohmann::json agent_stats) const {
  EpisodeResult r = result_;
  r.trace.obstacles = sim.Obstacles();
  r.metrics = ComputeEpisodeMetrics(r.trace, sim.navmesh(), episode_->goals.front().position,
                                    ReferencePathFor(*episode_, gt), metrics);
  r.agent_stats = std::move(agent_stats);
  return r;
}

}  // namespace safevln
