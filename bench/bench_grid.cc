// A* vs Jump Point Search on the MovingAI maps (all scenarios) and on Safe-VLN's 50x50
// egocentric grid size with ~25 % random obstacles. Targets: JPS < 100 us per plan on 50x50,
// JPS >= 3x faster than A* on the MovingAI maps.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/grid/astar.h"
#include "safevln/grid/grid_bench.h"
#include "safevln/grid/jps.h"
#include "safevln/grid/movingai.h"

namespace safevln {
namespace {

struct Workload {
  OccupancyGrid grid;
  std::vector<GridScenario> queries;
};

const Workload& MovingAi(int which) {
  static const std::vector<Workload> all = [] {
    const std::string dir = std::string(SAFEVLN_SHARED_DATA) + "/movingai/";
    const char* files[][2] = {{"arena.map", "arena.map.scen"},
                              {"maze-32-32-2.map", "maze-32-32-2-even-1.scen"},
                              {"room-32-32-4.map", "room-32-32-4-even-1.scen"}};
    std::vector<Workload> w;
    for (const auto& f : files) {
      OccupancyGrid g = ReadMovingAiMap(dir + f[0]);
      auto q = ReadMovingAiScenarios(dir + f[1], g);
      w.push_back({std::move(g), std::move(q)});
    }
    return w;
  }();
  return all[which];
}

const Workload& Egocentric50() {
  static const Workload w = [] {
    Rng rng(50);
    OccupancyGrid g = RandomGrid(50, 50, 0.25, rng);
    auto q = RandomQueries(g, 1000, rng);
    return Workload{std::move(g), std::move(q)};
  }();
  return w;
}

// One benchmark iteration = one query; items/s is queries per second.
template <typename Planner>
void RunQueries(benchmark::State& state, const Workload& w) {
  Planner planner;
  size_t i = 0, found = 0;
  for (auto _ : state) {
    const GridScenario& q = w.queries[i];
    const auto path = planner.Plan(w.grid, q.start, q.goal);
    found += path.has_value();
    benchmark::DoNotOptimize(path);
    if (++i == w.queries.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["found_frac"] =
      benchmark::Counter(static_cast<double>(found) / static_cast<double>(state.iterations()));
}

void BM_AStar_MovingAi(benchmark::State& s) { RunQueries<AStarPlanner>(s, MovingAi(s.range(0))); }
void BM_Jps_MovingAi(benchmark::State& s) { RunQueries<JpsPlanner>(s, MovingAi(s.range(0))); }
void BM_AStar_Random50(benchmark::State& s) { RunQueries<AStarPlanner>(s, Egocentric50()); }
void BM_Jps_Random50(benchmark::State& s) { RunQueries<JpsPlanner>(s, Egocentric50()); }

// arg 0 = arena, 1 = maze-32-32-2, 2 = room-32-32-4
BENCHMARK(BM_AStar_MovingAi)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Jps_MovingAi)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AStar_Random50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Jps_Random50)->Unit(benchmark::kMicrosecond);

// The library summary used by `safevln bench safety`: whole scenario sets, mean us per query.
void BM_BenchmarkScenarios_Summary(benchmark::State& state) {
  const Workload& w = MovingAi(state.range(0));
  GridBenchResult r;
  for (auto _ : state) r = BenchmarkScenarios(w.grid, w.queries, 3);
  state.counters["astar_us"] = r.astar_mean_us;
  state.counters["jps_us"] = r.jps_mean_us;
  state.counters["speedup"] = r.speedup;
  state.counters["mismatches"] = static_cast<double>(r.astar_mismatches + r.jps_mismatches);
}
BENCHMARK(BM_BenchmarkScenarios_Summary)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
