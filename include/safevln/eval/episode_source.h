// Where a run's episodes come from: a benchmark split (<data_dir>/<split>/<split>.json.gz, the
// scenes under <data_dir>, the ground truth <split>_gt.json.gz beside it when present) or an
// R2R-CE episode file with its scenes directory (and <stem>_gt.json.gz beside it when present).
// `safevln eval` and the Python environment resolve and check them the same way.
#pragma once

#include <optional>
#include <string>

#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/eval/episode_runner.h"

namespace safevln {

struct EpisodeSourceSpec {
  std::string data_dir = "data/benchmark";
  std::string split = "val_unseen";
  std::string episodes;    // an episode file instead of data_dir/split
  std::string scenes_dir;  // with `episodes`: scene_id resolves under it
  std::string gt;          // ground-truth file; "" = the one beside the episodes, if any
};

struct EpisodeSourcePaths {
  std::string episodes;
  std::string gt;  // "" = none
  SceneResolver scenes;
};

// Throws InputError (field "--split") when the split's episode file is missing.
EpisodeSourcePaths ResolveEpisodeSource(const EpisodeSourceSpec& spec);

struct LoadedEpisodeSource {
  EpisodeSourcePaths paths;
  EpisodeFile file;
  std::optional<GroundTruth> gt;
};

// Reads the episodes and the ground truth and checks that they match and that every episode's
// scene exists and its start is placeable (first `max_episodes`, < 0 = all). Throws InputError.
LoadedEpisodeSource LoadEpisodeSource(const EpisodeSourcePaths& paths, int max_episodes = -1);

}  // namespace safevln
