// What the imitation-learning commands (`train agent`, `train cwp`) read: the training splits
// of a benchmark and the waypoint source of their rollouts.
#pragma once

#include <string>
#include <vector>

#include "safevln/agent/waypoint_source.h"
#include "safevln/data/episode.h"

namespace safevln::cli {

// "train,train_aug" -> {"train", "train_aug"}; empty names are kept so callers can reject them.
std::vector<std::string> SplitList(const std::string& splits);

// The episodes of every split in `splits` (comma-separated) under `data_dir`; the vocab is the
// first split's. Throws InputError (field --train-splits) for a missing split and for an
// episode id that two splits share.
EpisodeFile ReadTrainSplits(const std::string& data_dir, const std::string& splits);

// Rollout and validation waypoints: "learned" (the predictor at `model`, default
// models/waypoint/waypoint.ckpt, as `safevln eval` uses by default) or "geometric" (empty
// factory). Throws InputError (field --waypoints) for another name.
HeatmapPredictorFactory RolloutWaypoints(const std::string& waypoints, const std::string& model);

}  // namespace safevln::cli
