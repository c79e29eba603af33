// The continuous-environment simulator: a scene mesh, its navmesh and its ray scene, one agent
// with Habitat's actions and collision rule, and dynamic obstacles that appear everywhere
// (rendering, ray casts and the navmesh) at run time.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/mesh.h"

namespace safevln {

// Habitat / VLN-CE action ids.
enum class Action : int { kStop = 0, kMoveForward = 1, kTurnLeft = 2, kTurnRight = 3 };
const char* ActionName(Action a);

struct SimConfig {
  float forward_step_m = 0.25f;
  double turn_angle_deg = 15.0;
  bool allow_sliding = true;  // R2R-CE slides along walls; RxR-CE does not
  int max_actions = 500;
  PanoramaConfig panorama;  // rig used by Observe()
  // Throws ConfigError naming the field.
  void Validate() const;
};

// Float32 pose like the reference simulator; rotation is the agent's body quaternion.
struct AgentState {
  Vec3f position = Vec3f::Zero();
  Quatf rotation = Quatf::Identity();
  float Yaw() const { return YawFromQuat(rotation); }
};

struct StepResult {
  AgentState state;
  bool collided = false;
  bool episode_over = false;  // STOP called or max_actions reached
};

struct SimTimings {
  long steps = 0;
  double step_seconds = 0;  // navmesh filtering of actions
  long renders = 0;
  double render_seconds = 0;
};

class Simulator {
 public:
  // Builds the ray scene from `mesh` and takes ownership of `navmesh` (built from the same
  // mesh or loaded from the scene's .navmesh).
  Simulator(const Mesh& mesh, NavMesh navmesh, const SimConfig& config = SimConfig());
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  // Places the agent exactly at the given pose (the reference applies it without snapping);
  // throws InputError(field "start_position"/"start_rotation") on non-finite values.
  void Reset(const Vec3f& position, const Quatf& rotation);
  // Applies one action to the agent. After the episode is over further actions are ignored.
  StepResult Step(Action action);
  // What `action` would do from `state`, without touching the agent (the oracle uses this).
  // Throws InputError (field "state.position"/"state.rotation") on a non-finite state.
  StepResult Peek(const AgentState& state, Action action) const;

  // The 12-view panorama of config().panorama at the current pose; ObserveAt throws
  // InputError like Peek on a non-finite state.
  Panorama Observe();
  Panorama ObserveAt(const AgentState& state);

  // Dynamic obstacles: carved into the navmesh and attached to the ray scene. Returns an id.
  // `visible` = false leaves the ray scene alone: the obstacle blocks motion but no camera or
  // LiDAR sees it (a diagnostic that separates what an obstacle does to perception from what
  // it does to motion). Throws InputError on a non-finite or empty shape.
  int AddObstacle(const NavObstacle& obstacle, bool visible = true);
  bool RemoveObstacle(int id);
  // The obstacles added and not removed, in the order they were added.
  std::vector<NavObstacle> Obstacles() const;

  const AgentState& state() const { return state_; }
  int num_actions() const { return num_actions_; }
  bool episode_over() const { return episode_over_; }
  const SimConfig& config() const { return config_; }
  const NavMesh& navmesh() const { return navmesh_; }
  const RayScene& ray_scene() const { return *ray_scene_; }
  const SimTimings& timings() const { return timings_; }

 private:
  struct ObstacleIds {
    int nav = -1;
    int ray = -1;
    NavObstacle shape;
  };
  SimConfig config_;
  NavMesh navmesh_;
  std::unique_ptr<RayScene> ray_scene_;
  AgentState state_;
  int num_actions_ = 0;
  bool episode_over_ = false;
  std::vector<std::optional<ObstacleIds>> obstacles_;
  SimTimings timings_;
};

// The render mesh of an obstacle (a grey cylinder or box labelled class "obstacle").
Mesh ObstacleMesh(const NavObstacle& obstacle);

}  // namespace safevln
