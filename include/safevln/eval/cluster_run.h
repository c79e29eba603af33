// An evaluation spread over the ranks of a cluster (cluster/cluster.h): each rank runs the
// episodes of its shard (whole scenes, balanced by expected cost: episode_shards.h) with its
// threads, and rank 0 gathers every rank's per-episode results. Episodes do not depend on
// which process or thread runs them, so rank 0's result equals a single process's for any
// number of ranks (wall-clock fields aside).
#pragma once

#include <map>

#include "safevln/cluster/cluster.h"
#include "safevln/eval/episode_runner.h"

namespace safevln {

// Collective: every rank calls it with the same arguments. Rank 0 returns the whole run;
// the other ranks return their own shard's part. `config.done` (finished episodes of a resumed
// run) may hold episodes of every shard. `config.progress` shows rank 0's own bar. Without a
// distributed cluster this is RunEpisodes.
RunResult RunEpisodesOnCluster(const Cluster& cluster, const EpisodeFile& episodes,
                               const GroundTruth* gt, const SceneResolver& scenes,
                               const AgentFactory& make_agent, RunConfig config);

// Collective: rank 0's finished episodes on every rank (for --resume).
std::map<int, EpisodeResult> BroadcastEpisodes(const Cluster& cluster,
                                               const std::map<int, EpisodeResult>& episodes);

}  // namespace safevln
