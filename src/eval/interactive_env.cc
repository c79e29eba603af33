#include "safevln/eval/interactive_env.h"

#include <cmath>
#include <limits>
#include <utility>

#include "safevln/core/error.h"
#include "safevln/core/rng.h"
#include "safevln/safety/heatmap.h"
#include "safevln/scene/loader.h"

namespace safevln {

void InteractiveEnvConfig::Validate() const {
  sim.Validate();
  controller.Validate();
  if (max_episodes == 0 || max_episodes < -1) {
    throw ConfigError("max_episodes", "must be -1 (all) or >= 1");
  }
}

InteractiveEnv::InteractiveEnv(const InteractiveEnvConfig& config) : config_(config) {
  config_.Validate();
  source_ = LoadEpisodeSource(ResolveEpisodeSource(config_.source), config_.max_episodes);
  CheckSceneFiles(source_.file, source_.paths.scenes, config_.max_episodes);
  order_ = SelectEpisodes(source_.file, config_.max_episodes);
  if (order_.empty()) ThrowInput(source_.paths.episodes, "episodes", "no episode to run");
}

InteractiveEnv::~InteractiveEnv() = default;

const Episode& InteractiveEnv::Reset() {
  return Start(current_ ? (*current_ + 1) % order_.size() : 0);
}

const Episode& InteractiveEnv::ResetTo(int episode_id) {
  for (size_t i = 0; i < order_.size(); ++i) {
    if (order_[i]->episode_id == episode_id) return Start(i);
  }
  ThrowInput(source_.paths.episodes, "episode_id",
             "no episode " + std::to_string(episode_id) + " among the environment's episodes");
}

const Episode& InteractiveEnv::Start(size_t index) {
  const Episode& e = *order_[index];
  EpisodeRecorder::CheckEpisode(e);
  EnsureScene(e.scene_id);
  current_ = index;
  sim_->Reset(e.start_position, e.start_rotation);
  recorder_.Begin(*sim_, e);
  follower_.reset();
  return e;
}

void InteractiveEnv::EnsureScene(const std::string& scene_id) {
  if (sim_ && scene_id == scene_id_) return;
  sim_.reset();
  mesh_ = std::make_shared<const Mesh>(LoadMesh(source_.paths.scenes.MeshPath(scene_id)));
  sim_ = std::make_unique<Simulator>(
      *mesh_, SceneNavMesh(source_.paths.scenes, scene_id, *mesh_, config_.build_navmesh),
      config_.sim);
  scene_id_ = scene_id;
}

void InteractiveEnv::RequireRunning(const char* what) const {
  if (!current_) throw ConfigError("env", std::string(what) + " before reset()");
  if (sim_->episode_over()) {
    throw ConfigError("env", std::string(what) + " after the episode ended; call reset()");
  }
}

void InteractiveEnv::AfterStep() {
  if (!sim_->episode_over()) return;
  EpisodeResult r = CurrentResult();
  finished_[r.episode_id] = std::move(r);
}

StepResult InteractiveEnv::Step(Action action) {
  RequireRunning("step()");
  const StepResult s = sim_->Step(action);
  recorder_.Record(action, s);
  AfterStep();
  return s;
}

WaypointStepResult InteractiveEnv::StepWaypoint(float heading_rad, float distance_m) {
  RequireRunning("step()");
  if (!std::isfinite(heading_rad) || !std::isfinite(distance_m) || distance_m < 0) {
    throw ConfigError("waypoint", "needs a finite heading and a distance >= 0 m");
  }
  const AgentState start = sim_->state();
  const Vec3f target = CandidatePosition(start.position, start.Yaw(), heading_rad, distance_m);
  PathController controller(config_.controller,
                            TryoutEnabled(config_.controller.tryout, config_.sim.allow_sliding));
  controller.Start({target});
  Rng rng(DeriveSeed(static_cast<uint64_t>(episode().episode_id),
                     static_cast<uint64_t>(sim_->num_actions())));
  WaypointStepResult out;
  out.last.state = start;
  while (!sim_->episode_over()) {
    const std::optional<Action> a = controller.Next(sim_->state(), rng);
    if (!a) break;
    out.last = Step(*a);
    out.actions.push_back(*a);
    out.collisions += out.last.collided;
  }
  return out;
}

Action InteractiveEnv::OracleAction() {
  RequireRunning("oracle_action()");
  if (!follower_) follower_.emplace(*sim_, episode().goals.front().position);
  return follower_->NextAction(sim_->state());
}

Panorama InteractiveEnv::Observe() {
  if (!current_) throw ConfigError("env", "observe() before reset()");
  return sim_->Observe();
}

float InteractiveEnv::DistanceToGoal() const {
  if (!current_) throw ConfigError("env", "distance_to_goal() before reset()");
  return sim_->navmesh().GeodesicDistance(sim_->state().position, episode().goals.front().position);
}

bool InteractiveEnv::episode_over() const { return current_ && sim_->episode_over(); }

const Episode& InteractiveEnv::episode() const {
  if (!current_) throw ConfigError("env", "no episode before reset()");
  return *order_[*current_];
}

Simulator& InteractiveEnv::simulator() {
  if (!sim_) throw ConfigError("env", "no simulator before reset()");
  return *sim_;
}

EpisodeResult InteractiveEnv::CurrentResult() const {
  if (!current_) throw ConfigError("env", "no episode before reset()");
  return recorder_.Finish(*sim_, source_.gt ? &*source_.gt : nullptr, config_.metrics);
}

void InteractiveEnv::WriteResults(const std::string& dir, const std::string& name,
                                  nlohmann::json meta) const {
  if (finished_.empty()) throw ConfigError("env", "write_results() before any episode ended");
  RunResult run;
  for (const auto& [id, r] : finished_) run.episodes.push_back(r);
  SummariseRun(&run);
  run.num_threads = 1;
  run.episodes_run = run.episodes.size();
  run.seconds = std::numeric_limits<double>::quiet_NaN();
  meta["episodes_file"] = source_.paths.episodes;
  meta["gt_file"] = source_.paths.gt;
  meta["episodes_available"] = order_.size();  // finished ones are in results.json
  WriteRunOutputs(dir, name, run, meta);
}

}  // namespace safevln
