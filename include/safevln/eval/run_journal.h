// The durable record of an evaluation run in progress, so that `safevln eval --resume`
// continues a run killed at any moment (SIGKILL included) and ends with the same results as
// an uninterrupted one.
//
// An output directory holds <dir>/run_config.json (the configuration, written before the
// first episode), <dir>/episodes.jsonl (one JSON line per finished episode, appended and
// flushed to disk as each finishes; a torn last line from a kill is dropped on resume) and,
// only when every episode is done, the final files (results.json, trajectories.jsonl,
// metrics.csv, table.md and last metrics.json, each atomic). A directory without metrics.json
// never looks complete.
#pragma once

#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "safevln/eval/episode_runner.h"

namespace safevln {

// Everything of an episode's result that the final files use (metrics, scene, agent stats,
// dynamic obstacles, the trajectory), as one JSON object, and back.
nlohmann::json EpisodeRecordJson(const EpisodeResult& r);
EpisodeResult EpisodeFromRecord(const nlohmann::json& j);

// metrics.json exists: the run in `dir` finished.
bool RunIsComplete(const std::string& dir);
// run_config.json or metrics.json exists: `dir` holds a run (finished or not).
bool HoldsRun(const std::string& dir);

// Prepares `dir` for a run of `config`. With `resume` and a recorded run there: checks that
// its configuration equals `config` (keys in `ignored` aside; InputError naming the first
// differing field otherwise) and returns its finished episodes by id. Otherwise any earlier
// run's files are removed and `config` is recorded. Either way the final files are removed
// first, so the directory does not look complete until the run ends.
std::map<int, EpisodeResult> BeginRun(const std::string& dir, const nlohmann::json& config,
                                      bool resume, const std::set<std::string>& ignored);

// The journal file of `rank`: <dir>/episodes.jsonl for rank 0 (and a single process),
// <dir>/episodes.rank<k>.jsonl for the other ranks of an MPI run. BeginRun with `resume` merges
// every rank's journal into rank 0's, so a run resumes with any number of ranks.
std::string JournalPath(const std::string& dir, int rank);
// Appends the other ranks' journals to rank 0's and removes them (rank 0, once every rank has
// finished, or before a resume).
void MergeRankJournals(const std::string& dir);

// Appends finished episodes to JournalPath(dir, rank) (thread-safe; each line is flushed and
// fsync'ed before Append returns).
class EpisodeJournal {
 public:
  explicit EpisodeJournal(const std::string& dir, int rank = 0);
  ~EpisodeJournal();
  EpisodeJournal(const EpisodeJournal&) = delete;
  EpisodeJournal& operator=(const EpisodeJournal&) = delete;
  void Append(const EpisodeResult& r);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::mutex mu_;
};

}  // namespace safevln
