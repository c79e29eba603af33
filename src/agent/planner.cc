#include "safevln/agent/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/safety/candidate_ranking.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Path distance between two listed graph nodes (either kind).
float PairDistance(const TopoGraph& g, int a, int b) {
  if (a == b) return 0.0f;
  const bool ga = g.node(a).kind == NodeKind::kGhost, gb = g.node(b).kind == NodeKind::kGhost;
  if (!ga) return g.PathDistance(a, b);
  if (!gb) return g.PathDistance(b, a);
  float best = kInf;
  for (int f : g.node(a).front_nodes) {
    best =
        std::min(best, EdgeLength(g.node(a).position, g.node(f).position) + g.PathDistance(f, b));
  }
  return best;
}

}  // namespace

int PlannerInput::IndexOfGraphNode(int graph_id) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].graph_id == graph_id && nodes[i].kind != PlannerNodeKind::kStop) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

PlannerInput BuildPlannerInput(const TopoGraph& graph, const Vec3f& position, float yaw_rad,
                               int planning_step, const std::vector<int>* instruction_tokens) {
  SAFEVLN_CHECK(graph.current() >= 0);
  PlannerInput in;
  in.graph = &graph;
  in.position = position;
  in.yaw_rad = yaw_rad;
  in.planning_step = planning_step;
  in.instruction_tokens = instruction_tokens;
  PlannerNode stop;
  stop.selectable = true;
  in.nodes.push_back(stop);
  for (int id : graph.VisitedIds()) {
    PlannerNode n;
    n.kind = PlannerNodeKind::kVisited;
    n.graph_id = id;
    n.step_id = graph.node(id).created_step + 1;
    n.position_features = graph.Features(id, position, yaw_rad);
    in.nodes.push_back(n);
  }
  for (int id : graph.GhostIds()) {
    PlannerNode n;
    n.kind = PlannerNodeKind::kGhost;
    n.graph_id = id;
    n.position_features = graph.Features(id, position, yaw_rad);
    n.selectable = !graph.node(id).blocked;
    in.nodes.push_back(n);
  }
  const size_t n = in.nodes.size();
  in.pair_distances.assign(n * n, 0.0f);
  for (size_t i = 1; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      float d = PairDistance(graph, in.nodes[i].graph_id, in.nodes[j].graph_id);
      if (!std::isfinite(d)) {
        d = EdgeLength(graph.node(in.nodes[i].graph_id).position,
                       graph.node(in.nodes[j].graph_id).position);
      }
      in.pair_distances[i * n + j] = in.pair_distances[j * n + i] = d;
    }
  }
  return in;
}

std::vector<float> MaskedSoftmax(const std::vector<float>& logits, const PlannerInput& input) {
  SAFEVLN_CHECK(logits.size() == input.nodes.size());
  float mx = -kInf;
  for (size_t i = 0; i < logits.size(); ++i) {
    if (input.nodes[i].selectable) mx = std::max(mx, logits[i]);
  }
  std::vector<float> p(logits.size(), 0.0f);
  double sum = 0.0;
  for (size_t i = 0; i < logits.size(); ++i) {
    if (!input.nodes[i].selectable) continue;
    p[i] = std::exp(logits[i] - mx);
    sum += p[i];
  }
  for (float& v : p) v = static_cast<float>(v / sum);
  return p;
}

std::vector<int> RankSelectable(const std::vector<float>& logits, const PlannerInput& input) {
  SAFEVLN_CHECK(logits.size() == input.nodes.size());
  std::vector<bool> selectable(input.nodes.size());
  for (size_t i = 0; i < input.nodes.size(); ++i) selectable[i] = input.nodes[i].selectable;
  return RankCandidates(logits, selectable);
}

void TeacherConfig::Validate() const {
  if (!(stop_distance_m >= 0.0f)) throw ConfigError("teacher.stop_distance_m", "must be >= 0");
}

TeacherTargets ComputeTeacherTargets(const PlannerInput& input, const NavMesh& navmesh,
                                     const Vec3f& goal, const TeacherConfig& config) {
  TeacherTargets t;
  t.current_distance_m = navmesh.GeodesicDistance(input.position, goal);
  t.stop = t.current_distance_m < config.stop_distance_m;
  t.ghost_distance_m.assign(input.nodes.size(), kInf);
  std::vector<int> ghosts;
  std::vector<float> euclid(input.nodes.size(), kInf);
  for (size_t i = 0; i < input.nodes.size(); ++i) {
    const PlannerNode& n = input.nodes[i];
    if (n.kind != PlannerNodeKind::kGhost || !n.selectable) continue;
    const Vec3f& p = input.graph->node(n.graph_id).position;
    if (const auto snapped = navmesh.Snap(p)) {
      t.ghost_distance_m[i] = navmesh.GeodesicDistance(*snapped, goal);
    }
    euclid[i] = (p - goal).norm();
    ghosts.push_back(static_cast<int>(i));
  }
  std::stable_sort(ghosts.begin(), ghosts.end(), [&](int a, int b) {
    const bool fa = std::isfinite(t.ghost_distance_m[a]), fb = std::isfinite(t.ghost_distance_m[b]);
    if (fa != fb) return fa;
    return fa ? t.ghost_distance_m[a] < t.ghost_distance_m[b] : euclid[a] < euclid[b];
  });
  if (t.stop) {
    t.best = 0;
    if (!ghosts.empty()) t.second = ghosts[0];
  } else if (ghosts.empty()) {
    t.best = 0;  // nothing left to explore: STOP is the only choice
  } else {
    t.best = ghosts[0];
    if (ghosts.size() > 1) t.second = ghosts[1];
  }
  return t;
}

std::vector<float> TeacherLogits(const TeacherTargets& t, const PlannerInput& input,
                                 const Vec3f& goal) {
  std::vector<float> logits(input.nodes.size(), -1e6f);
  logits[0] = t.best == 0 ? 1e4f : -1e6f;
  for (size_t i = 1; i < input.nodes.size(); ++i) {
    const PlannerNode& n = input.nodes[i];
    if (n.kind != PlannerNodeKind::kGhost) continue;
    const float d = t.ghost_distance_m[i];
    logits[i] =
        std::isfinite(d) ? -d : -1e4f - (input.graph->node(n.graph_id).position - goal).norm();
  }
  return logits;
}

TeacherPlanner::TeacherPlanner(const TeacherConfig& config) : config_(config) {
  config_.Validate();
}

void TeacherPlanner::Reset(const Simulator& sim, const Episode& episode) {
  SAFEVLN_CHECK(!episode.goals.empty());
  navmesh_ = &sim.navmesh();
  goal_ = episode.goals.front().position;
}

std::vector<float> TeacherPlanner::Score(const PlannerInput& input) {
  SAFEVLN_CHECK(navmesh_ != nullptr);
  last_ = ComputeTeacherTargets(input, *navmesh_, goal_, config_);
  return TeacherLogits(last_, input, goal_);
}

}  // namespace safevln
