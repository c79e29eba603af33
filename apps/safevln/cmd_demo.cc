// `safevln demo`: the main job on embedded default data.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "safevln/eval/demo.h"

namespace safevln::cli {
namespace {

void AddDemo(CLI::App& app) {
  auto cfg = std::make_shared<DemoConfig>();
  auto json = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand(
      "demo", "Generate the default demo house, render a panorama to PNG and walk the oracle "
              "follower over seeded point-goal episodes; prints and writes the metrics");
  c->add_option("--seed", cfg->seed, "Seed of the house and the episodes")->capture_default_str();
  c->add_option("--episodes", cfg->episodes, "Number of episodes")->capture_default_str();
  c->add_option("--out", cfg->out_dir, "Output directory")->capture_default_str();
  c->add_option("--threads", cfg->num_threads, "Render threads")->capture_default_str();
  c->add_flag("--json", *json, "Print the report as one JSON object");
  c->callback([cfg, json] {
    const nlohmann::json report = RunDemo(*cfg, !*json);
    if (*json) {
      std::printf("%s\n", report.dump().c_str());
      return;
    }
    std::printf("%s\n", DemoTable(report).c_str());
    std::printf("house: %d rooms, %.1f m2 navigable, %d islands; %.1f us/step, %.2f ms/panorama\n",
                report["house"]["rooms"].get<int>(),
                report["house"]["navigable_area_m2"].get<double>(),
                report["house"]["islands"].get<int>(),
                report["timing"]["us_per_step"].get<double>(),
                report["timing"]["ms_per_panorama"].get<double>());
    std::printf("wrote %s/{metrics.json,metrics.csv,episodes.json,config.json,"
                "house_topdown.png,panorama_*.png}\n", cfg->out_dir.c_str());
  });
}

const CommandRegistrar kRegistrar(10, AddDemo);

}  // namespace
}  // namespace safevln::cli
