// Flags shared by the commands that run agents over episodes (`eval`, `viz episode`).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/eval/episode_runner.h"

namespace safevln::cli {

struct EvalArgs {
  std::string agent = "oracle";
  std::string split = "val_unseen";
  std::string data_dir = "data/benchmark";
  std::string episodes;    // explicit episode file (real R2R-CE)
  std::string scenes_dir;  // with --episodes
  std::string gt;          // explicit gt file
  RunConfig run;
};

void AddEvalFlags(CLI::App* c, EvalArgs& a);

struct LoadedEpisodes {
  EpisodeFile file;
  std::optional<GroundTruth> gt;
  SceneResolver scenes;
  std::string source;
};
// Resolves --split/--data-dir or --episodes/--scenes-dir; throws InputError for missing files.
LoadedEpisodes LoadEvalEpisodes(const EvalArgs& a);
// Baseline agents by name; throws InputError(field "--agent") for an unknown one.
AgentFactory AgentByName(const std::string& name);

}  // namespace safevln::cli
