#include "safevln/eval/episode_viz.h"

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {
// Graph viewpoints are camera centres; draw them on the floor of the episode.
Vec3f Floor(const Vec3f& p, float floor_y) { return Vec3f(p.x(), floor_y, p.z()); }
}  // namespace

TopDownMap DrawEpisodeMap(const RayScene& scene, const NavMesh& navmesh, const Mesh& mesh,
                          const Episode& episode, const NavGraph& graph, const EpisodeTrace& trace,
                          float metres_per_pixel) {
  // Cut the view just above the episode's floor so other storeys do not hide it.
  Aabb bounds = mesh.Bounds();
  const float floor_y = episode.start_position.y();
  bounds.min.y() = floor_y - 0.5f;
  TopDownMap map = RenderTopDown(scene, navmesh, bounds, metres_per_pixel, 2.7f);
  static const uint8_t kGraph[3] = {140, 140, 140}, kRef[3] = {40, 90, 230};
  static const uint8_t kPath[3] = {250, 150, 20}, kHit[3] = {220, 0, 0};
  static const uint8_t kStart[3] = {20, 160, 40}, kGoal[3] = {40, 40, 220};
  static const uint8_t kObstacle[3] = {200, 0, 200};
  for (const Viewpoint& v : graph.viewpoints) {
    for (int j : v.unobstructed) {
      DrawPolyline(map, {Floor(v.position, floor_y), Floor(graph.viewpoints[j].position, floor_y)},
                   kGraph, 1);
    }
  }
  for (const Viewpoint& v : graph.viewpoints)
    DrawDisc(map, Floor(v.position, floor_y), 2.5f, kGraph);
  DrawPolyline(map, episode.reference_path, kRef, 2);
  DrawPolyline(map, trace.positions, kPath, 2);
  for (size_t i = 0; i < trace.collided.size(); ++i) {
    if (trace.collided[i]) DrawDisc(map, trace.positions[i + 1], 3.0f, kHit);
  }
  for (const NavObstacle& o : trace.obstacles) {
    if (o.shape == NavObstacle::Shape::kCylinder) {
      DrawDisc(map, o.base_center, o.radius / metres_per_pixel, kObstacle);
    }
  }
  DrawDisc(map, episode.start_position, 5.0f, kStart);
  if (!episode.goals.empty()) DrawDisc(map, episode.goals.front().position, 5.0f, kGoal);
  return map;
}

EpisodeResult VisualizeEpisode(const EpisodeFile& file, int episode_id, const GroundTruth* gt,
                               const SceneResolver& scenes, const AgentFactory& make_agent,
                               const RunConfig& config, const std::string& png_path) {
  const Episode* episode = nullptr;
  for (const Episode& e : file.episodes) {
    if (e.episode_id == episode_id) episode = &e;
  }
  if (!episode) ThrowInput("", "episode_id", "no episode with id " + std::to_string(episode_id));
  EpisodeFile one;
  one.vocab = file.vocab;
  one.episodes = {*episode};
  RunConfig cfg = config;
  cfg.num_threads = 1;
  cfg.progress = false;
  const RunResult run = RunEpisodes(one, gt, scenes, make_agent, cfg);
  const std::string mesh_path = scenes.MeshPath(episode->scene_id);
  const Mesh mesh = LoadMesh(mesh_path);
  const NavMesh nav = FileExists(scenes.NavMeshPath(episode->scene_id))
                          ? NavMesh::Load(scenes.NavMeshPath(episode->scene_id))
                          : NavMesh::Build(mesh);
  const std::string stem = mesh_path.substr(0, mesh_path.find_last_of('.'));
  const NavGraph graph = FileExists(stem + "_connectivity.json")
                             ? ReadNavGraph(stem + "_connectivity.json")
                             : NavGraph();
  const RayScene scene(mesh);
  WritePng(png_path,
           DrawEpisodeMap(scene, nav, mesh, *episode, graph, run.episodes[0].trace).image);
  return run.episodes[0];
}

}  // namespace safevln
