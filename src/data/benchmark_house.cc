// Per-house work of the benchmark: scene files, graph paths, instructions and oracle actions.
#include <algorithm>
#include <cmath>

#include "benchmark_internal.h"
#include "safevln/core/file_io.h"
#include "safevln/core/math.h"
#include "safevln/data/instruction_grounding.h"
#include "safevln/data/nav_graph.h"
#include "safevln/scene/loader.h"

namespace safevln::benchmark_internal {
namespace {

constexpr uint64_t kGraphStream = 1;
constexpr float kSuccessDistance = 3.0f;
constexpr int kMaxActionsPerWaypoint = 120;

bool Endpoint(const GeneratedNavGraph& g, int v) {
  return g.graph.viewpoints[static_cast<size_t>(v)].included &&
         !g.doorway[static_cast<size_t>(v)] && g.room[static_cast<size_t>(v)] >= 0;
}

nlohmann::ordered_json EpisodeMeta(const Trajectory& t, const GeneratedInstruction& ins,
                                   const SceneSemantics& sem, const GeneratedNavGraph& graph) {
  using nlohmann::ordered_json;
  ordered_json m;
  m["scene"] = t.scene;
  m["trajectory_viewpoints"] = ordered_json::array();
  for (int v : t.path.viewpoints) {
    m["trajectory_viewpoints"].push_back(graph.graph.viewpoints[static_cast<size_t>(v)].image_id);
  }
  auto rooms = [&](const std::vector<int>& ids) {
    ordered_json a = ordered_json::array();
    for (int r : ids) a.push_back({{"id", r}, {"type", sem.rooms[static_cast<size_t>(r)].type}});
    return a;
  };
  auto objects = [&](const std::vector<int>& ids) {
    ordered_json a = ordered_json::array();
    for (int o : ids) {
      const SceneObject& so = sem.objects[static_cast<size_t>(o)];
      a.push_back({{"instance_id", so.instance_id}, {"class", so.class_name}});
    }
    return a;
  };
  m["rooms_passed"] = rooms(t.description.rooms);
  m["objects_near_path"] = objects(t.description.nearby_objects);
  m["rooms_named"] = rooms(ins.rooms_named);
  m["objects_named"] = objects(ins.objects_named);
  m["oracle_success"] = t.oracle_success;
  if (t.language == InstructionLanguage::kR2r) {
    // What the grounding checker verifies (r2r instructions only).
    m["turns_named"] = ordered_json::array();
    for (const NamedTurn& n : ins.turns_named) {
      m["turns_named"].push_back({{"vertex", n.vertex}, {"direction", n.direction}});
    }
    m["sides_named"] = ordered_json::array();
    for (const NamedSide& n : ins.sides_named) {
      m["sides_named"].push_back(
          {{"instance_id", sem.objects[static_cast<size_t>(n.object)].instance_id},
           {"side", n.side}});
    }
    m["stop_object"] =
        ins.stop_object >= 0
            ? ordered_json(sem.objects[static_cast<size_t>(ins.stop_object)].instance_id)
            : ordered_json(nullptr);
  }
  return m;
}

}  // namespace

SceneBundle BuildScene(const std::string& scenes_dir, const std::string& name, uint64_t seed,
                       const BenchmarkConfig& cfg) {
  SceneBundle b;
  b.name = name;
  const std::string dir = scenes_dir + "/" + name;
  MakeDirs(dir);
  b.files.ply = dir + "/" + name + ".ply";
  b.files.navmesh = dir + "/" + name + ".navmesh";
  b.files.semantic = dir + "/" + name + ".semantic.json";
  b.files.connectivity = dir + "/" + name + "_connectivity.json";
  Rng rng(seed);
  b.mesh = GenerateHouse(cfg.house, rng);
  NavMesh::Build(b.mesh, cfg.navmesh).Save(b.files.navmesh);
  SavePly(b.mesh, b.files.ply);
  b.semantics = ExtractSemantics(b.mesh, cfg.instructions.language == InstructionLanguage::kR2r);
  WriteSceneSemantics(b.files.semantic, b.semantics);
  b.sim = std::make_unique<Simulator>(b.mesh, NavMesh::Load(b.files.navmesh), cfg.sim);
  Rng graph_rng(DeriveSeed(seed, kGraphStream));
  b.graph = BuildNavGraph(b.sim->navmesh(), b.sim->ray_scene(), b.semantics, cfg.graph, graph_rng);
  WriteNavGraph(b.files.connectivity, b.graph.graph);
  b.files.island_area_m2 = b.sim->navmesh().IslandArea(0);
  b.files.num_rooms = static_cast<int>(b.mesh.rooms.size());
  b.files.num_viewpoints = b.graph.graph.size();
  return b;
}

std::vector<GraphPath> SamplePaths(const SceneBundle& scene, int count, const BenchmarkConfig& cfg,
                                   Rng& rng, std::set<std::pair<int, int>>& used) {
  const GeneratedNavGraph& g = scene.graph;
  const NavMesh& nav = scene.sim->navmesh();
  std::vector<int> starts;
  for (int v = 0; v < g.graph.size(); ++v) {
    if (Endpoint(g, v)) starts.push_back(v);
  }
  std::vector<GraphPath> out;
  if (starts.empty()) return out;
  for (int attempt = 0; attempt < 40 * count && static_cast<int>(out.size()) < count; ++attempt) {
    const int s = starts[rng.UniformInt(starts.size())];
    const std::vector<int> pred = ShortestPathTree(g.graph, s, nullptr);
    const bool cross = rng.Bernoulli(cfg.cross_room_fraction);
    std::vector<std::vector<int>> candidates;
    for (int t : starts) {
      if (t == s || used.count({s, t}) || used.count({t, s})) continue;
      if (cross != (g.room[static_cast<size_t>(t)] != g.room[static_cast<size_t>(s)])) continue;
      std::vector<int> p = TracePath(pred, s, t);
      const int edges = static_cast<int>(p.size()) - 1;
      if (edges >= cfg.min_edges && edges <= cfg.max_edges) candidates.push_back(std::move(p));
    }
    if (candidates.empty()) continue;
    GraphPath path;
    path.viewpoints = candidates[rng.UniformInt(candidates.size())];
    const Vec3f& a = g.floor[static_cast<size_t>(s)];
    const Vec3f& b = g.floor[static_cast<size_t>(path.viewpoints.back())];
    path.geodesic_m = nav.GeodesicDistance(a, b);
    path.start_yaw = static_cast<float>(rng.Uniform(-kPi, kPi));
    if (!std::isfinite(path.geodesic_m) || path.geodesic_m < cfg.min_geodesic_m ||
        path.geodesic_m > cfg.max_geodesic_m) {
      continue;
    }
    used.insert({s, path.viewpoints.back()});
    out.push_back(std::move(path));
  }
  return out;
}

GtEntry OracleGroundTruth(Simulator& sim, const Vec3f& start, const Quatf& rotation,
                          const std::vector<Vec3f>& waypoints, const FollowerConfig& follower) {
  sim.Reset(start, rotation);
  GtEntry gt;
  gt.locations.push_back(start);
  const int limit = sim.config().max_actions - 1;  // keep room for the final STOP
  auto step = [&](Action a) {
    const StepResult r = sim.Step(a);
    gt.actions.push_back(static_cast<int>(a));
    if (a == Action::kMoveForward) {
      gt.locations.push_back(r.state.position);
      ++gt.forward_steps;
    }
  };
  for (size_t w = 1; w < waypoints.size(); ++w) {
    GreedyGeodesicFollower f(sim, waypoints[w], follower);
    for (int k = 0; k < kMaxActionsPerWaypoint && static_cast<int>(gt.actions.size()) < limit;
         ++k) {
      const Action a = f.NextAction(sim.state());
      if (a == Action::kStop) break;
      step(a);
    }
  }
  step(Action::kStop);
  return gt;
}

Trajectory MakeTrajectory(SceneBundle& scene, const GraphPath& path, const BenchmarkConfig& cfg,
                          Rng& rng) {
  Trajectory t;
  t.scene = scene.name;
  t.language = cfg.instructions.language;
  t.path = path;
  for (int v : path.viewpoints) t.reference.push_back(scene.graph.floor[static_cast<size_t>(v)]);
  t.description = DescribePath(scene.semantics, t.reference, path.start_yaw, cfg.instructions);
  if (cfg.instructions.language == InstructionLanguage::kR2r) {
    KeepVisibleLandmarks(scene.semantics, scene.sim->ray_scene(), cfg.instructions, &t.description);
  }
  t.instructions = GenerateInstructions(scene.semantics, t.description, cfg.instructions_per_path,
                                        rng, cfg.instructions);
  t.gt = OracleGroundTruth(*scene.sim, t.reference.front(), QuatFromYaw(path.start_yaw),
                           t.reference, cfg.follower);
  const float d =
      scene.sim->navmesh().GeodesicDistance(scene.sim->state().position, t.reference.back());
  t.oracle_success = d < kSuccessDistance;
  for (const GeneratedInstruction& g : t.instructions) {
    t.meta.push_back(EpisodeMeta(t, g, scene.semantics, scene.graph));
  }
  return t;
}

}  // namespace safevln::benchmark_internal
