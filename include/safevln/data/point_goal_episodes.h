// R2R-CE-format point-goal episodes for any scene a user brings (GLB, OBJ, PLY, IFC): starts and
// goals on the largest navmesh island, the navmesh shortest path as reference path, and the
// greedy geodesic follower's ground truth. There is no instruction beyond a fixed sentence, so
// these episodes exercise navigation and collisions, not language grounding.
#pragma once

#include <cstdint>
#include <string>

#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"

namespace safevln {

struct PointGoalConfig {
  int count = 50;
  uint64_t seed = 1;
  float min_geodesic_m = 5.0f;
  float max_geodesic_m = 20.0f;
  std::string instruction = "walk to the goal and stop there.";
  void Validate() const;
};

struct PointGoalSet {
  EpisodeFile episodes;
  GroundTruth gt;
};

// `mesh_path` is read from disk; `scene_id` is what the episodes store (relative to the
// --scenes-dir the evaluator will be given). Uses `<stem>.navmesh` when it exists. Throws
// InputError when the scene has no navigable area or too few start/goal pairs exist.
PointGoalSet GeneratePointGoalEpisodes(const std::string& mesh_path, const std::string& scene_id,
                                       const PointGoalConfig& config);

}  // namespace safevln
