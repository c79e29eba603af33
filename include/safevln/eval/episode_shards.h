// The shard of an evaluation's episodes that one process of a cluster runs (scene_shards.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "safevln/data/episode.h"
#include "safevln/data/scene_shards.h"

namespace safevln {

// The episodes a run of `file` would use (SelectEpisodes with `max_episodes`) that fall into
// shard `shard` of `num_shards`, as an episode file with the same vocab.
EpisodeFile ShardOfEpisodes(const EpisodeFile& file, int max_episodes, int shard, int num_shards);

}  // namespace safevln
