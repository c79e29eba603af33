// The "ETPNav w/ JPS" baseline's per-step planning cost: the 50 x 50 egocentric grid from a
// rendered 12 x 256^2 depth panorama, and JPS (vs A*) plans on it, at poses of the standard
// seed-1 house.
#include <benchmark/benchmark.h>

#include <vector>

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/rng.h"
#include "safevln/grid/astar.h"
#include "safevln/grid/egocentric_grid.h"
#include "safevln/grid/jps.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/panorama.h"
#include "safevln/scene/house_generator.h"

namespace safevln {
namespace {

struct Fixture {
  static constexpr int kPoses = 8;
  PanoramaConfig pano_cfg;
  std::vector<std::vector<ImageF>> depth;  // one panorama per pose
  std::vector<OccupancyGrid> grids;
  std::vector<std::vector<Cell>> goals;  // random free cells per grid
  Cell start;

  Fixture() {
    Rng house_rng(DeriveSeed(1, 0));
    const Mesh house = GenerateHouse(HouseConfig(), house_rng);
    const NavMesh nav = NavMesh::Build(house);
    const RayScene scene(house);
    const EgocentricGridBuilder builder = Builder();
    start = builder.AgentCell();
    Rng rng(1);
    for (int i = 0; i < kPoses; ++i) {
      const Vec3f p = nav.RandomNavigablePoint(rng, 0);
      depth.push_back(
          RenderPanorama(scene, p, static_cast<float>(rng.Uniform(-kPi, kPi)), pano_cfg).depth);
      grids.push_back(builder.Build(depth.back()));
      grids.back().SetBlocked(start.x, start.y, false);
      std::vector<Cell> free_cells;
      for (int y = 0; y < 50; ++y) {
        for (int x = 0; x < 50; ++x) {
          if (grids.back().Passable(x, y)) free_cells.push_back({x, y});
        }
      }
      goals.emplace_back();
      for (int k = 0; k < 16; ++k) {
        goals.back().push_back(free_cells[rng.UniformInt(free_cells.size())]);
      }
    }
  }
  EgocentricGridBuilder Builder() const {
    return EgocentricGridBuilder(GeometryOfPanorama(pano_cfg), pano_cfg.depth_resolution,
                                 pano_cfg.depth_resolution);
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

void BM_EgocentricGridBuild(benchmark::State& state) {
  const EgocentricGridBuilder builder = F().Builder();
  OccupancyGrid grid = builder.EmptyGrid();
  size_t i = 0;
  for (auto _ : state) {
    builder.Build(F().depth[i++ % F().depth.size()], &grid);
    benchmark::DoNotOptimize(grid.padded_data());
  }
}
BENCHMARK(BM_EgocentricGridBuild)->Unit(benchmark::kMicrosecond);

template <typename Planner>
void PlanOnEgocentricGrids(benchmark::State& state) {
  Planner planner;
  size_t i = 0;
  for (auto _ : state) {
    const size_t g = (i / 16) % F().grids.size();
    benchmark::DoNotOptimize(planner.Plan(F().grids[g], F().start, F().goals[g][i % 16]));
    ++i;
  }
}

void BM_JpsEgocentricPlan(benchmark::State& state) { PlanOnEgocentricGrids<JpsPlanner>(state); }
BENCHMARK(BM_JpsEgocentricPlan)->Unit(benchmark::kMicrosecond);

void BM_AStarEgocentricPlan(benchmark::State& state) { PlanOnEgocentricGrids<AStarPlanner>(state); }
BENCHMARK(BM_AStarEgocentricPlan)->Unit(benchmark::kMicrosecond);

// One decision of the navigator without rendering: grid + goal selection + JPS.
void BM_JpsLocalPlannerDecision(benchmark::State& state) {
  JpsLocalPlanner planner(F().pano_cfg);
  size_t i = 0;
  for (auto _ : state) {
    const Vec2f target(1.5f * static_cast<float>(i % 3) - 1.5f, 2.5f);
    benchmark::DoNotOptimize(planner.PlanTo(F().depth[i % F().depth.size()], target));
    ++i;
  }
}
BENCHMARK(BM_JpsLocalPlannerDecision)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safevln
