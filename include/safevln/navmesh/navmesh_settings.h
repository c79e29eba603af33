// Recast build parameters. Defaults are Habitat's (habitat-sim NavMeshSettings::setDefaults), so
// a navmesh built here matches the ones the R2R-CE baselines were evaluated on.
#pragma once

#include <cstdint>

namespace safevln {

struct NavMeshSettings {
  float cell_size = 0.05f;    // xz voxel size (m)
  float cell_height = 0.2f;   // y voxel size (m)
  float agent_height = 1.5f;  // m
  float agent_radius = 0.1f;  // m; walkable area is eroded by this
  float agent_max_climb = 0.2f;     // m
  float agent_max_slope_deg = 45.0f;
  float region_min_size = 20.0f;    // voxels; min region area = size^2 cells
  float region_merge_size = 20.0f;  // voxels
  float edge_max_len = 12.0f;       // m (Habitat divides by cell size)
  float edge_max_error = 1.3f;      // voxels
  int verts_per_poly = 6;
  float detail_sample_dist = 6.0f;       // x cell_size; < 0.9 disables detail sampling
  float detail_sample_max_error = 1.0f;  // x cell_height
  bool filter_low_hanging_obstacles = true;
  bool filter_ledge_spans = true;
  bool filter_walkable_low_height_spans = true;
  int num_tiles = 1;                     // only single-tile builds are supported
  uint16_t walkable_flag = 0x01;         // Detour polygon flag of walkable polygons

  // Throws ConfigError naming the first out-of-range field.
  void Validate() const;
};

}  // namespace safevln
