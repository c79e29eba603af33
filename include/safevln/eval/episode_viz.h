// Pictures of one episode: the paper-style top-down figure (scene, navigation graph, reference
// path, the agent's trajectory, its collisions and re-selections, dynamic obstacles, start and
// goal with the success radius, a title with the run and its numbers, a legend and a scale bar).
#pragma once

#include <string>
#include <vector>

#include "safevln/core/canvas.h"
#include "safevln/core/ticks.h"
#include "safevln/data/episode.h"
#include "safevln/data/nav_graph.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/topdown.h"
#include "safevln/scene/mesh.h"

namespace safevln {

struct EpisodeFigureOptions {
  int width_px = 1000;  // whole figure; the map takes what the legend leaves
  double dpi = 150;     // recorded in the file (PNG pHYs, SVG physical size)
  FigureFormat format = FigureFormat::kPng;
  std::string run_label;  // e.g. "etpnav, safe-vln full"
  float success_radius_m = 3.0f;
  void Validate() const;  // throws InputError naming --width / --dpi
};

// What the figure shows of one run of an episode.
struct EpisodeDrawing {
  const Episode* episode = nullptr;
  const EpisodeResult* result = nullptr;
  std::vector<int> reselection_steps;  // action indices (the pose the action started from)
};

// The top-down map behind the figure and the video: the scene around the episode's floor.
TopDownMap EpisodeBaseMap(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                          const Episode& episode, float metres_per_pixel);

// Where a top-down map sits on a canvas: canvas pixel = (map_x, map_y) + map pixel.
struct MapPlacement {
  const TopDownMap* map = nullptr;
  int map_x = 0, map_y = 0;
  Point2 ToCanvas(const Vec3f& world) const;
};

// The episode drawn over a placed map, up to action `num_actions` (all: trace size): graph,
// reference path, success radius, trajectory so far, colliding steps, re-selections, dynamic
// obstacles (to scale), start, goal, and the end point (or the current pose while the episode
// runs). `unit` scales line widths and marker sizes (1 for ~500 px wide maps).
void DrawEpisodeMarks(Canvas& canvas, const MapPlacement& at, const NavGraph& graph,
                      const EpisodeDrawing& drawing, float success_radius_m, int num_actions,
                      int unit);

// Where the map sits on the figure canvas, for tests: canvas pixel = offset + map pixel.
struct EpisodeFigureLayout {
  int map_x = 0, map_y = 0;
  float metres_per_pixel = 0;
  ScaleBar scale_bar;
  int scale_bar_x = 0, scale_bar_y = 0;  // left end of the bar, on the canvas
};

Canvas DrawEpisodeFigure(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                         const NavGraph& graph, const EpisodeDrawing& drawing,
                         const EpisodeFigureOptions& options,
                         EpisodeFigureLayout* layout = nullptr);

// The files of one episode's scene, loaded for pictures: mesh, navmesh (the .navmesh beside the
// mesh, else built) and the navigation graph (<mesh stem>_connectivity.json, else empty).
struct EpisodeSceneFiles {
  Mesh mesh;
  NavMesh navmesh;
  NavGraph graph;
};
EpisodeSceneFiles LoadEpisodeScene(const SceneResolver& scenes, const std::string& scene_id);
// The episode with `episode_id`; throws InputError(field "episode_id") when there is none.
const Episode& FindEpisode(const EpisodeFile& file, int episode_id);
// Runs that one episode alone (one thread, no progress bar) with `make_agent`.
EpisodeResult RunSingleEpisode(const EpisodeFile& file, const Episode& episode,
                               const GroundTruth* gt, const SceneResolver& scenes,
                               const AgentFactory& make_agent, const RunConfig& config);

// Runs one episode with `make_agent` (recording its re-selections) and writes its figure to
// `path`; returns the result.
EpisodeResult VisualizeEpisode(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                               const SceneResolver& scenes, const AgentFactory& make_agent,
                               const RunConfig& config, const EpisodeFigureOptions& options,
                               const std::string& path);

}  // namespace safevln
