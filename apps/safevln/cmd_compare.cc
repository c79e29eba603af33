// `safevln compare A B`: paired comparison of two evaluation runs on the same episodes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "command_registry.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/compare.h"

namespace safevln::cli {
namespace {

// Accepts a results.json or the run directory holding it.
std::string ResultsPath(const std::string& p) {
  return p.size() > 5 && p.compare(p.size() - 5, 5, ".json") == 0 ? p : p + "/results.json";
}

std::vector<nlohmann::json> ReadAll(const std::vector<std::string>& paths) {
  std::vector<nlohmann::json> docs;
  for (const std::string& p : paths) docs.push_back(ReadJsonFile(ResultsPath(p)));
  return docs;
}

void AddCompare(CLI::App& app) {
  struct Opts {
    std::string a, b;
    std::vector<std::string> dynamic_a, dynamic_b;
    std::string drop_metric = "success";
    CompareConfig cfg;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "Paired comparison of two runs (results.json or run dirs): differences with "
      "bootstrap 95% CIs and a paired permutation test");
  c->add_option("A", o->a, "Baseline run")->required();
  c->add_option("B", o->b, "Run to compare with A")->required();
  c->add_option("--dynamic-a", o->dynamic_a,
                "Runs of A's agent with dynamic obstacles (one per seed): adds the drop table "
                "(A and B are then the static runs)");
  c->add_option("--dynamic-b", o->dynamic_b, "Runs of B's agent with dynamic obstacles");
  c->add_option("--drop-metric", o->drop_metric, "Metric of the drop table")->capture_default_str();
  c->add_option("--bootstrap", o->cfg.bootstrap_samples, "Bootstrap resamples")
      ->capture_default_str();
  c->add_option("--permutations", o->cfg.permutation_samples, "Permutation samples")
      ->capture_default_str();
  c->add_option("--seed", o->cfg.seed, "Seed")->capture_default_str();
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] {
    if (o->dynamic_a.empty() != o->dynamic_b.empty()) {
      throw ConfigError(o->dynamic_a.empty() ? "--dynamic-a" : "--dynamic-b",
                        "dynamic runs for both A and B");
    }
    const nlohmann::json a = ReadJsonFile(ResultsPath(o->a));
    const nlohmann::json b = ReadJsonFile(ResultsPath(o->b));
    const auto rows = CompareResults(a, b, o->cfg, o->a, o->b);
    nlohmann::json out = ComparisonJson(rows);
    std::string text = ComparisonTable(rows, "A", "B");
    if (!o->dynamic_a.empty()) {
      const DropComparison d = CompareDrops(o->drop_metric, a, ReadAll(o->dynamic_a), b,
                                            ReadAll(o->dynamic_b), o->cfg, o->a, o->b);
      out["dynamic_drop"] = DropJson(d);
      text += "\n" + DropTable(d, "A", "B");
    }
    if (o->json) {
      std::printf("%s\n", out.dump().c_str());
      return;
    }
    std::printf("%sA = %s\nB = %s\n", text.c_str(), o->a.c_str(), o->b.c_str());
    for (const auto& p : o->dynamic_a) std::printf("A dynamic = %s\n", p.c_str());
    for (const auto& p : o->dynamic_b) std::printf("B dynamic = %s\n", p.c_str());
  });
}

const CommandRegistrar kRegistrar(35, AddCompare);

}  // namespace
}  // namespace safevln::cli
