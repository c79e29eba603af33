// ETPNav's topological graph (references.md section 8): visited nodes (true pose, mean panorama
// embedding, creation step), the current node, ghost nodes (mean of the candidate position
// estimates, mean embedding, the visited "front" nodes that saw them), all-pairs shortest paths
// over the visited nodes (ghosts connect through their front nodes) and the per-node position
// features the planner consumes.
//
// Node ids are one id space shared by visited and ghost nodes, assigned in creation order
// (0, 1, 2, ...) and never reused; removed ghosts keep their id slot (GraphNode::removed).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "safevln/core/math.h"

namespace safevln {

struct TopoGraphConfig {
  // Localisation (pose -> visited node), candidate -> visited edge, candidate -> ghost merge.
  float merge_radius_m = 0.5f;
  // A new visited node absorbs (removes) the ghosts within merge_radius_m of it: the agent
  // stands there now, so they are no longer unexplored.
  bool absorb_ghosts = true;
  // Re-selection blocks (ghost, front node) pairs (BlockGhostFrom). A blocked pair says "the
  // straight leg from this front node hit something", not "the ghost is unreachable": when a
  // later candidate merges into the ghost from a visited node that is not a blocked front,
  // that node becomes a new, unblocked front and the ghost is selectable again (routed through
  // it). Off: a pair-blocked ghost stays blocked once all its fronts at the time were blocked.
  bool unblock_on_new_front = true;
  void Validate() const;  // throws ConfigError
};

enum class NodeKind { kVisited, kGhost };

struct GraphNode {
  int id = -1;
  NodeKind kind = NodeKind::kVisited;
  // Visited: the pose where the node was created (localisation does not move it).
  // Ghost: running mean of the position estimates merged into it.
  Vec3f position = Vec3f::Zero();
  // Running mean of the embeddings merged into the node (visited: panorama embeddings of every
  // visit; ghost: view embeddings of every estimate). Any size; empty when none were given.
  std::vector<float> embedding;
  int num_observations = 0;  // visits (visited) or estimates (ghost) averaged so far
  int created_step = 0;
  std::vector<int> front_nodes;  // ghost only: ids of the visited nodes that saw it, ascending
  // Ghost only: not selectable. True when blocked_everywhere, or when every front node is in
  // blocked_fronts (re-selection stalls; see TopoGraphConfig::unblock_on_new_front).
  bool blocked = false;
  bool blocked_everywhere = false;  // BlockGhost (dynamic event): no front node helps
  std::vector<int> blocked_fronts;  // BlockGhostFrom: fronts whose leg to the ghost stalled
  bool removed = false;  // ghost only: visited, absorbed or deleted
};

// One candidate waypoint seen from the current node.
struct CandidateObservation {
  Vec3f position = Vec3f::Zero();
  std::vector<float> embedding;
};

enum class CandidateOutcome { kVisitedEdge, kGhostMerged, kGhostNew };
struct CandidateUpdate {
  CandidateOutcome outcome = CandidateOutcome::kGhostNew;
  int node_id = -1;  // the visited node linked, or the ghost merged into / created
};

// Position features of a node relative to the agent pose, in this order.
enum PositionFeature : int {
  kFeatSinHeading = 0,  // relative heading: CCW from the agent's forward direction
  kFeatCosHeading,
  kFeatSinElevation,  // elevation: atan2(dy, horizontal distance)
  kFeatCosElevation,
  kFeatEuclidean,     // 3-D Euclidean distance / 30
  kFeatPathDistance,  // graph path distance from the current node / 30
  kFeatPathSteps,     // graph path edges from the current node / 10
  kPositionFeatureSize
};
using PositionFeatures = std::array<float, kPositionFeatureSize>;

class TopoGraph {
 public:
  explicit TopoGraph(const TopoGraphConfig& config = {});

  void Clear();

  // Localises the agent: within merge_radius_m of a visited node (nearest wins) the pose
  // becomes that node (its embedding mean is updated); otherwise a new visited node is created
  // (absorbing nearby ghosts, see TopoGraphConfig). Either way an edge (3-D Euclidean length)
  // joins the previous current node and the new one when they differ. Returns the current id.
  int UpdateCurrent(const Vec3f& position, const std::vector<float>& embedding, int step);

  // Adds the candidates seen from the current node, in order: within merge_radius_m of a
  // visited node (nearest) -> an edge from the current node to it; else within merge_radius_m
  // of a live ghost (nearest) -> merged into it (running mean of position and embedding, the
  // current node added to its fronts); else a new ghost fronted by the current node.
  // Requires a current node.
  std::vector<CandidateUpdate> AddCandidates(const std::vector<CandidateObservation>& cands,
                                             int step);

  void RemoveGhost(int id);
  // Blocks the ghost for every route (a dynamic obstacle appeared at it).
  void BlockGhost(int id);
  // Blocks the ghost for routes through visited node `front` (one of its front nodes); the
  // ghost stays selectable, routed through its other fronts, until all of them are blocked.
  void BlockGhostFrom(int id, int front);
  // Drops every per-front block (not the BlockGhost ones): the fallback when no other ghost
  // is left to try. Returns the number of ghosts that became selectable.
  int ClearFrontBlocks();

  int current() const { return current_; }
  const GraphNode& node(int id) const;
  int num_nodes() const { return static_cast<int>(nodes_.size()); }  // slots, removed included
  // Ids in ascending order.
  std::vector<int> VisitedIds() const;
  std::vector<int> GhostIds(bool include_blocked = true) const;  // live ghosts only
  // Neighbouring visited nodes of a visited node with edge lengths, ascending id.
  std::vector<std::pair<int, float>> Edges(int visited_id) const;

  // Shortest paths (Floyd-Warshall over the visited nodes, recomputed lazily after changes).
  // `to` may be a visited node or a live ghost; for a ghost the path runs through the front
  // node f minimising d(from, f) + |f - ghost|. +inf / -1 / empty when unreachable.
  float PathDistance(int from_visited, int to) const;
  int PathSteps(int from_visited, int to) const;
  // Node ids from `from_visited` to `to` inclusive (ghost last when `to` is a ghost).
  std::vector<int> Path(int from_visited, int to) const;
  // The front node of `ghost` used by PathDistance from `from_visited` (fronts in
  // blocked_fronts are skipped while an unblocked one exists); -1 when unreachable.
  int NearestFront(int from_visited, int ghost) const;

  // Features of node `id` for an agent at `position` with yaw `yaw_rad`, paths measured from
  // the current node. Unreachable nodes get the Euclidean distance as path distance and 0
  // steps.
  PositionFeatures Features(int id, const Vec3f& position, float yaw_rad) const;

 private:
  int NearestWithin(NodeKind kind, const Vec3f& p) const;
  int NewNode(NodeKind kind, const Vec3f& p, const std::vector<float>& emb, int step);
  void AddEdge(int a, int b);
  void EnsurePaths() const;
  int Dense(int visited_id) const;

  TopoGraphConfig config_;
  std::vector<GraphNode> nodes_;
  std::vector<std::vector<std::pair<int, float>>> edges_;  // per node id (visited only)
  int current_ = -1;

  // All-pairs shortest paths over the visited nodes, dense index = order of creation.
  mutable bool paths_dirty_ = true;
  mutable std::vector<int> dense_of_id_;   // -1 for ghosts
  mutable std::vector<int> id_of_dense_;
  mutable std::vector<float> dist_;        // n x n
  mutable std::vector<int> hops_;          // n x n, edges along the shortest path
  mutable std::vector<int> next_;          // n x n, next dense node from i toward j
};

// 3-D Euclidean length, the edge weight of the graph.
inline float EdgeLength(const Vec3f& a, const Vec3f& b) { return (a - b).norm(); }

// Running mean update: mean += (x - mean) / n, where n counts x. An empty mean takes x.
void UpdateRunningMean(std::vector<float>* mean, const std::vector<float>& x, int n);

}  // namespace safevln
