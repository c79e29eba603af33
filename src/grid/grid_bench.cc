#include "safevln/grid/grid_bench.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "safevln/core/check.h"
#include "safevln/grid/astar.h"
#include "safevln/grid/jps.h"

namespace safevln {
namespace {

bool Matches(const std::optional<Path>& path, double optimal) {
  if (!std::isfinite(optimal)) return true;
  if (!path) return false;
  return std::abs(path->length - optimal) <= kScenarioRelTolerance * std::max(1.0, optimal);
}

template <typename Planner>
ScenarioRunResult Run(Planner& planner, const OccupancyGrid& grid,
                      const std::vector<GridScenario>& scenarios, int repeats) {
  SAFEVLN_CHECK(repeats >= 1);
  ScenarioRunResult r;
  r.queries = scenarios.size();
  std::vector<std::optional<Path>> paths(scenarios.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < scenarios.size(); ++i) {
    paths[i] = planner.Plan(grid, scenarios[i].start, scenarios[i].goal);
  }
  for (int rep = 1; rep < repeats; ++rep) {
    for (const GridScenario& s : scenarios) planner.Plan(grid, s.start, s.goal);
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < scenarios.size(); ++i) {
    if (!Matches(paths[i], scenarios[i].optimal_length)) {
      ++r.mismatches;
      ScenarioMismatch m;
      m.line = scenarios[i].line;
      m.expected_length = scenarios[i].optimal_length;
      if (paths[i]) m.computed_length = paths[i]->length;
      m.unterminated_line = scenarios[i].unterminated;
      r.mismatch_list.push_back(m);
    }
  }
  r.total_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / repeats;
  r.mean_us = r.queries > 0 ? r.total_us / static_cast<double>(r.queries) : 0.0;
  return r;
}

}  // namespace

const char* GridAlgorithmName(GridAlgorithm algo) {
  return algo == GridAlgorithm::kAStar ? "astar" : "jps";
}

bool ParseGridAlgorithm(const std::string& name, GridAlgorithm* algo) {
  if (name == "astar") {
    *algo = GridAlgorithm::kAStar;
  } else if (name == "jps") {
    *algo = GridAlgorithm::kJps;
  } else {
    return false;
  }
  return true;
}

ScenarioRunResult RunScenarios(const OccupancyGrid& grid,
                               const std::vector<GridScenario>& scenarios, GridAlgorithm algo,
                               int repeats) {
  if (algo == GridAlgorithm::kAStar) {
    AStarPlanner planner;
    return Run(planner, grid, scenarios, repeats);
  }
  JpsPlanner planner;
  return Run(planner, grid, scenarios, repeats);
}

GridBenchResult BenchmarkScenarios(const OccupancyGrid& grid,
                                   const std::vector<GridScenario>& scenarios, int repeats) {
  const ScenarioRunResult a = RunScenarios(grid, scenarios, GridAlgorithm::kAStar, repeats);
  const ScenarioRunResult j = RunScenarios(grid, scenarios, GridAlgorithm::kJps, repeats);
  GridBenchResult r;
  r.queries = scenarios.size();
  r.astar_mean_us = a.mean_us;
  r.jps_mean_us = j.mean_us;
  r.speedup = j.mean_us > 0 ? a.mean_us / j.mean_us : 0.0;
  r.astar_mismatches = a.mismatches;
  r.jps_mismatches = j.mismatches;
  return r;
}

OccupancyGrid RandomGrid(int width, int height, double density, Rng& rng) {
  OccupancyGrid grid(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (rng.Bernoulli(density)) grid.SetBlocked(x, y);
    }
  }
  return grid;
}

std::vector<GridScenario> RandomQueries(const OccupancyGrid& grid, size_t count, Rng& rng) {
  std::vector<Cell> free;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.Passable(x, y)) free.push_back({x, y});
    }
  }
  SAFEVLN_CHECK(!free.empty());
  std::vector<GridScenario> queries(count);
  for (size_t i = 0; i < count; ++i) {
    GridScenario& q = queries[i];
    q.map_width = grid.width();
    q.map_height = grid.height();
    q.start = free[rng.UniformInt(free.size())];
    q.goal = free[rng.UniformInt(free.size())];
    q.optimal_length = std::numeric_limits<double>::quiet_NaN();
    q.line = static_cast<int>(i + 1);
  }
  return queries;
}

}  // namespace safevln
