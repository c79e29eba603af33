// `safevln compare A B`: paired comparison of two evaluation runs on the same episodes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command_registry.h"
#include "flag_checks.h"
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

void CheckResampleFlag(int samples, const char* flag) {
  if (samples < kMinResamples) {
    ThrowInput("", flag,
               "must be >= " + std::to_string(kMinResamples) + " (got " + std::to_string(samples) +
                   "): fewer resamples give CIs and p-values too coarse to report");
  }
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
  o->cfg.seed = kDefaultSeed;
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
  c->add_option("--seed", o->cfg.seed, "Seed")->capture_default_str()->check(IntRange(0));
  c->add_flag("--common-subset", o->cfg.common_subset,
              "Compare the episodes the runs share when they hold different episode sets "
              "(default: refuse); prints and records how many were compared");
  c->add_flag("--json", o->json,
              "Print one JSON object: the paired comparisons keyed by metric; with "
              "--dynamic-a/-b {\"paired\": ..., \"dynamic_drop\": ...}");
  c->callback([o] {
    if (o->dynamic_a.empty() != o->dynamic_b.empty()) {
      ThrowInput("", o->dynamic_a.empty() ? "--dynamic-a" : "--dynamic-b",
                 "dynamic runs of both agents (one per seed), or of neither");
    }
    CheckResampleFlag(o->cfg.bootstrap_samples, "--bootstrap");
    CheckResampleFlag(o->cfg.permutation_samples, "--permutations");
    o->cfg.Validate();
    const NamedResults a = Read(o->a);
    const NamedResults b = Read(o->b);
    const auto rows = CompareResults(a, b, o->cfg);
    nlohmann::json out = ComparisonJson(rows);
    std::string text = ComparisonTable(rows, "A", "B");
    const EpisodeOverlap overlap = CountOverlap(a.results, b.results);
    if (o->cfg.common_subset) {
      char line[160];
      std::snprintf(line, sizeof(line),
                    "--common-subset: %zu episodes compared (A holds %zu, B %zu)\n", overlap.shared,
                    overlap.in_a, overlap.in_b);
      text += line;
    }
    if (!o->dynamic_a.empty()) {
      const DropComparison d =
          CompareDrops(o->drop_metric, a, ReadAll(o->dynamic_a), b, ReadAll(o->dynamic_b), o->cfg);
      out = {{"paired", out}, {"dynamic_drop", DropJson(d)}};
      text += "\n" + DropTable(d, "A", "B");
    }
    if (o->cfg.common_subset) {
      out["common_subset"] = {
          {"compared", overlap.shared}, {"episodes_a", overlap.in_a}, {"episodes_b", overlap.in_b}};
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
