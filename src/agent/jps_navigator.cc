#include "safevln/agent/jps_navigator.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/progress.h"
#include "safevln/grid/path.h"

namespace safevln {
namespace {

float HorizontalDistance(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

int SquaredCellDistance(Cell a, Cell b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

// Nearest cell to `goal` among those accepted by `ok` (first in row-major order on ties).
template <typename Pred>
std::optional<Cell> NearestCell(const OccupancyGrid& grid, Cell goal, Pred ok) {
  std::optional<Cell> best;
  int best_d = std::numeric_limits<int>::max();
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const int d = SquaredCellDistance({x, y}, goal);
      if (d < best_d && ok(Cell{x, y})) {
        best_d = d;
        best = Cell{x, y};
      }
    }
  }
  return best;
}

// Cells reachable from `start` with the planners' moves (8-connected, no corner cutting).
std::vector<uint8_t> ReachableCells(const OccupancyGrid& grid, Cell start) {
  std::vector<uint8_t> seen(static_cast<size_t>(grid.width()) * grid.height(), 0);
  std::deque<Cell> queue{start};
  seen[static_cast<size_t>(start.y) * grid.width() + start.x] = 1;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if ((dx == 0 && dy == 0) || !IsLegalMove(grid, c, n)) continue;
        uint8_t& s = seen[static_cast<size_t>(n.y) * grid.width() + n.x];
        if (!s) {
          s = 1;
          queue.push_back(n);
        }
      }
    }
  }
  return seen;
}

// The first waypoint at least `lookahead` from the agent (the origin), else the last one.
Vec2f LookAhead(const std::vector<Vec2f>& waypoints, float lookahead) {
  for (const Vec2f& w : waypoints) {
    if (w.norm() >= lookahead) return w;
  }
  return waypoints.back();
}

// Relative CCW yaw of an egocentric point (right, forward).
float RelativeYaw(const Vec2f& local) { return std::atan2(-local.x(), local.y()); }

class ActionRecorder {
 public:
  ActionRecorder(Simulator& sim, NavigationResult* result) : sim_(sim), result_(result) {
    result_->positions.push_back(sim.state().position);
  }
  StepResult Act(Action a) {
    const StepResult r = sim_.Step(a);
    ++result_->actions;
    result_->collisions += r.collided ? 1 : 0;
    result_->action_log.push_back(a);
    result_->positions.push_back(r.state.position);
    return r;
  }

 private:
  Simulator& sim_;
  NavigationResult* result_;
};

}  // namespace

void JpsNavigatorConfig::Validate() const {
  grid.Validate();
  if (!(goal_radius_m > 0.0f)) throw ConfigError("jps_navigator.goal_radius_m", "must be > 0");
  if (!(lookahead_m > 0.0f)) throw ConfigError("jps_navigator.lookahead_m", "must be > 0");
  if (max_forward_per_decision < 1) {
    throw ConfigError("jps_navigator.max_forward_per_decision", "must be >= 1");
  }
  if (max_actions < 1) throw ConfigError("jps_navigator.max_actions", "must be >= 1");
}

PanoramaGeometry GeometryOfPanorama(const PanoramaConfig& cfg) {
  PanoramaGeometry g;
  g.hfov_rad = static_cast<float>(DegToRad(cfg.hfov_deg));
  g.camera_height_m = cfg.camera_height_m;
  for (int i = 0; i < cfg.num_views; ++i) {
    g.view_yaw_rad.push_back(static_cast<float>(WrapAngle(-i * DegToRad(cfg.view_step_deg))));
  }
  return g;
}

std::vector<Action> TurnActions(float rel_yaw_rad, double turn_deg) {
  const long n = std::lround(WrapAngle(rel_yaw_rad) / DegToRad(turn_deg));
  return std::vector<Action>(static_cast<size_t>(std::labs(n)),
                             n > 0 ? Action::kTurnLeft : Action::kTurnRight);
}

JpsLocalPlanner::JpsLocalPlanner(const PanoramaConfig& panorama, const EgocentricGridConfig& grid)
    : builder_(GeometryOfPanorama(panorama), panorama.depth_resolution, panorama.depth_resolution,
               grid),
      grid_(builder_.EmptyGrid()) {}

std::optional<Cell> JpsLocalPlanner::GoalCell(const Vec2f& target_local, bool* substituted) {
  // Pull targets outside the grid back along the ray to the centre of the outermost ring.
  const float half = static_cast<float>(0.5 * grid_.width() * grid_.cell_size());
  const float limit = half - static_cast<float>(0.5 * grid_.cell_size());
  const float extent = std::max(std::fabs(target_local.x()), std::fabs(target_local.y()));
  Vec2f t = target_local;
  *substituted = extent > limit;
  if (*substituted) t *= limit / extent;
  std::optional<Cell> cell = grid_.WorldToCell(t);
  if (!cell) return std::nullopt;
  if (!grid_.Passable(*cell)) {
    *substituted = true;
    cell = NearestCell(grid_, *cell, [&](Cell c) { return grid_.Passable(c); });
  }
  return cell;
}

std::optional<JpsLocalPlanner::Plan> JpsLocalPlanner::PlanTo(const std::vector<ImageF>& depth,
                                                             const Vec2f& target_local,
                                                             int free_cells) {
  Stopwatch watch;
  builder_.Build(depth, &grid_);
  grid_us_ = 1e6 * watch.Seconds();
  watch.Reset();
  const Cell start = builder_.AgentCell();
  // The agent stands there, so the cell is free whatever the inflation says.
  for (int dy = -free_cells; dy <= free_cells; ++dy) {
    for (int dx = -free_cells; dx <= free_cells; ++dx) {
      if (grid_.InBounds(start.x + dx, start.y + dy)) {
        grid_.SetBlocked(start.x + dx, start.y + dy, false);
      }
    }
  }
  Plan plan;
  std::optional<Cell> goal = GoalCell(target_local, &plan.goal_substituted);
  std::optional<Path> path;
  if (goal) path = jps_.Plan(grid_, start, *goal);
  if (!path && goal) {
    const std::vector<uint8_t> reach = ReachableCells(grid_, start);
    goal = NearestCell(grid_, *goal, [&](Cell c) {
      return reach[static_cast<size_t>(c.y) * grid_.width() + c.x] != 0;
    });
    plan.goal_substituted = true;
    if (goal && *goal != start) path = jps_.Plan(grid_, start, *goal);
  }
  plan_us_ = 1e6 * watch.Seconds();
  if (!path || path->cells.size() < 2) return std::nullopt;
  plan.goal_cell = *goal;
  plan.waypoints.push_back(Vec2f::Zero());
  for (size_t i = 1; i < path->cells.size(); ++i) {
    plan.waypoints.push_back(grid_.CellCenter(path->cells[i]));
  }
  if (!plan.goal_substituted) plan.waypoints.back() = target_local;
  return plan;
}

std::optional<Vec2f> JpsLocalPlanner::AimPoint(const std::vector<ImageF>& depth,
                                               const Vec2f& target_local, float lookahead_m,
                                               int free_cells) {
  const auto plan = PlanTo(depth, target_local, free_cells);
  if (!plan) return std::nullopt;
  return LookAhead(plan->waypoints, lookahead_m);
}

NavigationResult NavigateTo(Simulator& sim, const Vec3f& target, const JpsNavigatorConfig& config) {
  config.Validate();
  PanoramaConfig pano_cfg = sim.config().panorama;
  pano_cfg.modalities = kModalityDepth;
  JpsLocalPlanner planner(pano_cfg, config.grid);
  const float step = sim.config().forward_step_m;
  NavigationResult result;
  ActionRecorder rec(sim, &result);
  Panorama pano;
  while (result.actions < config.max_actions && !sim.episode_over()) {
    const AgentState state = sim.state();
    if (HorizontalDistance(state.position, target) < config.goal_radius_m) break;
    Stopwatch watch;
    RenderPanorama(sim.ray_scene(), state.position, state.Yaw(), pano_cfg, &pano);
    result.render_time_us += 1e6 * watch.Seconds();
    const Vec2f target_local = WorldToEgocentric(state.position, state.Yaw(), target);
    const auto plan = planner.PlanTo(pano.depth, target_local);
    ++result.decisions;
    result.grid_time_us += planner.last_grid_us();
    result.planning_time_us += planner.last_plan_us();
    if (!plan) ++result.failed_plans;
    // Without a plan, head straight for the target: better than standing still.
    const Vec2f aim = plan ? LookAhead(plan->waypoints, config.lookahead_m) : target_local;
    for (Action a : TurnActions(RelativeYaw(aim), sim.config().turn_angle_deg)) {
      if (result.actions >= config.max_actions) break;
      rec.Act(a);
    }
    const long wanted = std::lround(aim.norm() / step);
    const int forward =
        static_cast<int>(std::clamp<long>(wanted, 1, config.max_forward_per_decision));
    for (int i = 0; i < forward && result.actions < config.max_actions; ++i) {
      if (rec.Act(Action::kMoveForward).collided) break;  // replan from the deviated pose
    }
  }
  result.final_distance_m = HorizontalDistance(sim.state().position, target);
  result.reached = result.final_distance_m < config.goal_radius_m;
  return result;
}

NavigationResult NavigateStraight(Simulator& sim, const Vec3f& target, float goal_radius_m) {
  NavigationResult result;
  ActionRecorder rec(sim, &result);
  const AgentState state = sim.state();
  result.decisions = 1;
  const float rel = static_cast<float>(YawTowards(state.position, target) - state.Yaw());
  for (Action a : TurnActions(rel, sim.config().turn_angle_deg)) rec.Act(a);
  const float d = HorizontalDistance(state.position, target);
  const int steps = static_cast<int>(std::floor(d / sim.config().forward_step_m));
  for (int i = 0; i < steps && !sim.episode_over(); ++i) rec.Act(Action::kMoveForward);
  result.final_distance_m = HorizontalDistance(sim.state().position, target);
  result.reached = result.final_distance_m < goal_radius_m;
  return result;
}

}  // namespace safevln
