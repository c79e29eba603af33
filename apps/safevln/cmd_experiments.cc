// `safevln experiments table1`: the paper's Table I. Each agent family with Safe-VLN off and
// full, statically and with dynamic obstacles (two seeds by default), on the default
// val_unseen; runs are cached by what changes their results (eval/table1.h), so a second call
// with the same configuration, models and data reads them back.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.h"
#include "eval_args.h"
#include "experiment_run.h"
#include "flag_checks.h"
#include "preset.h"
#include "rank_output_path.h"
#include "run_manifest.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/sha256.h"
#include "safevln/eval/table1.h"
#include "train_inputs.h"

namespace safevln::cli {
namespace {

struct Table1Args {
  EvalArgs eval;
  std::string agents = "etpnav,cwp,gridmm";
  double dynamic = 0.1;
  int dynamic_seeds = 2;
  Table1Config table;
  bool json = false;
};

Table1Run MakeRun(const Table1Args& d, const LoadedEpisodes& eps, const std::string& agent,
                  const std::string& mode, double dynamic, int seed_index) {
  EvalArgs a = d.eval;
  a.agent = agent;
  a.etpnav.safe_vln = mode;
  a.etpnav.dynamic = dynamic > 0 ? dynamic : -1.0;
  a.run.seed += static_cast<uint64_t>(seed_index);
  a.run.progress = d.table.progress;
  Table1Run r;
  r.agent = agent;
  r.safe_vln = mode;
  r.dynamic = dynamic;
  r.seed = a.run.seed;
  ExperimentRun run = EvalExperimentRun(r.Name(), a, eps);
  r.factory = std::move(run.factory);
  r.run = run.run;
  r.record = std::move(run.record);
  r.meta = std::move(run.meta);
  return r;
}

void PrintJson(const Table1Result& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : t.rows) {
    rows.push_back({{"agent", r["agent"]},
                    {"safe_vln", r["safe_vln"]},
                    {"sr", r["sr"]},
                    {"spl", r["spl"]},
                    {"wc", r["wc"]},
                    {"nc", r["nc"]},
                    {"coll_per_m", r["coll_per_m"]},
                    {"clean_sr", r["clean_sr"]},
                    {"stuck", r["stuck"]},
                    {"dc_sr", r["dc_sr"]}});
  }
  nlohmann::json comparisons = nlohmann::json::array();
  for (const auto& c : t.comparisons) {
    comparisons.push_back({{"agent", c["agent"]},
                           {"metric", c["metric"]},
                           {"diff", c["diff"]},
                           {"ci", c["ci"]},
                           {"p", c["p"]}});
  }
  nlohmann::json claims = nlohmann::json::array();
  for (const Claim& c : t.claims) claims.push_back(c.ToJson());
  std::printf("%s\n",
              nlohmann::json({{"rows", rows}, {"comparisons", comparisons}, {"claims", claims}})
                  .dump(2)
                  .c_str());
}

Table1Result RunTable1Runs(const Table1Args& d) {
  const std::vector<std::string> agents = SplitList(d.agents);
  CheckLearnedAgentModels(agents, "--agents");
  const LoadedEpisodes eps = LoadEvalEpisodes(d.eval);
  std::vector<Table1Run> runs;
  for (const std::string& agent : agents) {
    for (const char* mode : {"off", "full"}) {
      runs.push_back(MakeRun(d, eps, agent, mode, 0.0, 0));
      for (int k = 0; d.dynamic > 0 && k < d.dynamic_seeds; ++k) {
        runs.push_back(MakeRun(d, eps, agent, mode, d.dynamic, k));
      }
    }
  }
  return RunTable1(eps.file, eps.gt ? &*eps.gt : nullptr, eps.scenes, runs, d.table);
}

void RunTable1Command(Table1Args& d) {
  const Table1Result t = RunTable1Runs(d);
  if (!Cluster::Get().is_root()) return;
  if (d.json) {
    PrintJson(t);
  } else {
    std::printf("%s\n", ReadFileBytes(d.table.out_dir + "/table1.md").c_str());
  }
  std::fprintf(stderr,
               "%d runs computed, %d reused from %s; wrote %s/{table1.md,table1.csv,"
               "table1.json}\n",
               t.runs_computed, t.runs_reused, d.table.cache_dir.c_str(), d.table.out_dir.c_str());
}

void AddExperiments(CLI::App& app) {
  auto d = std::make_shared<Table1Args>();
  d->eval.run.max_episodes = -1;
  d->eval.run.seed = 1;
  CLI::App* exp = GetOrAddSubcommand(app, "experiments", "The paper's experiments as commands");
  exp->require_subcommand(1);
  CLI::App* c = exp->add_subcommand(
      "table1",
      "Table I: every agent family with Safe-VLN off and full, statically and with dynamic "
      "obstacles, paired differences full - off with bootstrap CIs and p-values; writes "
      "table1.md, table1.csv and table1.json");
  c->add_option("--agents", d->agents, "Comma-separated agent families: etpnav, cwp, gridmm")
      ->capture_default_str();
  c->add_option("--split", d->eval.split, "Benchmark split")->capture_default_str();
  AddExperimentRunFlags(c, d->eval, "Seed of the static runs and of the first dynamic one");
  c->add_option("--dynamic", d->dynamic,
                "Dynamic-obstacle probability per selected waypoint of the D-C SR runs (0 = none)")
      ->capture_default_str()
      ->check(RealRange(0.0, 1.0));
  c->add_option("--dynamic-seeds", d->dynamic_seeds, "Seeds of the dynamic runs")
      ->capture_default_str()
      ->check(IntRange(1, 100));
  c->add_option("--out", d->table.out_dir,
                "Output directory (default out/experiments/table1, or table1-2, ... when taken)");
  c->add_option("--cache", d->table.cache_dir, "Where runs are cached and looked up")
      ->capture_default_str();
  c->add_flag("--json", d->json,
              "Print {\"rows\": [...], \"comparisons\": [...]} instead of the table");
  AddPresetFlag(c, &d->eval.etpnav);
  c->callback([d, c] {
    ApplyPreset(c, &d->eval.etpnav);
    if (c->count("--out") == 0) {
      d->table.out_dir = FreeOutputPathOnRanks(
          "out/experiments/" + PresetDirName("table1", d->eval.etpnav), OutputKind::kDirectory);
    }
    CheckOutputWritable(d->table.out_dir, OutputKind::kDirectory, "--out");
    CheckOutputWritable(d->table.cache_dir, OutputKind::kDirectory, "--cache");
    RunTable1Command(*d);
  });
}

const CommandRegistrar kExperiments(40, AddExperiments);

}  // namespace

std::vector<Claim> RunTable1Experiment(const EvalArgs& eval, const ExperimentConfig& config) {
  Table1Args d;
  d.eval = eval;
  d.table.out_dir = config.out_dir;
  d.table.cache_dir = config.cache_dir;
  d.table.compare = config.compare;
  d.table.progress = config.progress;
  return RunTable1Runs(d).claims;
}
}  // namespace safevln::cli
