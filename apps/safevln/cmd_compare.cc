// `safevln compare A B`: paired comparison of two evaluation runs on the same episodes.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "command_registry.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/compare.h"

namespace safevln::cli {
namespace {

// Accepts a results.json or the run directory holding it.
std::string ResultsPath(const std::string& p) {
  return p.size() > 5 && p.compare(p.size() - 5, 5, ".json") == 0 ? p : p + "/results.json";
}

void AddCompare(CLI::App& app) {
  struct Opts {
    std::string a, b;
    CompareConfig cfg;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "compare", "Paired comparison of two runs (results.json or run dirs): differences with "
                 "bootstrap 95% CIs and a paired permutation test");
  c->add_option("A", o->a, "Baseline run")->required();
  c->add_option("B", o->b, "Run to compare with A")->required();
  c->add_option("--bootstrap", o->cfg.bootstrap_samples, "Bootstrap resamples")->capture_default_str();
  c->add_option("--permutations", o->cfg.permutation_samples, "Permutation samples")
      ->capture_default_str();
  c->add_option("--seed", o->cfg.seed, "Seed")->capture_default_str();
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] {
    const auto rows = CompareResults(ReadJsonFile(ResultsPath(o->a)), ReadJsonFile(ResultsPath(o->b)),
                                     o->cfg, o->a, o->b);
    if (o->json) {
      std::printf("%s\n", ComparisonJson(rows).dump().c_str());
    } else {
      std::printf("%s", ComparisonTable(rows, "A", "B").c_str());
      std::printf("A = %s\nB = %s\n", o->a.c_str(), o->b.c_str());
    }
  });
}

const CommandRegistrar kRegistrar(35, AddCompare);

}  // namespace
}  // namespace safevln::cli
