// Building blocks of GenerateBenchmark shared by benchmark.cc and benchmark_house.cc.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "safevln/data/benchmark.h"
#include "safevln/data/ground_truth.h"
#include "safevln/data/scene_semantics.h"

namespace safevln::benchmark_internal {

// A generated house with its files written and everything needed to make episodes in it. The
// simulator owns the navmesh loaded back from the written .navmesh file, so geodesics and the
// oracle see exactly what a user of the files sees.
struct SceneBundle {
  std::string name;
  Mesh mesh;
  SceneSemantics semantics;
  std::unique_ptr<Simulator> sim;
  GeneratedNavGraph graph;
  HouseFiles files;
};

SceneBundle BuildScene(const std::string& scenes_dir, const std::string& name, uint64_t seed,
                       const BenchmarkConfig& config);

struct GraphPath {
  std::vector<int> viewpoints;  // start first, goal last
  float start_yaw = 0;
  float geodesic_m = 0;  // NavMesh::GeodesicDistance(start, goal)
};

// Up to `count` paths of min..max edges and geodesic range, start/goal pairs not in `used`
// (either direction), which is updated.
std::vector<GraphPath> SamplePaths(const SceneBundle& scene, int count,
                                   const BenchmarkConfig& config, Rng& rng,
                                   std::set<std::pair<int, int>>& used);

// Teacher actions: the greedy follower walks to each reference point in turn (goal radius of
// `follower`), then STOPs; locations = start + the position after every MOVE_FORWARD.
GtEntry OracleGroundTruth(Simulator& sim, const Vec3f& start, const Quatf& rotation,
                          const std::vector<Vec3f>& waypoints, const FollowerConfig& follower);

struct Trajectory {
  std::string scene;
  InstructionLanguage language = InstructionLanguage::kTemplated;
  GraphPath path;
  std::vector<Vec3f> reference;  // floor points of the path's viewpoints
  PathDescription description;
  std::vector<GeneratedInstruction> instructions;
  GtEntry gt;
  bool oracle_success = false;               // gt ends < 3 m (geodesic) from the goal
  std::vector<nlohmann::ordered_json> meta;  // one per instruction (the _meta.json.gz entry)
};

Trajectory MakeTrajectory(SceneBundle& scene, const GraphPath& path, const BenchmarkConfig& config,
                          Rng& rng);

// What the split files take from a trajectory (scene, texts, reference, start yaw, geodesic,
// ground truth, meta, oracle success) as JSON and back, exactly (floats round-trip), for
// sending a shard's houses to shard 0. Other fields come back empty.
nlohmann::ordered_json TrajectoryRecord(const Trajectory& t);
Trajectory TrajectoryFromRecord(const nlohmann::ordered_json& j);

}  // namespace safevln::benchmark_internal
