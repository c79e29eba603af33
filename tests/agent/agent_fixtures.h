// Inline scenes and episodes for the ETPNav agent tests (floor slab top at y = 0, walls 2.5 m).
#pragma once

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/navigation_agent.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/data/episode.h"
#include "safevln/scene/mesh.h"
#include "safevln/sim/simulator.h"

namespace safevln {
namespace agent_test {

inline void AddSolid(Mesh* m, const Aabb& box, const char* cls) {
  if (m->materials.empty()) m->AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  TriangleLabel label;
  label.class_id = m->ClassId(cls);
  m->AddBox(box, 0, label);
}

// A closed room with interior [x0, x1] x [z0, z1].
inline Mesh Room(float x0, float z0, float x1, float z1) {
  Mesh m;
  const float t = 0.1f, h = 2.5f;
  AddSolid(&m, Aabb::Of(x0 - t, -0.2f, z0 - t, x1 + t, 0.0f, z1 + t), "floor");
  AddSolid(&m, Aabb::Of(x0 - t, 0, z0 - t, x1 + t, h, z0), "wall");
  AddSolid(&m, Aabb::Of(x0 - t, 0, z1, x1 + t, h, z1 + t), "wall");
  AddSolid(&m, Aabb::Of(x0 - t, 0, z0, x0, h, z1), "wall");
  AddSolid(&m, Aabb::Of(x1, 0, z0, x1 + t, h, z1), "wall");
  return m;
}

inline Episode PointGoalEpisode(const Vec3f& start, float yaw, const Vec3f& goal, int id = 0) {
  Episode e;
  e.episode_id = id;
  e.scene_id = "inline";
  e.start_position = start;
  e.start_rotation = QuatFromYaw(yaw);
  e.goals = {{goal, 3.0f}};
  e.reference_path = {start, goal};
  return e;
}

// Test double: proposes fixed world points (those 0.5 .. 3 m from the agent) as one-hot
// heatmap cells, reading the pose from the simulator.
class ScriptedPredictor : public HeatmapPredictor {
 public:
  ScriptedPredictor(const Simulator* sim, std::vector<Vec3f> points)
      : sim_(sim), points_(std::move(points)) {}
  HeatmapPrediction Predict(const Panorama&, const PanoramaConfig& rig) override {
    HeatmapPrediction out;
    const AgentState& s = sim_->state();
    for (const Vec3f& p : points_) {
      const float d = std::hypot(p.x() - s.position.x(), p.z() - s.position.z());
      if (d < 0.5f || d > 3.0f) continue;
      const double rel = WrapAngle(YawTowards(s.position, p) - s.Yaw());
      const int row = HeadingRowOfClockwiseAngle(-rel);
      const int col = std::clamp(static_cast<int>(std::lround(d / 0.25f)) - 1, 0, 11);
      out.heatmap.at(row, col) = 1.0f;
    }
    const float sum = out.heatmap.Sum();
    if (sum > 0) {
      for (float& v : out.heatmap.data) v /= sum;
    }
    out.view_embeddings.assign(rig.num_views, std::vector<float>{1.0f});
    return out;
  }
  std::string Name() const override { return "scripted"; }

 private:
  const Simulator* sim_;
  std::vector<Vec3f> points_;
};

// Runs `act` (returns the next action) until STOP or `limit` actions; returns the actions and
// counts the colliding steps.
template <typename ActFn>
std::vector<Action> RunActions(Simulator& sim, ActFn act, int limit, int* collisions) {
  std::vector<Action> actions;
  *collisions = 0;
  while (static_cast<int>(actions.size()) < limit && !sim.episode_over()) {
    const Action a = act();
    actions.push_back(a);
    *collisions += sim.Step(a).collided;
    if (a == Action::kStop) break;
  }
  return actions;
}

// Runs one episode the way the episode runner does.
struct EpisodeRun {
  std::vector<Vec3f> positions;
  int collisions = 0;
  int steps = 0;
  bool stopped = false;
  nlohmann::json stats;
};

inline EpisodeRun RunEpisode(Simulator& sim, NavigationAgent& agent, const Episode& e,
                             uint64_t seed) {
  sim.Reset(e.start_position, e.start_rotation);
  agent.Reset(sim, {&e, seed});
  EpisodeRun r;
  r.positions.push_back(sim.state().position);
  while (!sim.episode_over()) {
    const Action a = agent.Act(sim);
    const StepResult s = sim.Step(a);
    r.positions.push_back(s.state.position);
    r.collisions += s.collided;
    ++r.steps;
    if (a == Action::kStop) r.stopped = true;
  }
  r.stats = agent.EpisodeStats();
  return r;
}

}  // namespace agent_test
}  // namespace safevln
