#include "safevln/data/scene_shards.h"

#include <algorithm>

#include "safevln/core/error.h"

namespace safevln {

double ExpectedEpisodeCost(const Episode& episode) {
  return episode.geodesic_distance / 0.25 + 40.0;
}

std::map<std::string, int> AssignScenesToShards(const std::vector<const Episode*>& episodes,
                                                int num_shards) {
  if (num_shards < 1) throw ConfigError("shards", "expected >= 1");
  std::map<std::string, double> scene_cost;
  for (const Episode* e : episodes) scene_cost[e->scene_id] += ExpectedEpisodeCost(*e);
  std::vector<std::pair<std::string, double>> scenes(scene_cost.begin(), scene_cost.end());
  std::stable_sort(scenes.begin(), scenes.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<double> load(num_shards, 0.0);
  std::map<std::string, int> out;
  for (const auto& [scene, cost] : scenes) {
    const int k = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    out[scene] = k;
    load[k] += cost;
  }
  return out;
}

}  // namespace safevln
