// Episodes checked against their scenes before a run starts, so that an impossible episode
// (a start or goal outside the scene or off its navmesh) is refused instead of scored.
#pragma once

#include <string>

#include "safevln/data/episode.h"
#include "safevln/eval/episode_runner.h"

namespace safevln {

// Runs CheckEpisodePlacement on the episodes RunEpisodes would run (the first `max_episodes`
// by id; all when < 0), with the scenes resolved by `scenes`, and throws InputError
// ("<file>: episode <id> (index <i>): <field>: <problem>") for the first problem. `path` names
// the episode file.
void CheckEpisodesPlaceable(const EpisodeFile& file, const std::string& path,
                            const SceneResolver& scenes, int max_episodes);

}  // namespace safevln
