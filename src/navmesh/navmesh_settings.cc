#include "safevln/navmesh/navmesh_settings.h"

#include <DetourNavMesh.h>

#include <cmath>
#include <string>

#include "safevln/core/error.h"

namespace safevln {
namespace {

void RequirePositive(const char* field, float v) {
  if (!(std::isfinite(v) && v > 0.0f)) throw ConfigError(field, "must be a finite value > 0");
}
void RequireNonNegative(const char* field, float v) {
  if (!(std::isfinite(v) && v >= 0.0f)) throw ConfigError(field, "must be a finite value >= 0");
}

}  // namespace

void NavMeshSettings::Validate() const {
  RequirePositive("navmesh.cell_size", cell_size);
  RequirePositive("navmesh.cell_height", cell_height);
  RequirePositive("navmesh.agent_height", agent_height);
  RequireNonNegative("navmesh.agent_radius", agent_radius);
  RequireNonNegative("navmesh.agent_max_climb", agent_max_climb);
  if (!(agent_max_slope_deg >= 0.0f && agent_max_slope_deg < 90.0f)) {
    throw ConfigError("navmesh.agent_max_slope_deg", "must be in [0, 90)");
  }
  RequireNonNegative("navmesh.region_min_size", region_min_size);
  RequireNonNegative("navmesh.region_merge_size", region_merge_size);
  RequireNonNegative("navmesh.edge_max_len", edge_max_len);
  RequireNonNegative("navmesh.edge_max_error", edge_max_error);
  if (verts_per_poly < 3 || verts_per_poly > DT_VERTS_PER_POLYGON) {
    throw ConfigError("navmesh.verts_per_poly",
                      "must be in [3, " + std::to_string(DT_VERTS_PER_POLYGON) + "]");
  }
  RequireNonNegative("navmesh.detail_sample_dist", detail_sample_dist);
  RequireNonNegative("navmesh.detail_sample_max_error", detail_sample_max_error);
  if (num_tiles != 1) throw ConfigError("navmesh.num_tiles", "only 1 (one tile) is supported");
  // 0x10 is habitat-sim's "disabled" flag, given to zero-area polygons.
  if (walkable_flag == 0 || (walkable_flag & 0x10) != 0) {
    throw ConfigError("navmesh.walkable_flag", "must be non-zero and must not contain 0x10");
  }
}

}  // namespace safevln
