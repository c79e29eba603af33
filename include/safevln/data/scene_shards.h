// Splitting episodes among the processes of a cluster: whole scenes per shard (so each process
// loads few meshes and navmeshes), balanced by the episodes' expected cost. Used by sharded
// evaluation and by the sharded rollouts of training.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "safevln/data/episode.h"

namespace safevln {

// Expected cost of an episode, in forward-step units: the actions a shortest path needs
// (geodesic / 0.25 m) plus a fixed 40 for the turns, decisions and the scene's share of loading.
double ExpectedEpisodeCost(const Episode& episode);

// The shard of every scene of `episodes`: scenes by decreasing total cost (ties by scene id)
// each go to the shard with the least cost so far (ties: the lower index), so the result
// depends only on the episodes and `num_shards`.
std::map<std::string, int> AssignScenesToShards(const std::vector<const Episode*>& episodes,
                                                int num_shards);

}  // namespace safevln
