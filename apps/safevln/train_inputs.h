// What the imitation-learning commands (`train agent`, `train cwp`) read: the training splits
// of a benchmark and the waypoint source of their rollouts.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/waypoint_source.h"
#include "safevln/data/episode.h"
#include "safevln/eval/episode_runner.h"

namespace safevln::cli {

// "train,train_aug" -> {"train", "train_aug"}; empty names are kept so callers can reject them.
std::vector<std::string> SplitList(const std::string& splits);

// Throws InputError naming the file when a split of `train_splits` (comma-separated; field
// --train-splits) or `val_split` (unless empty; field --val-split) is missing under `data_dir`.
void CheckTrainingSplits(const std::string& data_dir, const std::string& train_splits,
                         const std::string& val_split);

// The episodes of every split in `splits` (comma-separated) under `data_dir`; the vocab is the
// first split's. Throws InputError (field --train-splits) for a missing split and for an
// episode id that two splits share.
EpisodeFile ReadTrainSplits(const std::string& data_dir, const std::string& splits);

// Rollout and validation waypoints: "learned" (the predictor at `model`, default
// models/waypoint/waypoint.ckpt, as `safevln eval` uses by default) or "geometric" (empty
// factory). Throws InputError (field --waypoints) for another name.
HeatmapPredictorFactory RolloutWaypoints(const std::string& waypoints, const std::string& model);

// What a trained model's manifest records of its data: "data" (the benchmark root, its seed
// and the house counts `safevln gen benchmark` needs to rebuild the training houses) and
// "data_sha256" (a FileRecord of every training split, the validation split and the
// benchmark manifest).
nlohmann::json TrainingDataRecord(const std::string& data_dir, const std::string& train_splits,
                                  const std::string& val_split);

// The validation entry of a training round: every metric of the run's mean, the episode count,
// seconds and the mean per-episode median decision time.
nlohmann::json ValidationMetrics(const RunResult& run);

// The words a learned model's token ids stand for, from the first training split:
// <dir>/vocab.json (an R2R-CE episode file with no episodes).
void WriteTrainingVocab(const std::string& dir, const std::string& data_dir,
                        const std::string& train_splits);

}  // namespace safevln::cli
