// Training and evaluation samples of the waypoint predictor (references.md section 7): houses
// with navigation graphs, one sample per (viewpoint, rendered yaw) with the depth panorama, the
// ground-truth neighbour waypoints and the per-heading obstacle ranges, kept in a compact
// versioned binary cache. Torch-free: the trainer turns samples into tensors.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/core/math.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/house_generator.h"
#include "safevln/scene/mesh.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

// A house with its viewpoint graph. Viewpoint positions are navmesh floor points.
struct WaypointHouse {
  std::string name;
  Mesh mesh;
  std::shared_ptr<NavMesh> navmesh;
  std::vector<Vec3f> floor;
  std::vector<std::vector<int>> neighbours;  // unobstructed (walkable straight) edges
};

// The houses of a benchmark split (`safevln gen benchmark` layout): scenes named by the
// episodes of <root>/<split>/<split>.json.gz, graph from scenes/<n>/<n>_connectivity.json,
// navmesh from scenes/<n>/<n>.navmesh. Camera positions are turned into floor points by
// subtracting the viewpoint's `height` (1.385 m when absent) and snapping. max_houses <= 0:
// all. Throws InputError on missing files.
std::vector<WaypointHouse> LoadBenchmarkHouses(const std::string& root, const std::string& split,
                                               int max_houses = 0);

// Stand-alone houses when no benchmark is on disk: GenerateHouse with seed DeriveSeed(seed, i),
// a Recast navmesh, viewpoints Poisson-disk sampled on island 0 (min_spacing_m apart, at least
// 0.25 m from the navmesh edge when possible) and edges between viewpoints at most max_edge_m
// apart that straight non-sliding moves connect in both directions (as BuildNavGraph).
struct GeneratedHousesConfig {
  int count = 6;
  uint64_t seed = 1;
  float min_spacing_m = 1.5f;
  float max_edge_m = 3.0f;
  HouseConfig house;
  void Validate() const;  // throws ConfigError
};
std::vector<WaypointHouse> GenerateWaypointHouses(const GeneratedHousesConfig& config);

struct WaypointSampleConfig {
  int resolution = 64;            // square depth views
  float camera_height_m = 1.25f;  // depth camera above the floor (the agent's rig)
  int yaws_per_viewpoint = 2;     // random agent yaws rendered per viewpoint
  float jitter_m = 0.1f;          // horizontal jitter of the floor point (0 = exact)
  float min_target_m = 0.25f;     // neighbours within [min, max] become targets
  float max_target_m = 3.25f;
  uint64_t seed = 1;
  int max_viewpoints_per_house = 0;  // 0 = all
  void Validate() const;             // throws ConfigError
  nlohmann::json ToJson() const;
};

// A ground-truth waypoint around the agent.
struct PolarTarget {
  float cw_rad = 0.0f;  // clockwise from the agent heading, [0, 2 pi)
  float distance_m = 0.0f;
};

struct WaypointSample {
  int house = 0;                // index into WaypointDataset::house_names
  int viewpoint = 0;            // index into the house's floor points
  Vec3f floor = Vec3f::Zero();  // where the panorama was rendered (jittered, snapped)
  float yaw_rad = 0.0f;
  std::vector<uint8_t> depth;  // num_views * res * res, round(depth * 255), view-major
  std::vector<PolarTarget> targets;
  // Free distance along each heading row (stepping 0.25 m without sliding), 0 .. 3.25 m.
  std::array<float, PolarGrid::kNumHeadings> obstacle_range{};
};

struct WaypointDataset {
  static constexpr uint32_t kCacheVersion = 1;
  static constexpr int kNumViews = 12;
  nlohmann::json source;  // config + house names that produced it (compared on reuse)
  int resolution = 64;
  std::vector<std::string> house_names;
  std::vector<WaypointSample> samples;
};

// Targets of a viewpoint's graph neighbours seen from `floor` with heading `yaw_rad`.
std::vector<PolarTarget> NeighbourTargets(const WaypointHouse& house, int viewpoint,
                                          const Vec3f& floor, float yaw_rad,
                                          const WaypointSampleConfig& config);

// Free distance along each of the 120 heading rows from `floor`: steps of 0.25 m with
// NavMesh::TryStep without sliding until a step ends > 1 cm short; capped at 3.25 m.
std::array<float, PolarGrid::kNumHeadings> HeadingObstacleRanges(const NavMesh& navmesh,
                                                                 const Vec3f& floor, float yaw_rad);

// A cell of range bin `range_bin` lies beyond the free range `obstacle_range_m` of its row
// (TargetHeatmap zeroes such cells).
inline bool BeyondFreeRange(int range_bin, float obstacle_range_m) {
  return PolarGrid::RangeOfColumn(range_bin) > obstacle_range_m + 1e-4f;
}

struct TargetHeatmapConfig {
  float sigma_heading_bins = 1.0f;
  float sigma_range_bins = 2.0f;
  float peak = 10.0f;
};
// The CWP target: each target one-hot in its (heading, range) cell (range bin
// round(d / 0.25) - 1 clamped to 0..11), Gaussian-smoothed (circular in heading; max over
// targets), scaled to `peak`; cells whose range exceeds the obstacle range of their row zeroed.
PolarGrid TargetHeatmap(const std::vector<PolarTarget>& targets,
                        const std::array<float, PolarGrid::kNumHeadings>& obstacle_range,
                        const TargetHeatmapConfig& config = {});

// Renders all samples of `houses` (ray tracing with render_threads threads).
WaypointDataset BuildWaypointDataset(const std::vector<WaypointHouse>& houses,
                                     const WaypointSampleConfig& config, int render_threads = 2,
                                     bool progress = true);

// Depth views of a sample as images (values in [0, 1]).
std::vector<ImageF> SampleDepthViews(const WaypointDataset& data, const WaypointSample& s);

void SaveWaypointCache(const std::string& path, const WaypointDataset& data);
// Throws InputError on a wrong magic/version or truncated file.
WaypointDataset LoadWaypointCache(const std::string& path);
// Loads `path` when it exists and was built from `source`, else builds from `houses()` (only
// called then), saves and returns it.
WaypointDataset LoadOrBuildWaypointCache(const std::string& path,
                                         const std::function<std::vector<WaypointHouse>()>& houses,
                                         const WaypointSampleConfig& config,
                                         const nlohmann::json& source, int render_threads,
                                         bool progress);

}  // namespace safevln
