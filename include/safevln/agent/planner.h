// The high-level planner interface of the ETPNav-style agent, and the reference teacher.
//
// Every planning step the agent builds a PlannerInput from the topological graph: an ordered
// node list [STOP, visited nodes (ascending id), live ghosts (ascending id)] with, per node, its
// graph id, step id, position features relative to the current pose (topo_graph.h
// PositionFeature layout: sin/cos relative heading, sin/cos elevation, Euclidean / 30, path
// distance / 30, path steps / 10; all zero for STOP) and whether it may be chosen (STOP and
// unblocked ghosts; visited nodes and blocked ghosts are masked), plus the pairwise graph path
// distances between the listed nodes (for a distance-biased graph transformer). A Planner
// returns one logit per listed node; masked entries are ignored by the agent (MaskedSoftmax,
// RankSelectable). The agent takes the argmax; STOP sends it back to the visited node with the
// highest stop probability first (bookkept by the agent).
//
// A learned planner (text encoder x graph transformer) implements Planner: Reset() receives
// the episode (encode the instruction once), Score() the graph. Embeddings are read from
// input.graph->node(id).embedding (visited: mean panorama embedding; ghost: mean view
// embedding; sizes are whatever the waypoint source produced).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "safevln/agent/topo_graph.h"
#include "safevln/data/episode.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/sim/simulator.h"

namespace safevln {

enum class PlannerNodeKind { kStop, kVisited, kGhost };

struct PlannerNode {
  PlannerNodeKind kind = PlannerNodeKind::kStop;
  int graph_id = -1;  // -1 for STOP
  // ETPNav's step ids: visited nodes their creation step + 1, ghosts and STOP 0.
  int step_id = 0;
  PositionFeatures position_features{};
  bool selectable = false;  // STOP and unblocked ghosts
};

struct PlannerInput {
  const TopoGraph* graph = nullptr;
  Vec3f position = Vec3f::Zero();  // current agent pose
  float yaw_rad = 0.0f;
  int planning_step = 0;  // 0-based
  const std::vector<int>* instruction_tokens = nullptr;  // R2R-CE ids, right-padded with 0
  std::vector<PlannerNode> nodes;  // [0] = STOP
  // nodes.size()^2 row-major graph path distances in metres between listed nodes (0 on the
  // diagonal and for every pair involving STOP; ghost-ghost pairs through their fronts).
  std::vector<float> pair_distances;

  int IndexOfGraphNode(int graph_id) const;  // -1 when not listed
};

// The input for the graph's current node. Requires graph.current() >= 0.
PlannerInput BuildPlannerInput(const TopoGraph& graph, const Vec3f& position, float yaw_rad,
                               int planning_step, const std::vector<int>* instruction_tokens);

class Planner {
 public:
  virtual ~Planner() = default;
  // Called once per episode after the simulator was reset. Learned planners must not look at
  // the goal; the teacher does.
  virtual void Reset(const Simulator& sim, const Episode& episode) {}
  // One logit per input.nodes entry.
  virtual std::vector<float> Score(const PlannerInput& input) = 0;
  virtual std::string Name() const = 0;
};

// Softmax over the selectable entries (others get probability 0).
std::vector<float> MaskedSoftmax(const std::vector<float>& logits, const PlannerInput& input);
// Selectable node indices by descending logit (ties: lower index first).
std::vector<int> RankSelectable(const std::vector<float>& logits, const PlannerInput& input);

struct TeacherConfig {
  float stop_distance_m = 1.5f;  // STOP when the geodesic to the goal is below this
  void Validate() const;
};

// The teacher's labels for one planning step: also the training targets of the learned
// planner (Safe-VLN: lambda1 on `best`, lambda2 = 0.2 on `second`).
struct TeacherTargets {
  bool stop = false;
  int best = -1;    // node index: 0 (STOP) when stop, else the ghost nearest to the goal
  int second = -1;  // the next ghost by geodesic (the nearest ghost when stop); -1 if none
  float current_distance_m = 0.0f;  // geodesic from the agent to the goal
  // Per node index: geodesic from the ghost's navmesh-snapped position to the goal (+inf for
  // STOP, visited nodes, blocked ghosts and unsnappable / disconnected ghosts).
  std::vector<float> ghost_distance_m;
};

// Ghosts with an infinite geodesic rank after the finite ones, by Euclidean distance to the
// goal. Ties go to the lower node index.
TeacherTargets ComputeTeacherTargets(const PlannerInput& input, const NavMesh& navmesh,
                                     const Vec3f& goal, const TeacherConfig& config = {});

// Logits that reproduce the teacher's ranking: STOP +1e4 when stopping else -1e6; ghosts
// -geodesic (finite) or -1e4 - Euclidean (unreachable).
std::vector<float> TeacherLogits(const TeacherTargets& targets, const PlannerInput& input,
                                 const Vec3f& goal);

// The privileged reference planner (uses the navmesh and the episode goal).
class TeacherPlanner : public Planner {
 public:
  explicit TeacherPlanner(const TeacherConfig& config = {});
  void Reset(const Simulator& sim, const Episode& episode) override;
  std::vector<float> Score(const PlannerInput& input) override;
  std::string Name() const override { return "teacher"; }
  const TeacherTargets& last_targets() const { return last_; }

 private:
  TeacherConfig config_;
  const NavMesh* navmesh_ = nullptr;
  Vec3f goal_ = Vec3f::Zero();
  TeacherTargets last_;
};

}  // namespace safevln
