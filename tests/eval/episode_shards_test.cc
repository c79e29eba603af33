#include "safevln/eval/episode_shards.h"

#include <gtest/gtest.h>

#include <set>

#include "safevln/core/error.h"
#include "safevln/eval/episode_runner.h"

namespace safevln {
namespace {

Episode MakeEpisode(int id, const std::string& scene, double geodesic_m) {
  Episode e;
  e.episode_id = id;
  e.scene_id = scene;
  e.geodesic_distance = geodesic_m;
  return e;
}

// Scene costs 100, 100, 50, 50, 50, 50 (an episode of 2.5 m costs 10 steps + 40) on 2 shards:
// longest first onto the lighter shard gives 200 each.
TEST(AssignScenesToShards, LongestFirstOntoTheLightestShard) {
  EpisodeFile f;
  int id = 0;
  const std::vector<std::pair<std::string, int>> scenes = {{"a", 2}, {"b", 2}, {"c", 1},
                                                           {"d", 1}, {"e", 1}, {"f", 1}};
  for (const auto& [scene, n] : scenes) {
    for (int k = 0; k < n; ++k) f.episodes.push_back(MakeEpisode(id++, scene, 2.5));
  }
  std::vector<const Episode*> all;
  for (const Episode& e : f.episodes) all.push_back(&e);
  const auto owner = AssignScenesToShards(all, 2);
  ASSERT_EQ(owner.size(), 6u);
  double load[2] = {0, 0};
  for (const Episode* e : all) load[owner.at(e->scene_id)] += ExpectedEpisodeCost(*e);
  EXPECT_DOUBLE_EQ(load[0], load[1]);
  EXPECT_EQ(owner.at("a"), 0);  // ties go to the lower index
  EXPECT_EQ(owner.at("b"), 1);
  EXPECT_EQ(AssignScenesToShards(all, 2), owner);  // deterministic
  EXPECT_THROW(AssignScenesToShards(all, 0), ConfigError);
}

TEST(ShardOfEpisodes, ShardsPartitionTheRunsSelection) {
  EpisodeFile f;
  for (int i = 0; i < 40; ++i) {
    f.episodes.push_back(MakeEpisode(100 - i, "s" + std::to_string(i % 7), 1.0 + i % 5));
  }
  for (int n : {1, 2, 3, 8}) {
    std::multiset<int> seen;
    for (int k = 0; k < n; ++k) {
      const EpisodeFile part = ShardOfEpisodes(f, 30, k, n);
      std::set<std::string> scenes;
      for (const Episode& e : part.episodes) {
        seen.insert(e.episode_id);
        scenes.insert(e.scene_id);
      }
      // A scene never spans two shards: the union of shards' scenes is disjoint.
      for (int j = 0; j < k; ++j) {
        for (const Episode& e : ShardOfEpisodes(f, 30, j, n).episodes) {
          EXPECT_EQ(scenes.count(e.scene_id), 0u) << n;
        }
      }
    }
    std::multiset<int> want;
    for (const Episode* e : SelectEpisodes(f, 30)) want.insert(e->episode_id);
    EXPECT_EQ(seen, want) << n;
  }
}

}  // namespace
}  // namespace safevln
