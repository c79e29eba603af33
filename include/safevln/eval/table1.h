// The paper's Table I as one job: each agent family with Safe-VLN off and full, statically and
// with dynamic obstacles (several seeds), on the same episodes; SR, SPL, W-C, N-C and D-C SR
// (percent) beside the paper's values, and per agent the paired differences full - off with
// bootstrap 95 % CIs and sign-flip permutation p-values.
//
// Every run is cached under <cache_dir>/<run name>_<key>/ (experiment_runs.h), so a repeated
// call reads its runs back.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/eval/claims.h"
#include "safevln/eval/compare.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/experiment_runs.h"

namespace safevln {

// Table I of the paper (R2R-CE val_unseen; references.md section 9), percent.
struct PaperTable1Row {
  std::string agent;     // cwp | gridmm | etpnav
  std::string safe_vln;  // off | full
  double sr, spl, wc, nc, dc_sr;
};
const std::vector<PaperTable1Row>& PaperTable1();

struct Table1Run {
  std::string agent;     // etpnav | cwp | gridmm
  std::string safe_vln;  // off | full
  double dynamic = 0.0;  // obstacle probability; 0 = the static run
  uint64_t seed = 0;
  AgentFactory factory;
  RunConfig run;
  nlohmann::json record;  // what the cache key is computed from (recorded beside the outputs)
  nlohmann::json meta = nlohmann::json::object();  // recorded beside the outputs only
  std::string Name() const;                        // e.g. cwp_full, cwp_full_dyn0.1_seed2
  ExperimentRun AsExperimentRun() const;
};

struct Table1Config {
  std::string out_dir = "out/experiments/table1";
  std::string cache_dir = "out/experiments/runs";
  CompareConfig compare;
  bool progress = true;
};

struct Table1Result {
  // [{"agent", "safe_vln", "sr", "spl", "wc", "nc", "dc_sr", "decision_ms", "episodes"}]
  nlohmann::json rows = nlohmann::json::array();
  // [{"agent", "metric", "off", "full", "diff", "ci": [lo, hi], "p", "n"}]
  nlohmann::json comparisons = nlohmann::json::array();
  // Per agent the paper's claims: N-C and W-C fall with Safe-VLN, SR and D-C SR are not lower.
  std::vector<Claim> claims;
  int runs_reused = 0, runs_computed = 0;
};

// Runs (or reads back) every run, writes <out>/table1.md, table1.csv and table1.json.
Table1Result RunTable1(const EpisodeFile& episodes, const GroundTruth* gt,
                       const SceneResolver& scenes, const std::vector<Table1Run>& runs,
                       const Table1Config& config);

}  // namespace safevln
