// Running whole scenario sets through the planners: correctness against the published optimal
// lengths and mean time per query (used by `safevln grid solve` and `safevln bench safety`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/rng.h"
#include "safevln/grid/movingai.h"
#include "safevln/grid/occupancy_grid.h"

namespace safevln {

enum class GridAlgorithm { kAStar, kJps };

const char* GridAlgorithmName(GridAlgorithm algo);  // "astar" / "jps"
// Parses "astar" / "jps"; returns false for anything else.
bool ParseGridAlgorithm(const std::string& name, GridAlgorithm* algo);

// A query counts as a mismatch when no path is found or the length differs from
// optimal_length by more than kScenarioRelTolerance (relative). Scenarios with a non-finite
// optimal length (unknown) are not checked.
inline constexpr double kScenarioRelTolerance = 1e-5;

struct ScenarioMismatch {
  int line = 0;  // .scen line number
  double expected_length = 0.0;
  std::optional<double> computed_length;  // empty: no path found
  bool unterminated_line = false;         // GridScenario::unterminated
};

struct ScenarioRunResult {
  size_t queries = 0;
  size_t mismatches = 0;
  double total_us = 0.0;  // planning time only, summed over all queries
  double mean_us = 0.0;
  std::vector<ScenarioMismatch> mismatch_list;  // in .scen order
};

// Runs every scenario once (plus `repeats - 1` timed repetitions; the mismatch count is from the
// first pass) with one reused planner.
ScenarioRunResult RunScenarios(const OccupancyGrid& grid,
                               const std::vector<GridScenario>& scenarios, GridAlgorithm algo,
                               int repeats = 1);

struct GridBenchResult {
  size_t queries = 0;
  double astar_mean_us = 0.0;
  double jps_mean_us = 0.0;
  double speedup = 0.0;  // astar_mean_us / jps_mean_us
  size_t astar_mismatches = 0;
  size_t jps_mismatches = 0;
};

// A* and JPS over the same scenarios, each timed over `repeats` passes.
GridBenchResult BenchmarkScenarios(const OccupancyGrid& grid,
                                   const std::vector<GridScenario>& scenarios, int repeats = 5);

// A width x height grid where each cell is blocked with probability `density`.
OccupancyGrid RandomGrid(int width, int height, double density, Rng& rng);
// `count` queries between uniformly drawn passable cells (optimal_length = NaN: unknown, goals
// may be unreachable). The grid must have at least one passable cell.
std::vector<GridScenario> RandomQueries(const OccupancyGrid& grid, size_t count, Rng& rng);

}  // namespace safevln
