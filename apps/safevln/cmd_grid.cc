// safevln grid solve MAP SCEN: runs a MovingAI scenario file through A* or JPS.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.h"
#include "safevln/core/error.h"
#include "safevln/core/number_text.h"
#include "safevln/grid/grid_bench.h"
#include "safevln/grid/movingai.h"

namespace safevln::cli {
namespace {

struct GridSolveOptions {
  std::string map;
  std::string scen;
  std::string algo = "jps";
  bool json = false;
};

// A mismatch on a last line without a line break is a cut-off file, not a planner result.
void RefuseCutOffLine(const ScenarioRunResult& r, const std::string& scen) {
  for (const ScenarioMismatch& m : r.mismatch_list) {
    if (!m.unterminated_line) continue;
    ThrowInput(scen, "line " + std::to_string(m.line),
               "the file ends inside this line (no line break) and its optimal length " +
                   ExactNumber(m.expected_length) + " is not the computed one: truncated file?");
  }
}

nlohmann::json MismatchJson(const ScenarioMismatch& m) {
  return {{"line", m.line},
          {"expected_length", m.expected_length},
          {"computed_length", m.computed_length ? nlohmann::json(*m.computed_length) : nullptr}};
}

void RunGridSolve(const GridSolveOptions& o) {
  GridAlgorithm algo{};
  if (!ParseGridAlgorithm(o.algo, &algo)) throw CLI::ValidationError("--algo", "astar or jps");
  const OccupancyGrid grid = ReadMovingAiMap(o.map);
  const auto scenarios = ReadMovingAiScenarios(o.scen, grid);
  const ScenarioRunResult r = RunScenarios(grid, scenarios, algo);
  RefuseCutOffLine(r, o.scen);
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const ScenarioMismatch& m : r.mismatch_list) list.push_back(MismatchJson(m));
    const nlohmann::json j = {{"map", o.map},
                              {"scen", o.scen},
                              {"algo", o.algo},
                              {"queries", r.queries},
                              {"mismatches", r.mismatches},
                              {"mismatch_list", list},
                              {"total_us", r.total_us},
                              {"mean_us", r.mean_us}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "algo        %s\nqueries     %zu\nmismatches  %zu\ntotal_us    %.1f\n"
        "mean_us     %.3f\n",
        o.algo.c_str(), r.queries, r.mismatches, r.total_us, r.mean_us);
    for (const ScenarioMismatch& m : r.mismatch_list) {
      std::fprintf(stderr, "mismatch: %s line %d: expected %s, computed %s\n", o.scen.c_str(),
                   m.line, ExactNumber(m.expected_length).c_str(),
                   m.computed_length ? ExactNumber(*m.computed_length).c_str() : "no path");
    }
  }
  if (r.mismatches > 0) throw CLI::RuntimeError(1);
}

void AddGridCommands(CLI::App& app) {
  auto* grid = app.add_subcommand("grid", "Grid planning: A* and Jump Point Search");
  grid->require_subcommand(1);
  auto opts = std::make_shared<GridSolveOptions>();
  auto* solve = grid->add_subcommand(
      "solve", "Run every query of a MovingAI .scen file; exit 1 if any length is not optimal");
  solve->add_option("MAP", opts->map, "MovingAI .map file")->required()->check(CLI::ExistingFile);
  solve->add_option("SCEN", opts->scen, "MovingAI .scen file")
      ->required()
      ->check(CLI::ExistingFile);
  solve->add_option("--algo", opts->algo, "astar or jps")
      ->check(CLI::IsMember({"astar", "jps"}))
      ->capture_default_str();
  solve->add_flag("--json", opts->json, "Print one JSON object");
  solve->callback([opts] { RunGridSolve(*opts); });
}

CommandRegistrar reg(60, AddGridCommands);

}  // namespace
}  // namespace safevln::cli
