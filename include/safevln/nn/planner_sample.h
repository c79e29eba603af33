// One planning step of the learned planner as plain data (no torch): what the graph looked
// like (node embeddings, step ids, position features, pairwise path distances, which nodes may
// be chosen), the instruction tokens and the teacher's labels. The agent module fills these
// from a PlannerInput (learned_planner.h); the rollouts of `safevln train agent` store them so
// that training epochs need no rendering.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace safevln {

constexpr int kPlannerPositionFeatures = 7;  // topo_graph.h PositionFeature layout

struct PlannerSample {
  // Per node, node 0 = STOP (empty or zero embedding), then visited nodes, then ghosts. Every
  // non-empty embedding has the same size; empty ones count as zeros.
  std::vector<std::vector<float>> node_embeddings;
  std::vector<std::array<float, kPlannerPositionFeatures>> position_features;
  std::vector<int> step_ids;          // visited: creation step + 1; ghosts and STOP: 0
  std::vector<uint8_t> selectable;    // STOP and unblocked ghosts
  std::vector<float> pair_distances;  // n x n row-major path distances in metres
  std::vector<int> tokens;            // instruction ids (trailing padding may be present)
  int best = -1;    // teacher: node index of the target (0 = STOP); -1 = unlabelled
  int second = -1;  // teacher: second-best ghost (Safe-VLN lambda2 term); -1 = none

  int num_nodes() const { return static_cast<int>(step_ids.size()); }
  // Aborts (SAFEVLN_CHECK) when the per-node arrays disagree in size.
  void CheckConsistent() const;
};

// Instruction tokens without the right padding (pad id 0), at most max_tokens kept.
std::vector<int> TrimTokens(const std::vector<int>& tokens, int max_tokens);

// Compact binary file of samples (magic "SVPLSMP1"), written atomically. Embeddings are stored
// as float32; Load throws InputError on a wrong magic or a truncated file.
void SavePlannerSamples(const std::string& path, const std::vector<PlannerSample>& samples);
std::vector<PlannerSample> LoadPlannerSamples(const std::string& path);
// The same bytes in memory (e.g. to send samples between processes); `path` names the source
// in errors.
std::string EncodePlannerSamples(const std::vector<PlannerSample>& samples);
std::vector<PlannerSample> DecodePlannerSamples(const std::string& bytes, const std::string& path);

}  // namespace safevln
