// Top-down picture of one episode: scene, navigation graph, reference path, the agent's
// trajectory and its collisions.
#pragma once

#include <string>

#include "safevln/data/episode.h"
#include "safevln/data/nav_graph.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/topdown.h"

namespace safevln {

// `graph` may be empty. Legend: grey dots/lines = graph, blue = reference path, orange =
// trajectory, red dots = colliding steps, green disc = start, blue disc = goal, magenta discs =
// dynamic obstacles (to scale).
TopDownMap DrawEpisodeMap(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                          const Episode& episode, const NavGraph& graph, const EpisodeTrace& trace,
                          float metres_per_pixel = 0.04f);

// Runs one episode with `make_agent` and writes its map to `png_path`; returns the result.
EpisodeResult VisualizeEpisode(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                               const SceneResolver& scenes, const AgentFactory& make_agent,
                               const RunConfig& config, const std::string& png_path);

}  // namespace safevln
