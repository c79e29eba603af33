#include "safevln/eval/safety_bench.h"

#include <algorithm>
#include <cmath>

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/error.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/grid/astar.h"
#include "safevln/grid/egocentric_grid.h"
#include "safevln/grid/grid_bench.h"
#include "safevln/grid/jps.h"
#include "safevln/grid/movingai.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/panorama.h"
#include "safevln/safety/heatmap.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {
namespace {

// A softmax-like heatmap (positive, sums to 1) as the predictor would output.
Heatmap RandomHeatmap(Rng& rng) {
  Heatmap h;
  double sum = 0.0;
  for (float& v : h.data) sum += v = static_cast<float>(std::exp(4.0 * rng.Uniform()));
  for (float& v : h.data) v = static_cast<float>(v / sum);
  return h;
}

// Milliseconds of the fastest of `repeats` calls of fn: the machine is shared, and the
// minimum is the estimate least disturbed by preemption.
template <typename Fn>
double TimeMs(int repeats, Fn fn) {
  double best = INFINITY;
  for (int i = 0; i < repeats; ++i) {
    Stopwatch watch;
    fn();
    best = std::min(best, watch.Seconds());
  }
  return 1e3 * best;
}

struct PoseTimes {
  double render_lidar = 0, lidar2d = 0, lidar3d = 0, mask = 0, fusion_nms = 0;
  double render_grid = 0, grid = 0;
};

struct EgoPlanStats {
  size_t plans = 0, mismatches = 0;
  double jps_us = 0, astar_us = 0;
};

// Plans from the agent cell to `count` random free cells with both planners.
void TimeEgoPlans(const OccupancyGrid& grid, Cell start, int count, int repeats, Rng& rng,
                  JpsPlanner* jps, AStarPlanner* astar, EgoPlanStats* stats) {
  std::vector<Cell> free_cells;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.Passable(x, y) && Cell{x, y} != start) free_cells.push_back({x, y});
    }
  }
  if (free_cells.empty()) return;
  std::vector<Cell> goals(count);
  for (Cell& g : goals) g = free_cells[rng.UniformInt(free_cells.size())];
  std::vector<double> jps_len(count, -1.0), astar_len(count, -1.0);
  stats->jps_us += 1e3 * TimeMs(repeats, [&] {
                     for (int i = 0; i < count; ++i) {
                       if (const auto p = jps->Plan(grid, start, goals[i])) jps_len[i] = p->length;
                     }
                   });
  stats->astar_us += 1e3 * TimeMs(repeats, [&] {
                       for (int i = 0; i < count; ++i) {
                         if (const auto p = astar->Plan(grid, start, goals[i]))
                           astar_len[i] = p->length;
                       }
                     });
  for (int i = 0; i < count; ++i) {
    if (std::fabs(jps_len[i] - astar_len[i]) > 1e-6 * std::max(1.0, astar_len[i])) {
      ++stats->mismatches;
    }
  }
  stats->plans += count;
}

// Best of kMapRounds rounds per planner (see TimeMs for why the minimum).
MovingAiBenchRow BenchMap(const MovingAiBenchMap& m, int repeats) {
  constexpr int kMapRounds = 3;
  const OccupancyGrid grid = ReadMovingAiMap(m.map_path);
  const std::vector<GridScenario> scen = ReadMovingAiScenarios(m.scen_path, grid);
  MovingAiBenchRow row;
  row.name = m.name;
  row.astar_us = row.jps_us = INFINITY;
  for (int round = 0; round < kMapRounds; ++round) {
    const GridBenchResult r = BenchmarkScenarios(grid, scen, repeats);
    row.queries = r.queries;
    row.astar_us = std::min(row.astar_us, r.astar_mean_us);
    row.jps_us = std::min(row.jps_us, r.jps_mean_us);
    row.mismatches = r.astar_mismatches + r.jps_mismatches;
  }
  row.speedup = row.jps_us > 0.0 ? row.astar_us / row.jps_us : 0.0;
  return row;
}

}  // namespace

std::vector<MovingAiBenchMap> StandardMovingAiMaps(const std::string& dir) {
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  return {{"arena", d + "arena.map", d + "arena.map.scen"},
          {"maze-32-32-2", d + "maze-32-32-2.map", d + "maze-32-32-2-even-1.scen"},
          {"room-32-32-4", d + "room-32-32-4.map", d + "room-32-32-4-even-1.scen"}};
}

void SafetyBenchConfig::Validate() const {
  if (poses < 1) throw ConfigError("safety_bench.poses", "must be >= 1");
  if (repeats < 1) throw ConfigError("safety_bench.repeats", "must be >= 1");
  if (plans_per_pose < 1) throw ConfigError("safety_bench.plans_per_pose", "must be >= 1");
  if (render_threads < 1) throw ConfigError("safety_bench.render_threads", "must be >= 1");
  if (scenario_repeats < 1) throw ConfigError("safety_bench.scenario_repeats", "must be >= 1");
}

SafetyBenchResult RunSafetyBench(const Mesh& mesh, const SafetyBenchConfig& config) {
  config.Validate();
  SafetyBenchResult r;
  r.poses = config.poses;
  r.triangles = mesh.NumTriangles();
  const NavMesh nav = NavMesh::Build(mesh);
  const RayScene scene(mesh);
  Rng rng(config.seed);

  PanoramaConfig lidar_cfg;  // 12 x 256^2 depth
  lidar_cfg.camera_height_m = 1.0f;
  lidar_cfg.render.num_threads = config.render_threads;
  PanoramaConfig grid_cfg = lidar_cfg;
  grid_cfg.camera_height_m = 1.25f;
  const PanoramaGeometry lidar_geom = GeometryOfPanorama(lidar_cfg);
  const DepthLidar lidar(lidar_geom, lidar_cfg.depth_resolution, lidar_cfg.depth_resolution);
  const EgocentricGridBuilder builder(GeometryOfPanorama(grid_cfg), grid_cfg.depth_resolution,
                                      grid_cfg.depth_resolution);
  JpsPlanner jps;
  AStarPlanner astar;
  EgoPlanStats ego;
  PoseTimes t;
  Panorama pano;
  OccupancyGrid grid = builder.EmptyGrid();
  double blocked = 0.0;
  RenderPanorama(scene, nav.RandomNavigablePoint(rng, 0), 0.0f, lidar_cfg, &pano);  // warm-up
  for (int i = 0; i < config.poses; ++i) {
    const Vec3f pos = nav.RandomNavigablePoint(rng, 0);
    const float yaw = static_cast<float>(rng.Uniform(-kPi, kPi));
    const Heatmap heatmap = RandomHeatmap(rng);
    const int n = config.repeats;
    t.render_lidar += TimeMs(1, [&] { RenderPanorama(scene, pos, yaw, lidar_cfg, &pano); });
    LaserScan s2, s3;
    t.lidar2d += TimeMs(n, [&] { s2 = lidar.Scan2D(pano.depth); });
    t.lidar3d += TimeMs(n, [&] { s3 = lidar.Scan3D(pano.depth); });
    PolarGrid mask;
    t.mask += TimeMs(n, [&] { mask = FuseMasks(OccupancyMask(s2), OccupancyMask(s3)); });
    std::vector<HeatmapPeak> peaks;
    t.fusion_nms += TimeMs(n, [&] { peaks = HeatmapNms(FuseHeatmap(heatmap, mask)); });
    t.render_grid += TimeMs(1, [&] { RenderPanorama(scene, pos, yaw, grid_cfg, &pano); });
    t.grid += TimeMs(n, [&] { builder.Build(pano.depth, &grid); });
    blocked += static_cast<double>(grid.CountBlocked()) / (grid.width() * grid.height());
    const Cell start = builder.AgentCell();
    grid.SetBlocked(start.x, start.y, false);
    TimeEgoPlans(grid, start, config.plans_per_pose, n, rng, &jps, &astar, &ego);
  }
  const double p = config.poses;
  r.render_lidar_ms = t.render_lidar / p;
  r.lidar2d_ms = t.lidar2d / p;
  r.lidar3d_ms = t.lidar3d / p;
  r.mask_ms = t.mask / p;
  r.fusion_nms_ms = t.fusion_nms / p;
  r.render_grid_ms = t.render_grid / p;
  r.ego_grid_ms = t.grid / p;
  r.ego_blocked_fraction = blocked / p;
  r.ego_plans = ego.plans;
  r.ego_length_mismatches = ego.mismatches;
  if (ego.plans > 0) {
    r.jps_us_per_plan = ego.jps_us / ego.plans;
    r.astar_us_per_plan = ego.astar_us / ego.plans;
    r.ego_speedup = r.jps_us_per_plan > 0 ? r.astar_us_per_plan / r.jps_us_per_plan : 0.0;
  }
  for (const MovingAiBenchMap& m : config.maps) {
    r.maps.push_back(BenchMap(m, config.scenario_repeats));
    r.min_map_speedup = r.maps.size() == 1 ? r.maps.back().speedup
                                           : std::min(r.min_map_speedup, r.maps.back().speedup);
  }
  return r;
}

}  // namespace safevln
