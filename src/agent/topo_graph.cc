#include "safevln/agent/topo_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

void TopoGraphConfig::Validate() const {
  if (!(merge_radius_m > 0.0f)) throw ConfigError("graph.merge_radius_m", "must be > 0");
}

void UpdateRunningMean(std::vector<float>* mean, const std::vector<float>& x, int n) {
  if (x.empty()) return;
  if (mean->empty() || n <= 1) {
    *mean = x;
    return;
  }
  SAFEVLN_CHECK(mean->size() == x.size());
  const float w = 1.0f / static_cast<float>(n);
  for (size_t i = 0; i < x.size(); ++i) (*mean)[i] += (x[i] - (*mean)[i]) * w;
}

TopoGraph::TopoGraph(const TopoGraphConfig& config) : config_(config) { config_.Validate(); }

void TopoGraph::Clear() {
  nodes_.clear();
  edges_.clear();
  current_ = -1;
  paths_dirty_ = true;
}

const GraphNode& TopoGraph::node(int id) const {
  SAFEVLN_CHECK(id >= 0 && id < num_nodes());
  return nodes_[id];
}

int TopoGraph::NewNode(NodeKind kind, const Vec3f& p, const std::vector<float>& emb, int step) {
  GraphNode n;
  n.id = num_nodes();
  n.kind = kind;
  n.position = p;
  n.embedding = emb;
  n.num_observations = 1;
  n.created_step = step;
  nodes_.push_back(std::move(n));
  edges_.emplace_back();
  if (kind == NodeKind::kVisited) paths_dirty_ = true;
  return nodes_.back().id;
}

int TopoGraph::NearestWithin(NodeKind kind, const Vec3f& p) const {
  int best = -1;
  float best_d = config_.merge_radius_m;
  for (const GraphNode& n : nodes_) {
    if (n.kind != kind || n.removed) continue;
    const float d = (n.position - p).norm();
    if (d <= best_d && (best < 0 || d < best_d)) {
      best = n.id;
      best_d = d;
    }
  }
  return best;
}

void TopoGraph::AddEdge(int a, int b) {
  if (a == b) return;
  const float w = EdgeLength(nodes_[a].position, nodes_[b].position);
  auto upsert = [&](int from, int to) {
    auto& list = edges_[from];
    auto it = std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.first == to; });
    if (it == list.end()) {
      list.emplace_back(to, w);
      std::sort(list.begin(), list.end());
    }
  };
  upsert(a, b);
  upsert(b, a);
  paths_dirty_ = true;
}

int TopoGraph::UpdateCurrent(const Vec3f& position, const std::vector<float>& embedding,
                             int step) {
  const int previous = current_;
  int id = NearestWithin(NodeKind::kVisited, position);
  if (id >= 0) {
    GraphNode& n = nodes_[id];
    UpdateRunningMean(&n.embedding, embedding, ++n.num_observations);
  } else {
    id = NewNode(NodeKind::kVisited, position, embedding, step);
    if (config_.absorb_ghosts) {
      for (GraphNode& g : nodes_) {
        if (g.kind == NodeKind::kGhost && !g.removed &&
            (g.position - position).norm() <= config_.merge_radius_m) {
          g.removed = true;
        }
      }
    }
  }
  current_ = id;
  if (previous >= 0) AddEdge(previous, id);
  return id;
}

std::vector<CandidateUpdate> TopoGraph::AddCandidates(
    const std::vector<CandidateObservation>& cands, int step) {
  SAFEVLN_CHECK(current_ >= 0);
  std::vector<CandidateUpdate> out;
  for (const CandidateObservation& c : cands) {
    const int visited = NearestWithin(NodeKind::kVisited, c.position);
    if (visited >= 0) {
      AddEdge(current_, visited);
      out.push_back({CandidateOutcome::kVisitedEdge, visited});
      continue;
    }
    const int ghost = NearestWithin(NodeKind::kGhost, c.position);
    if (ghost >= 0) {
      GraphNode& g = nodes_[ghost];
      ++g.num_observations;
      g.position += (c.position - g.position) / static_cast<float>(g.num_observations);
      UpdateRunningMean(&g.embedding, c.embedding, g.num_observations);
      auto& f = g.front_nodes;
      if (std::find(f.begin(), f.end(), current_) == f.end()) {
        f.push_back(current_);
        std::sort(f.begin(), f.end());
        // Seen from a new place: the stalled legs from the old fronts say nothing about it.
        if (config_.unblock_on_new_front && !g.blocked_everywhere) g.blocked = false;
      }
      out.push_back({CandidateOutcome::kGhostMerged, ghost});
      continue;
    }
    const int id = NewNode(NodeKind::kGhost, c.position, c.embedding, step);
    nodes_[id].front_nodes = {current_};
    out.push_back({CandidateOutcome::kGhostNew, id});
  }
  return out;
}

void TopoGraph::RemoveGhost(int id) {
  SAFEVLN_CHECK(node(id).kind == NodeKind::kGhost);
  nodes_[id].removed = true;
}

void TopoGraph::BlockGhost(int id) {
  SAFEVLN_CHECK(node(id).kind == NodeKind::kGhost);
  nodes_[id].blocked = true;
  nodes_[id].blocked_everywhere = true;
}

void TopoGraph::BlockGhostFrom(int id, int front) {
  SAFEVLN_CHECK(node(id).kind == NodeKind::kGhost);
  GraphNode& g = nodes_[id];
  auto& b = g.blocked_fronts;
  if (std::find(b.begin(), b.end(), front) == b.end()) {
    b.push_back(front);
    std::sort(b.begin(), b.end());
  }
  g.blocked = g.blocked_everywhere ||
              std::all_of(g.front_nodes.begin(), g.front_nodes.end(), [&](int f) {
                return std::binary_search(b.begin(), b.end(), f);
              });
}

int TopoGraph::ClearFrontBlocks() {
  int freed = 0;
  for (GraphNode& g : nodes_) {
    if (g.kind != NodeKind::kGhost || g.removed || g.blocked_everywhere) continue;
    freed += g.blocked ? 1 : 0;
    g.blocked = false;
    g.blocked_fronts.clear();
  }
  return freed;
}

std::vector<int> TopoGraph::VisitedIds() const {
  std::vector<int> ids;
  for (const GraphNode& n : nodes_) {
    if (n.kind == NodeKind::kVisited) ids.push_back(n.id);
  }
  return ids;
}

std::vector<int> TopoGraph::GhostIds(bool include_blocked) const {
  std::vector<int> ids;
  for (const GraphNode& n : nodes_) {
    if (n.kind == NodeKind::kGhost && !n.removed && (include_blocked || !n.blocked)) {
      ids.push_back(n.id);
    }
  }
  return ids;
}

std::vector<std::pair<int, float>> TopoGraph::Edges(int visited_id) const {
  SAFEVLN_CHECK(node(visited_id).kind == NodeKind::kVisited);
  return edges_[visited_id];
}

void TopoGraph::EnsurePaths() const {
  if (!paths_dirty_) return;
  dense_of_id_.assign(nodes_.size(), -1);
  id_of_dense_.clear();
  for (const GraphNode& n : nodes_) {
    if (n.kind != NodeKind::kVisited) continue;
    dense_of_id_[n.id] = static_cast<int>(id_of_dense_.size());
    id_of_dense_.push_back(n.id);
  }
  const size_t n = id_of_dense_.size();
  dist_.assign(n * n, kInf);
  hops_.assign(n * n, -1);
  next_.assign(n * n, -1);
  for (size_t i = 0; i < n; ++i) {
    dist_[i * n + i] = 0.0f;
    hops_[i * n + i] = 0;
    next_[i * n + i] = static_cast<int>(i);
    for (const auto& [to, w] : edges_[id_of_dense_[i]]) {
      const size_t j = dense_of_id_[to];
      dist_[i * n + j] = w;
      hops_[i * n + j] = 1;
      next_[i * n + j] = static_cast<int>(j);
    }
  }
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < n; ++i) {
      if (dist_[i * n + k] == kInf) continue;
      for (size_t j = 0; j < n; ++j) {
        const float d = dist_[i * n + k] + dist_[k * n + j];
        if (d < dist_[i * n + j]) {
          dist_[i * n + j] = d;
          hops_[i * n + j] = hops_[i * n + k] + hops_[k * n + j];
          next_[i * n + j] = next_[i * n + k];
        }
      }
    }
  }
  paths_dirty_ = false;
}

int TopoGraph::Dense(int visited_id) const {
  SAFEVLN_CHECK(node(visited_id).kind == NodeKind::kVisited);
  EnsurePaths();
  return dense_of_id_[visited_id];
}

int TopoGraph::NearestFront(int from_visited, int ghost) const {
  const GraphNode& g = node(ghost);
  SAFEVLN_CHECK(g.kind == NodeKind::kGhost);
  const int i = Dense(from_visited);
  const size_t n = id_of_dense_.size();
  int best = -1;
  float best_d = kInf;
  const auto& b = g.blocked_fronts;
  const bool any_open = std::any_of(g.front_nodes.begin(), g.front_nodes.end(), [&](int f) {
    return !std::binary_search(b.begin(), b.end(), f);
  });
  for (int f : g.front_nodes) {
    if (any_open && std::binary_search(b.begin(), b.end(), f)) continue;
    const float d = dist_[i * n + Dense(f)] + EdgeLength(nodes_[f].position, g.position);
    if (d < best_d) {
      best_d = d;
      best = f;
    }
  }
  return best;
}

float TopoGraph::PathDistance(int from_visited, int to) const {
  const int i = Dense(from_visited);
  const size_t n = id_of_dense_.size();
  if (node(to).kind == NodeKind::kVisited) return dist_[i * n + Dense(to)];
  const int f = NearestFront(from_visited, to);
  if (f < 0) return kInf;
  return dist_[i * n + Dense(f)] + EdgeLength(nodes_[f].position, nodes_[to].position);
}

int TopoGraph::PathSteps(int from_visited, int to) const {
  const int i = Dense(from_visited);
  const size_t n = id_of_dense_.size();
  if (node(to).kind == NodeKind::kVisited) return hops_[i * n + Dense(to)];
  const int f = NearestFront(from_visited, to);
  return f < 0 ? -1 : hops_[i * n + Dense(f)] + 1;
}

std::vector<int> TopoGraph::Path(int from_visited, int to) const {
  const bool ghost = node(to).kind == NodeKind::kGhost;
  const int target = ghost ? NearestFront(from_visited, to) : to;
  if (target < 0) return {};
  const size_t n = id_of_dense_.size();
  int i = Dense(from_visited);
  const int j = Dense(target);
  if (next_[i * n + j] < 0) return {};
  std::vector<int> path{from_visited};
  while (i != j) {
    i = next_[i * n + j];
    path.push_back(id_of_dense_[i]);
  }
  if (ghost) path.push_back(to);
  return path;
}

PositionFeatures TopoGraph::Features(int id, const Vec3f& position, float yaw_rad) const {
  const GraphNode& n = node(id);
  const Vec3f d = n.position - position;
  const float horizontal = std::hypot(d.x(), d.z());
  const float euclid = d.norm();
  float heading = 0.0f, elevation = 0.0f;
  if (euclid > 1e-6f) {
    // Forward is -z at yaw 0 and yaw grows CCW, so a point at yaw t lies along (-sin t, -cos t).
    heading = static_cast<float>(WrapAngle(std::atan2(-d.x(), -d.z()) - yaw_rad));
    elevation = std::atan2(d.y(), horizontal);
  }
  float path = euclid;
  int steps = 0;
  if (current_ >= 0) {
    const float p = PathDistance(current_, id);
    if (std::isfinite(p)) {
      path = p;
      steps = PathSteps(current_, id);
    }
  }
  PositionFeatures f;
  f[kFeatSinHeading] = std::sin(heading);
  f[kFeatCosHeading] = std::cos(heading);
  f[kFeatSinElevation] = std::sin(elevation);
  f[kFeatCosElevation] = std::cos(elevation);
  f[kFeatEuclidean] = euclid / 30.0f;
  f[kFeatPathDistance] = path / 30.0f;
  f[kFeatPathSteps] = static_cast<float>(steps) / 10.0f;
  return f;
}

}  // namespace safevln
