#include "safevln/eval/episode_shards.h"

#include "safevln/eval/episode_runner.h"

namespace safevln {

EpisodeFile ShardOfEpisodes(const EpisodeFile& file, int max_episodes, int shard, int num_shards) {
  const std::vector<const Episode*> selected = SelectEpisodes(file, max_episodes);
  const std::map<std::string, int> owner = AssignScenesToShards(selected, num_shards);
  EpisodeFile out;
  out.vocab = file.vocab;
  for (const Episode* e : selected) {
    if (owner.at(e->scene_id) == shard) out.episodes.push_back(*e);
  }
  return out;
}

}  // namespace safevln
