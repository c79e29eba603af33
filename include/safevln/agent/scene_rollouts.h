// The rollout loop shared by the imitation-learning trainers: episodes grouped by scene, one
// simulator per scene and worker thread.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "safevln/data/episode.h"
#include "safevln/sim/simulator.h"

namespace safevln {

struct RolloutStats {
  int episodes = 0;
  int samples = 0;
  double success_rate = 0;   // final geodesic distance < 3 m
  double teacher_steps = 0;  // fraction of planning steps that executed the teacher
  double seconds = 0;
};

// Calls fn(sim, i) for every episodes[i], with `sim` on the episode's scene
// (<scenes_dir>/<scene_id>, its .navmesh beside it, or a navmesh built from the mesh when
// `build_navmesh`, which dynamic obstacles need). Scene files are checked before any work; the
// first exception of any worker is rethrown after all have stopped.
void ForEachEpisodeByScene(const std::vector<Episode>& episodes, const std::string& scenes_dir,
                           bool build_navmesh, const SimConfig& sim, int threads, bool progress,
                           const std::function<void(Simulator&, size_t)>& fn);

// The episodes of one training round, by id: all when count <= 0, else a seeded subset.
std::vector<Episode> RoundEpisodes(const EpisodeFile& train, int count, uint64_t seed);

// Whether a rollout ended within 3 m of the goal (geodesic; straight line when unreachable).
bool RolloutSucceeded(const Simulator& sim, const Episode& episode);

}  // namespace safevln
