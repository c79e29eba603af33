// Speed of Safe-VLN's collision-avoidance geometry per decision step, and of the JPS baseline
// (what `safevln bench safety` prints): at random navigable poses of a scene, the LiDAR from a
// rendered depth panorama, the occupancy masks, heatmap fusion + NMS, the egocentric grid and
// JPS vs A* plans on it; plus JPS vs A* on MovingAI benchmark maps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "safevln/scene/mesh.h"

namespace safevln {

struct MovingAiBenchMap {
  std::string name;
  std::string map_path;
  std::string scen_path;
};

// The three maps shipped in `dir` (shared data movingai/): arena, maze-32-32-2, room-32-32-4.
std::vector<MovingAiBenchMap> StandardMovingAiMaps(const std::string& dir);

struct SafetyBenchConfig {
  int poses = 20;  // random navigable poses (largest island)
  // Timed repetitions of each per-pose operation (and plan set); the fastest counts, as the
  // estimate least disturbed by other load on the machine.
  int repeats = 10;
  int plans_per_pose = 20;  // egocentric plans from the agent cell to random free cells
  int render_threads = 2;
  int scenario_repeats = 5;  // passes over each MovingAI scenario set (best of 3 rounds)
  uint64_t seed = 1;
  std::vector<MovingAiBenchMap> maps;  // may be empty
  void Validate() const;               // throws ConfigError
};

struct MovingAiBenchRow {
  std::string name;
  size_t queries = 0;
  double astar_us = 0.0;  // mean per query
  double jps_us = 0.0;
  double speedup = 0.0;   // astar_us / jps_us
  size_t mismatches = 0;  // A* + JPS queries off the published optimal length
};

struct SafetyBenchResult {
  int poses = 0;
  size_t triangles = 0;
  // Per decision step: mean over poses of the fastest repetition.
  double render_lidar_ms = 0.0;  // 12 x 256^2 depth panorama at 1.0 m (reported separately)
  double lidar2d_ms = 0.0;       // 2-D LiDAR (1440 beams) from those views
  double lidar3d_ms = 0.0;       // 3-D LiDAR (+-11.25 deg) from the same views
  double mask_ms = 0.0;          // 2-D and 3-D occupancy masks + their fusion
  double fusion_nms_ms = 0.0;    // H* = norm(H + delta M), then NMS to <= 5 candidates
  double render_grid_ms = 0.0;   // depth panorama at the 1.25 m camera
  double ego_grid_ms = 0.0;      // 50 x 50 egocentric grid from it
  // Per plan on the egocentric grids.
  size_t ego_plans = 0;
  double jps_us_per_plan = 0.0;
  double astar_us_per_plan = 0.0;
  double ego_speedup = 0.0;
  size_t ego_length_mismatches = 0;   // JPS vs A* path lengths (must be 0)
  double ego_blocked_fraction = 0.0;  // mean fraction of blocked cells
  std::vector<MovingAiBenchRow> maps;
  double min_map_speedup = 0.0;  // over maps (0 without maps)
};

// Deterministic poses and queries for a seed; the times are wall-clock.
SafetyBenchResult RunSafetyBench(const Mesh& mesh, const SafetyBenchConfig& config);

}  // namespace safevln
