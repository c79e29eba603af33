#include "safevln/sim/simulator.h"

#include "safevln/core/error.h"
#include "safevln/core/progress.h"
#include "safevln/navmesh/collision_rule.h"

namespace safevln {

const char* ActionName(Action a) {
  switch (a) {
    case Action::kStop:
      return "STOP";
    case Action::kMoveForward:
      return "MOVE_FORWARD";
    case Action::kTurnLeft:
      return "TURN_LEFT";
    case Action::kTurnRight:
      return "TURN_RIGHT";
  }
  return "?";
}

void SimConfig::Validate() const {
  if (!(forward_step_m > 0 && forward_step_m <= 2)) {
    throw ConfigError("sim.forward_step_m", "must be in (0, 2]");
  }
  if (!(turn_angle_deg > 0 && turn_angle_deg <= 180)) {
    throw ConfigError("sim.turn_angle_deg", "must be in (0, 180]");
  }
  if (max_actions < 1) throw ConfigError("sim.max_actions", "must be >= 1");
  panorama.Validate();
}

Simulator::Simulator(const Mesh& mesh, NavMesh navmesh, const SimConfig& config)
    : config_(config), navmesh_(std::move(navmesh)), ray_scene_(std::make_unique<RayScene>(mesh)) {
  config_.Validate();
}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

namespace {

// The pose checks of every public entry point, so that a NaN never reaches Embree or Detour.
void CheckPose(const Vec3f& position, const Quatf& rotation, const char* position_field,
               const char* rotation_field) {
  CheckFinitePosition(position, "", position_field);
  if (!std::isfinite(rotation.norm()) || rotation.norm() < 1e-6f) {
    ThrowInput("", rotation_field, "expected a finite non-zero quaternion");
  }
}

void CheckObstacle(const NavObstacle& o) {
  const auto positive = [](float x) { return std::isfinite(x) && x > 0.0f; };
  if (o.shape == NavObstacle::Shape::kCylinder) {
    CheckFinitePosition(o.base_center, "", "obstacle.base_center");
    if (!positive(o.radius) || !positive(o.height)) {
      ThrowInput("", "obstacle", "cylinder radius and height must be finite and > 0");
    }
    return;
  }
  CheckFinitePosition(o.box.min, "", "obstacle.box.min");
  CheckFinitePosition(o.box.max, "", "obstacle.box.max");
  if (o.box.Empty()) ThrowInput("", "obstacle.box", "empty box (min > max)");
}

}  // namespace

void Simulator::Reset(const Vec3f& position, const Quatf& rotation) {
  CheckPose(position, rotation, "start_position", "start_rotation");
  state_.position = position;
  state_.rotation = rotation.normalized();
  num_actions_ = 0;
  episode_over_ = false;
}

StepResult Simulator::Peek(const AgentState& state, Action action) const {
  CheckPose(state.position, state.rotation, "state.position", "state.rotation");
  StepResult r;
  r.state = state;
  if (action == Action::kStop) return r;
  if (action == Action::kMoveForward) {
    const Vec3f end = state.position + state.rotation * Vec3f(0, 0, -config_.forward_step_m);
    r.state.position = navmesh_.TryStep(state.position, end, config_.allow_sliding);
    r.collided = StepCollided(state.position, end, r.state.position);
    return r;
  }
  // Turns rotate in place; the filter still runs try_step(p, p), which snaps the height.
  const float angle = static_cast<float>(DegToRad(config_.turn_angle_deg)) *
                      (action == Action::kTurnLeft ? 1.0f : -1.0f);
  r.state.rotation =
      (state.rotation * Quatf(Eigen::AngleAxisf(angle, Vec3f::UnitY()))).normalized();
  r.state.position = navmesh_.TryStep(state.position, state.position, config_.allow_sliding);
  return r;
}

StepResult Simulator::Step(Action action) {
  if (episode_over_) return {state_, false, true};
  Stopwatch watch;
  StepResult r = Peek(state_, action);
  state_ = r.state;
  ++num_actions_;
  episode_over_ = action == Action::kStop || num_actions_ >= config_.max_actions;
  r.episode_over = episode_over_;
  ++timings_.steps;
  timings_.step_seconds += watch.Seconds();
  return r;
}

Panorama Simulator::Observe() { return ObserveAt(state_); }

Panorama Simulator::ObserveAt(const AgentState& state) {
  CheckPose(state.position, state.rotation, "state.position", "state.rotation");
  Stopwatch watch;
  Panorama p = RenderPanorama(*ray_scene_, state.position, state.Yaw(), config_.panorama);
  ++timings_.renders;
  timings_.render_seconds += watch.Seconds();
  return p;
}

Mesh ObstacleMesh(const NavObstacle& obstacle) {
  Mesh m;
  const uint32_t mat = m.AddMaterial("obstacle", Vec3f(0.8f, 0.3f, 0.25f));
  const TriangleLabel label{-1, m.ClassId("obstacle"), -1};
  if (obstacle.shape == NavObstacle::Shape::kCylinder) {
    m.AddCylinder(obstacle.base_center, obstacle.radius, obstacle.height, 24, mat, label);
  } else {
    m.AddBox(obstacle.box, mat, label);
  }
  return m;
}

int Simulator::AddObstacle(const NavObstacle& obstacle, bool visible) {
  CheckObstacle(obstacle);
  ObstacleIds ids;
  ids.nav = navmesh_.AddObstacle(obstacle);
  if (ids.nav < 0) {
    ThrowInput("", "obstacle",
               "this navmesh was loaded from a file without its source mesh, "
               "so dynamic obstacles cannot be carved into it");
  }
  if (visible) ids.ray = ray_scene_->AddObstacle(ObstacleMesh(obstacle));
  ids.shape = obstacle;
  obstacles_.push_back(ids);
  return static_cast<int>(obstacles_.size() - 1);
}

std::vector<NavObstacle> Simulator::Obstacles() const {
  std::vector<NavObstacle> out;
  for (const auto& o : obstacles_) {
    if (o) out.push_back(o->shape);
  }
  return out;
}

bool Simulator::RemoveObstacle(int id) {
  if (id < 0 || id >= static_cast<int>(obstacles_.size()) || !obstacles_[id]) return false;
  navmesh_.RemoveObstacle(obstacles_[id]->nav);
  if (obstacles_[id]->ray >= 0) ray_scene_->RemoveObstacle(obstacles_[id]->ray);
  obstacles_[id].reset();
  return true;
}

}  // namespace safevln
