// One evaluation run of `safevln experiments`, built from eval's flags: the agent factory, the
// run configuration and the record its cache key is computed from (experiment_runs.h). Every
// experiment builds its runs here, so a run two experiments share (e.g. etpnav with Safe-VLN
// full at the defaults) has the same record and is computed once.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "eval_args.h"
#include "safevln/eval/claims.h"
#include "safevln/eval/experiment.h"
#include "safevln/eval/experiment_runs.h"

namespace safevln::cli {

// Throws InputError naming `flag` unless every agent family has its learned models (the
// experiments compare learned agents only, never a teacher fallback).
void CheckLearnedAgentModels(const std::vector<std::string>& agents, const char* flag);

// `a` as a cached run named `name` (with "_<split>" when not on val_unseen) on `eps`.
ExperimentRun EvalExperimentRun(const std::string& name, EvalArgs a, const LoadedEpisodes& eps);

// --data-dir, --max-episodes, --threads and --seed (described by `seed_help`) into `eval`.
void AddExperimentRunFlags(CLI::App* c, EvalArgs& eval, const std::string& seed_help);

// `experiments table1` at its defaults (three agent families, two dynamic seeds) on `eval`'s
// episodes into config.out_dir; returns its claims (empty on MPI ranks other than 0).
std::vector<Claim> RunTable1Experiment(const EvalArgs& eval, const ExperimentConfig& config);

}  // namespace safevln::cli
