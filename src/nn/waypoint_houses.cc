// Houses with viewpoint graphs for the waypoint predictor: from a benchmark split on disk, or
// generated in memory.
#include <algorithm>
#include <cmath>
#include <set>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/data/episode.h"
#include "safevln/data/nav_graph.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

constexpr float kDefaultCameraAboveFloor = 1.385f;  // nav_graph_builder.h

float Horizontal(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// Straight, non-sliding moves reach the other end in both directions (BuildNavGraph's test).
bool StraightReach(const NavMesh& nav, const Vec3f& a, const Vec3f& b) {
  return Horizontal(nav.TryStep(a, b, false), b) <= 0.01f &&
         Horizontal(nav.TryStep(b, a, false), a) <= 0.01f;
}

}  // namespace

void GeneratedHousesConfig::Validate() const {
  if (count < 1) throw ConfigError("houses.count", "must be >= 1");
  if (!(min_spacing_m > 0.2f)) throw ConfigError("houses.min_spacing_m", "must be > 0.2");
  if (!(max_edge_m > 0.25f)) throw ConfigError("houses.max_edge_m", "must be > 0.25");
  house.Validate();
}

std::vector<WaypointHouse> LoadBenchmarkHouses(const std::string& root, const std::string& split,
                                               int max_houses) {
  const std::string episodes = root + "/" + split + "/" + split + ".json.gz";
  if (!FileExists(episodes)) {
    ThrowInput(episodes, "split",
               "episode file not found; run `safevln gen benchmark --out " + root + "` first");
  }
  std::set<std::string> names;
  for (const Episode& e : ReadEpisodes(episodes).episodes) names.insert(SceneName(e));
  std::vector<WaypointHouse> houses;
  for (const std::string& name : names) {
    if (max_houses > 0 && static_cast<int>(houses.size()) >= max_houses) break;
    const std::string dir = root + "/scenes/" + name + "/" + name;
    WaypointHouse h;
    h.name = name;
    h.mesh = LoadMesh(dir + ".ply");
    h.navmesh = std::make_shared<NavMesh>(NavMesh::Load(dir + ".navmesh"));
    const NavGraph graph = ReadNavGraph(dir + "_connectivity.json");
    std::vector<int> index(graph.viewpoints.size(), -1);
    for (size_t i = 0; i < graph.viewpoints.size(); ++i) {
      const Viewpoint& v = graph.viewpoints[i];
      if (!v.included) continue;
      const float up = static_cast<float>(v.height.value_or(kDefaultCameraAboveFloor));
      const auto snapped = h.navmesh->Snap(v.position - Vec3f(0, up, 0));
      if (!snapped) continue;
      index[i] = static_cast<int>(h.floor.size());
      h.floor.push_back(*snapped);
    }
    h.neighbours.resize(h.floor.size());
    for (size_t i = 0; i < graph.viewpoints.size(); ++i) {
      if (index[i] < 0) continue;
      for (int j : graph.viewpoints[i].unobstructed) {
        if (index[static_cast<size_t>(j)] >= 0) h.neighbours[index[i]].push_back(index[j]);
      }
    }
    houses.push_back(std::move(h));
  }
  return houses;
}

std::vector<WaypointHouse> GenerateWaypointHouses(const GeneratedHousesConfig& config) {
  config.Validate();
  std::vector<WaypointHouse> houses;
  for (int i = 0; i < config.count; ++i) {
    const uint64_t seed = DeriveSeed(config.seed, static_cast<uint64_t>(i));
    Rng rng(seed);
    WaypointHouse h;
    h.name = "gen_" + std::to_string(config.seed) + "_" + std::to_string(i);
    h.mesh = GenerateHouse(config.house, rng);
    h.navmesh = std::make_shared<NavMesh>(NavMesh::Build(h.mesh));
    const NavMesh& nav = *h.navmesh;
    // Dart throwing: clear candidates first, then any candidate, keeping min spacing.
    const double area = nav.IslandArea(0);
    const int darts = static_cast<int>(area * 15.0) + 50;
    std::vector<Vec3f> candidates, clear, rest;
    for (int k = 0; k < darts; ++k) candidates.push_back(nav.RandomNavigablePoint(rng, 0));
    for (const Vec3f& c : candidates) {
      (nav.DistanceToClosestObstacle(c, 0.5f) >= 0.25f ? clear : rest).push_back(c);
    }
    for (const auto* pool : {&clear, &rest}) {
      for (const Vec3f& c : *pool) {
        const bool far = std::all_of(h.floor.begin(), h.floor.end(), [&](const Vec3f& p) {
          return Horizontal(p, c) >= config.min_spacing_m;
        });
        if (far) h.floor.push_back(c);
      }
    }
    h.neighbours.resize(h.floor.size());
    for (size_t a = 0; a < h.floor.size(); ++a) {
      for (size_t b = a + 1; b < h.floor.size(); ++b) {
        if (Horizontal(h.floor[a], h.floor[b]) > config.max_edge_m) continue;
        if (std::abs(h.floor[a].y() - h.floor[b].y()) > 0.5f) continue;
        if (!StraightReach(nav, h.floor[a], h.floor[b])) continue;
        h.neighbours[a].push_back(static_cast<int>(b));
        h.neighbours[b].push_back(static_cast<int>(a));
      }
    }
    for (auto& n : h.neighbours) std::sort(n.begin(), n.end());
    houses.push_back(std::move(h));
  }
  return houses;
}

}  // namespace safevln
