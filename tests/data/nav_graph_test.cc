#include "safevln/data/nav_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"
#include "test_paths.h"

namespace safevln {
namespace {

using nlohmann::json;

const NavGraph& Zsno() {
  static const NavGraph g = ReadNavGraph(testing::ConnectivityPath("zsNo4HB9uLZ"));
  return g;
}

TEST(NavGraph, ReadsRealGraphInHabitatFrame) {
  const NavGraph& g = Zsno();
  ASSERT_EQ(g.size(), 53);
  const json raw = ReadJsonFile(testing::ConnectivityPath("zsNo4HB9uLZ"));
  for (int i = 0; i < g.size(); ++i) {
    const Viewpoint& v = g.viewpoints[static_cast<size_t>(i)];
    const json& r = raw[static_cast<size_t>(i)];
    EXPECT_EQ(v.image_id, r["image_id"].get<std::string>());
    // habitat (x, y, z) = matterport (x, z, -y) of the pose's translation column.
    EXPECT_FLOAT_EQ(v.position.x(), r["pose"][3].get<float>());
    EXPECT_FLOAT_EQ(v.position.y(), r["pose"][11].get<float>());
    EXPECT_FLOAT_EQ(v.position.z(), -r["pose"][7].get<float>());
    ASSERT_TRUE(v.height.has_value());
    EXPECT_GT(*v.height, 0.9);  // 0.95..1.57 m on this scan
    EXPECT_LT(*v.height, 1.6);
    // Edges are listed from both ends and never to the viewpoint itself.
    for (int k : v.unobstructed) {
      EXPECT_NE(k, i);
      const auto& back = g.viewpoints[static_cast<size_t>(k)].unobstructed;
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), i)) << i << "-" << k;
    }
  }
  EXPECT_EQ(g.NumUnobstructedEdges(), 84);
  EXPECT_EQ(g.Find(g.viewpoints[17].image_id), 17);
  EXPECT_FALSE(g.Find("nope").has_value());
  EXPECT_EQ(ReadNavGraph(testing::ConnectivityPath("17DRP5sb8fy")).size(), 48);
}

// R2R-CE reference paths were built from the R2R viewpoint sequences: every point after the
// start is a viewpoint projected to the navmesh floor, consecutive points are unobstructed
// neighbours, and only some starts were moved (onto the navmesh) by up to 0.35 m.
TEST(NavGraph, ValUnseenReferencePathsLandOnViewpoints) {
  const EpisodeFile f = ReadEpisodes(testing::ValUnseenPath());
  const NavGraph& g = Zsno();
  int points = 0, moved_starts = 0, episodes = 0;
  float worst_inner = 0, worst_start = 0, min_dy = 1e9f, max_dy = -1e9f;
  for (const Episode& e : f.episodes) {
    if (SceneName(e) != "zsNo4HB9uLZ") continue;
    ++episodes;
    std::vector<int> ids;
    for (size_t k = 0; k < e.reference_path.size(); ++k) {
      const Vec3f& p = e.reference_path[k];
      const auto vp = NearestViewpoint(g, p, 0.5f);
      ASSERT_TRUE(vp.has_value()) << e.episode_id << " point " << k;
      const Vec3f& q = g.viewpoints[static_cast<size_t>(*vp)].position;
      const float h = Vec2f(q.x() - p.x(), q.z() - p.z()).norm();
      if (k == 0) {
        worst_start = std::max(worst_start, h);
        moved_starts += h > 1e-3f;
      } else {
        worst_inner = std::max(worst_inner, h);
      }
      min_dy = std::min(min_dy, q.y() - p.y());
      max_dy = std::max(max_dy, q.y() - p.y());
      ids.push_back(*vp);
      ++points;
    }
    for (size_t k = 1; k < ids.size(); ++k) {
      const auto& nb = g.viewpoints[static_cast<size_t>(ids[k - 1])].unobstructed;
      EXPECT_TRUE(std::binary_search(nb.begin(), nb.end(), ids[k])) << e.episode_id;
    }
  }
  EXPECT_EQ(episodes, 300);
  EXPECT_EQ(points, 1755);
  // The connectivity file prints 6 significant digits: 1e-3 m is far above that rounding.
  EXPECT_LT(worst_inner, 1e-3f);
  EXPECT_LT(worst_start, 0.35f);
  EXPECT_LE(moved_starts, 39);  // 13 trajectories x 3 instructions in this split
  // Camera height above the reference (floor) point: 1.327 .. 1.402 m on this scan.
  EXPECT_GT(min_dy, 1.30f);
  EXPECT_LT(max_dy, 1.42f);
  std::printf(
      "zsNo4HB9uLZ: %d points, inner max %.2e m, start max %.3f m (%d moved), camera-floor "
      "%.3f..%.3f m\n",
      points, worst_inner, worst_start, moved_starts, min_dy, max_dy);
}

TEST(NavGraph, WriterReproducesTheOriginalFile) {
  for (const char* scan : {"zsNo4HB9uLZ", "17DRP5sb8fy"}) {
    const std::string path = testing::ConnectivityPath(scan);
    const NavGraph g = ReadNavGraph(path);
    EXPECT_EQ(json::parse(NavGraphToText(g)), ReadJsonFile(path)) << scan;
    // Byte for byte too, except that the original writer spelled numbers below 1e-4 in fixed
    // notation (-0.0000757338 in one zsNo4HB9uLZ pose) where Python and we write -7.57338e-05.
    if (std::string(scan) == "17DRP5sb8fy") {
      EXPECT_TRUE(NavGraphToText(g) == ReadFileBytes(path));
    }
    const std::string dir = testing::ScratchDir("graph");
    WriteNavGraph(dir + "/g.json", g);
    const NavGraph back = ReadNavGraph(dir + "/g.json");
    EXPECT_TRUE(back.viewpoints == g.viewpoints) << scan;
    WriteNavGraph(dir + "/h.json", back);
    EXPECT_EQ(ReadFileBytes(dir + "/g.json"), ReadFileBytes(dir + "/h.json"));
  }
}

TEST(NavGraph, GeneratedGraphWritesPositionIntoPose) {
  NavGraph g;
  g.viewpoints.resize(2);
  g.viewpoints[0].image_id = "a";
  g.viewpoints[0].position = Vec3f(1.5f, 1.25f, -2.0f);
  g.viewpoints[0].unobstructed = {1};
  g.viewpoints[1].image_id = "b";
  g.viewpoints[1].unobstructed = {0};
  g.viewpoints[1].visible = {0};
  g.viewpoints[1].height = 1.5;
  const json j = json::parse(NavGraphToText(g));
  EXPECT_EQ(j[0]["pose"][3].get<double>(), 1.5);    // matterport x
  EXPECT_EQ(j[0]["pose"][7].get<double>(), 2.0);    // matterport y = -habitat z
  EXPECT_EQ(j[0]["pose"][11].get<double>(), 1.25);  // matterport z = habitat y
  EXPECT_EQ(j[0]["unobstructed"], json({false, true}));
  EXPECT_FALSE(j[0].contains("height"));
  const NavGraph back = NavGraphFromJson(j, "gen");
  EXPECT_EQ(back.viewpoints[0].position, g.viewpoints[0].position);
  EXPECT_EQ(back.viewpoints[1].visible, std::vector<int>{0});
  EXPECT_EQ(back.viewpoints[1].height, 1.5);
  EXPECT_EQ(back.NumUnobstructedEdges(), 1);
}

TEST(NavGraph, BadInputNamesViewpointAndField) {
  json doc = ReadJsonFile(testing::ConnectivityPath("17DRP5sb8fy"));
  doc[3]["visible"].erase(0);
  try {
    NavGraphFromJson(doc, "c.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "c.json: viewpoint 3: visible: expected 48 booleans (one per viewpoint), got 47");
  }
  doc = ReadJsonFile(testing::ConnectivityPath("17DRP5sb8fy"));
  doc[5].erase("pose");
  EXPECT_THROW(NavGraphFromJson(doc, "c.json"), InputError);
}

TEST(NavGraph, NearestViewpointIsHorizontalAndBounded) {
  NavGraph g;
  g.viewpoints.resize(2);
  g.viewpoints[0].position = Vec3f(0, 1.5f, 0);
  g.viewpoints[1].position = Vec3f(1, -3.0f, 0);
  EXPECT_EQ(NearestViewpoint(g, Vec3f(0.9f, 1.5f, 0), 0.5f), 1);  // height ignored
  EXPECT_EQ(NearestViewpoint(g, Vec3f(0.1f, 0, 0.1f), 0.5f), 0);
  EXPECT_FALSE(NearestViewpoint(g, Vec3f(0.5f, 0, 0.6f), 0.5f).has_value());
}

}  // namespace
}  // namespace safevln
