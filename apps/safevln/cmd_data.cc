// `safevln data check FILE [--json]`: schema + tokenizer check of an R2R-CE episode file.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/data/data_check.h"

namespace {

struct DataCheckArgs {
  std::string file;
  bool json = false;
  int max_problems = 5;
  int instruction_length = safevln::kInstructionLength;
  std::string scenes_dir;
};

void RunDataCheck(const DataCheckArgs& a) {
  safevln::DataCheckOptions opt;
  opt.instruction_length = a.instruction_length;
  opt.scenes_dir = a.scenes_dir;
  const safevln::DataCheckReport r = safevln::CheckEpisodeFile(a.file, opt);
  if (a.json) {
    std::printf("%s\n", safevln::CheckReportToJson(r, a.max_problems).dump(2).c_str());
  } else {
    std::fputs(safevln::FormatCheckReport(r, a.max_problems).c_str(), stdout);
  }
  if (!r.ok()) throw CLI::RuntimeError(1);
}

safevln::cli::CommandRegistrar reg(40, [](CLI::App& app) {
  auto* data = app.add_subcommand("data", "R2R-CE dataset files");
  data->require_subcommand(1);
  auto args = std::make_shared<DataCheckArgs>();
  auto* check = data->add_subcommand(
      "check", "validate an R2R-CE episode file (.json/.json.gz) and re-tokenize its instructions");
  check->add_option("file", args->file, "episode file")->required();
  check->add_flag("--json", args->json, "print the report as JSON");
  check->add_option("--max-problems", args->max_problems, "problems listed per kind")
      ->capture_default_str()
      ->check(safevln::cli::IntRange(0, 1000000));
  check
      ->add_option("--instruction-length", args->instruction_length,
                   "expected length of instruction_tokens")
      ->capture_default_str()
      ->check(safevln::cli::IntRange(1, 100000));
  check->add_option("--scenes-dir", args->scenes_dir,
                    "also check starts and goals against the scenes (scene_id paths relative to "
                    "DIR, as for `eval --scenes-dir`)");
  check->callback([args] { RunDataCheck(*args); });
});

}  // namespace
