// `safevln train ensemble`: combine trained planners that share their encoders into one model
// directory whose planners vote (mean log-probability) at every planning step.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "command_registry.h"
#include "run_manifest.h"
#include "safevln/agent/planner_ensemble.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"

namespace safevln::cli {
namespace {

struct EnsembleArgs {
  std::vector<std::string> members;
  std::string out_dir;
  std::vector<std::string> metrics;  // metrics.json files of `safevln eval` runs of the result
};

void AddTrainEnsemble(CLI::App& app) {
  auto a = std::make_shared<EnsembleArgs>();
  CLI::App* train = GetOrAddSubcommand(app, "train", "Train learned components");
  CLI::App* c = train->add_subcommand(
      "ensemble",
      "Combine agent model directories that share their encoders (e.g. planners trained with "
      "--rgb-encoder and --reuse-buffers from one run) into one ensemble directory");
  c->add_option("--members", a->members, "Model directories (exports of `train agent`), in order")
      ->required()
      ->delimiter(',');
  c->add_option("--out", a->out_dir, "Output model directory, e.g. models/agent")->required();
  c->add_option("--metrics", a->metrics,
                "metrics.json of `safevln eval` runs of the ensemble (e.g. the val_seen run that "
                "selected it), recorded under \"validation\" in the manifest")
      ->check(CLI::ExistingFile);
  c->callback([a, c] {
    CheckOutputWritable(a->out_dir, OutputKind::kDirectory, "--out");
    nlohmann::json manifest = {{"command", CommandLine(c, "safevln train ensemble")},
                               {"git_commit", GitCommit()},
                               {"ensemble", "mean log-softmax over selectable nodes"}};
    for (const std::string& f : a->metrics) {
      const nlohmann::json m = ReadJsonFile(f);
      if (!m.contains("aggregate") || !m.contains("meta")) {
        ThrowInput(f, "aggregate", "expected the metrics.json of a `safevln eval` run");
      }
      manifest["validation"].push_back(
          {{"file", f}, {"meta", m["meta"]}, {"metrics", m["aggregate"]}});
    }
    const int n = WritePlannerEnsemble(a->members, a->out_dir, manifest);
    std::printf("wrote %s: %d planners on shared encoders\n", a->out_dir.c_str(), n);
  });
}

const CommandRegistrar kTrainEnsemble(62, AddTrainEnsemble);

}  // namespace
}  // namespace safevln::cli
