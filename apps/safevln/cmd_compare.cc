// `safevln compare A B`: paired comparison of two evaluation runs on the same episodes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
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

NamedResults Read(const std::string& run) {
  const std::string path = ResultsPath(run);
  return {path, ReadJsonFile(path)};
}

std::vector<NamedResults> ReadAll(const std::vector<std::string>& runs) {
  std::vector<NamedResults> docs;
  for (const std::string& r : runs) docs.push_back(Read(r));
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
                "and, for runs with route records, the lost runs split by whether an event "
                "lengthened the route to the goal by > 0.5 m (A and B are then the static runs)");
  c->add_option("--dynamic-b", o->dynamic_b, "Runs of B's agent with dynamic obstacles");
  c->add_option("--drop-metric", o->drop_metric,
                "Metric of the drop table: success | oracle_success | spl | ndtw | sdtw")
      ->capture_default_str();
  c->add_option("--bootstrap", o->cfg.bootstrap_samples, "Bootstrap resamples")
      ->capture_default_str();
  c->add_option("--permutations", o->cfg.permutation_samples, "Permutation samples")
      ->capture_default_str();
  c->add_option("--seed", o->cfg.seed, "Seed")->capture_default_str();
  c->add_flag("--json", o->json,
              "Print one JSON object: the paired comparisons keyed by metric; with "
              "--dynamic-a/-b {\"paired\": ..., \"dynamic_drop\": ...}");
  c->callback([o] {
    if (o->dynamic_a.empty() != o->dynamic_b.empty()) {
      ThrowInput("", o->dynamic_a.empty() ? "--dynamic-a" : "--dynamic-b",
                 "dynamic runs of both agents (one per seed), or of neither");
    }
    o->cfg.Validate();
    const NamedResults a = Read(o->a);
    const NamedResults b = Read(o->b);
    const auto rows = CompareResults(a.results, b.results, o->cfg, a.name, b.name);
    nlohmann::json out = ComparisonJson(rows);
    std::string text = ComparisonTable(rows, "A", "B");
    if (!o->dynamic_a.empty()) {
      const DropComparison d =
          CompareDrops(o->drop_metric, a, ReadAll(o->dynamic_a), b, ReadAll(o->dynamic_b), o->cfg);
      out = {{"paired", out}, {"dynamic_drop", DropJson(d)}};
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
