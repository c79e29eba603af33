// One of the paper's experiments as data: evaluation runs (cached, experiment_runs.h), the rows
// and columns of its table, the paper's values beside ours, paired comparisons and the
// paper's claims (claims.h). RunExperiment runs what is not cached and writes
// <out_dir>/table.md, table.csv and results.json (rank 0 under MPI).
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "safevln/eval/claims.h"
#include "safevln/eval/compare.h"
#include "safevln/eval/experiment_runs.h"

namespace safevln {

// A column: a per-episode field of results.json aggregated over the row's episodes.
struct ExperimentColumn {
  enum class Kind {
    kPercent,            // mean of a 0/1 or [0, 1] field, printed in percent
    kValue,              // mean of the field as it is (ms, m)
    kCollisionsPerMetre  // colliding steps per metre of all the episodes (metrics.h)
  };
  std::string key;     // rows, table.csv and results.json (e.g. "sr")
  std::string header;  // table.md (e.g. "SR")
  std::string field;   // per-episode field ("success"; kCollisionsPerMetre: collisions_per_m)
  Kind kind = Kind::kPercent;
  int digits = 1;
  std::string unit;  // of a kValue column in claims ("ms"); percentages are "points"
};

// The episodes a group of runs is evaluated on.
struct ExperimentSource {
  std::string name;  // e.g. the split; shown when an experiment has several
  const EpisodeFile* episodes = nullptr;
  const GroundTruth* gt = nullptr;
  SceneResolver scenes;
};

struct ExperimentRow {
  std::vector<std::string> labels;                  // one per ExperimentSpec::label_headers
  int run = 0;                                      // index into ExperimentSpec::runs
  nlohmann::json paper = nlohmann::json::object();  // column key -> the paper's value
  // Column key -> the run that column reads instead of `run`: a row spanning several runs
  // (e.g. SR and D-C SR on two splits). Its "episodes" are those of `run`.
  std::map<std::string, int> column_runs = {};
};

struct ExperimentClaim {
  std::string claim;
  int run_a = 0, run_b = 0;  // b - a, paired over their source's episodes
  std::string column;        // a column key
  ClaimExpect expect = ClaimExpect::kLower;
};

struct ExperimentSpec {
  std::string name;   // e.g. "jps"
  std::string title;  // table.md's heading
  std::string notes;  // markdown under the table
  std::vector<std::string> label_headers = {"run"};
  std::vector<ExperimentSource> sources;
  std::vector<ExperimentRun> runs;
  std::vector<int> run_source;  // per run, index into sources (empty = all 0)
  std::vector<ExperimentRow> rows;
  std::vector<ExperimentColumn> columns;
  std::vector<std::pair<int, int>> comparisons;  // (a, b): every column's paired b - a
  std::vector<ExperimentClaim> claims;
  // Lines computed from the result (e.g. a ratio of times), shown under the table and kept in
  // results.json as "findings".
  std::function<std::vector<std::string>(const struct ExperimentResult&)> findings;
};

struct ExperimentConfig {
  std::string out_dir;
  std::string cache_dir = "out/experiments/runs";
  CompareConfig compare;
  bool progress = true;
};

struct ExperimentResult {
  nlohmann::json rows = nlohmann::json::array();         // labels + column values + paper
  nlohmann::json comparisons = nlohmann::json::array();  // {a, b, metric, diff, ci, p, n}
  std::vector<Claim> claims;
  std::vector<std::string> findings;
  // Every compared pair of rows that both have the paper's value of a column, where the
  // paper's difference has one sign and our whole CI the other.
  std::vector<std::string> disagreements;
  std::vector<nlohmann::json> docs;  // each run's results.json (rank 0)
  int runs_computed = 0, runs_reused = 0;
  // {"rows", "comparisons", "claims", "findings", "disagreements"}
  nlohmann::json ToJson() const;
};

// The columns every experiment table shows: SR, SPL, W-C, N-C, coll./m, clean SR, stuck.
std::vector<ExperimentColumn> StandardColumns();

// Throws ConfigError for a spec whose indices or keys do not match. Collective under MPI;
// the other ranks return an empty result.
ExperimentResult RunExperiment(const ExperimentSpec& spec, const ExperimentConfig& config);

}  // namespace safevln
