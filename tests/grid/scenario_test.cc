#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <ostream>
#include <string>

#include "safevln/grid/astar.h"
#include "safevln/grid/grid_bench.h"
#include "safevln/grid/jps.h"
#include "safevln/grid/movingai.h"
#include "safevln/grid/path.h"

namespace safevln {
namespace {

const std::string kData = std::string(SAFEVLN_SHARED_DATA) + "/movingai/";

struct Benchmark {
  const char* map;
  const char* scen;
};
const Benchmark kBenchmarks[] = {{"arena.map", "arena.map.scen"},
                                 {"maze-32-32-2.map", "maze-32-32-2-even-1.scen"},
                                 {"room-32-32-4.map", "room-32-32-4-even-1.scen"}};

void PrintTo(const Benchmark& b, std::ostream* os) { *os << b.scen; }

class MovingAiScenarios : public testing::TestWithParam<Benchmark> {};

TEST_P(MovingAiScenarios, BothPlannersReproduceEveryOptimalLength) {
  const OccupancyGrid g = ReadMovingAiMap(kData + GetParam().map);
  const auto scenarios = ReadMovingAiScenarios(kData + GetParam().scen, g);
  ASSERT_GT(scenarios.size(), 100u);
  AStarPlanner astar;
  JpsPlanner jps;
  for (const GridScenario& s : scenarios) {
    SCOPED_TRACE("line " + std::to_string(s.line));
    const auto a = astar.Plan(g, s.start, s.goal);
    const auto j = jps.Plan(g, s.start, s.goal);
    ASSERT_TRUE(a.has_value());
    ASSERT_TRUE(j.has_value());
    const double tol = kScenarioRelTolerance * std::max(1.0, s.optimal_length);
    EXPECT_NEAR(a->length, s.optimal_length, tol);
    EXPECT_NEAR(j->length, s.optimal_length, tol);
    EXPECT_NEAR(j->length, a->length, 1e-9);
    std::string why;
    EXPECT_TRUE(IsValidPath(g, j->cells, &why)) << why;
    EXPECT_TRUE(IsValidPath(g, a->cells, &why)) << why;
    EXPECT_NEAR(SummedLength(j->cells), j->length, 1e-9);
    EXPECT_NEAR(SummedLength(a->cells), a->length, 1e-9);
  }
}

TEST_P(MovingAiScenarios, RunScenariosCountsQueriesAndMismatches) {
  const OccupancyGrid g = ReadMovingAiMap(kData + GetParam().map);
  auto scenarios = ReadMovingAiScenarios(kData + GetParam().scen, g);
  for (const GridAlgorithm algo : {GridAlgorithm::kAStar, GridAlgorithm::kJps}) {
    const ScenarioRunResult r = RunScenarios(g, scenarios, algo);
    EXPECT_EQ(r.queries, scenarios.size());
    EXPECT_EQ(r.mismatches, 0u);
    EXPECT_GT(r.total_us, 0.0);
    EXPECT_NEAR(r.mean_us * r.queries, r.total_us, 1e-6 * r.total_us);
  }
  // Perturbed ground truth must be reported, with the right line numbers.
  const double true_length_3 = scenarios[3].optimal_length;
  scenarios[3].optimal_length *= 1.001;
  scenarios[7].optimal_length += 1.0;
  const ScenarioRunResult bad = RunScenarios(g, scenarios, GridAlgorithm::kJps);
  EXPECT_EQ(bad.mismatches, 2u);
  ASSERT_EQ(bad.mismatch_list.size(), 2u);
  EXPECT_EQ(bad.mismatch_list[0].line, scenarios[3].line);
  EXPECT_EQ(bad.mismatch_list[1].line, scenarios[7].line);
  EXPECT_EQ(bad.mismatch_list[0].expected_length, scenarios[3].optimal_length);
  ASSERT_TRUE(bad.mismatch_list[0].computed_length.has_value());
  EXPECT_NEAR(*bad.mismatch_list[0].computed_length, true_length_3,
              kScenarioRelTolerance * true_length_3);
}

std::string BenchmarkName(const testing::TestParamInfo<Benchmark>& param_info) {
  std::string n = param_info.param.map;
  n = n.substr(0, n.find('.'));
  for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Real, MovingAiScenarios, testing::ValuesIn(kBenchmarks), BenchmarkName);

TEST(GridAlgorithm, NamesRoundTrip) {
  for (const GridAlgorithm a : {GridAlgorithm::kAStar, GridAlgorithm::kJps}) {
    GridAlgorithm back{};
    ASSERT_TRUE(ParseGridAlgorithm(GridAlgorithmName(a), &back));
    EXPECT_EQ(back, a);
  }
  GridAlgorithm unused{};
  EXPECT_FALSE(ParseGridAlgorithm("dijkstra", &unused));
}

}  // namespace
}  // namespace safevln
