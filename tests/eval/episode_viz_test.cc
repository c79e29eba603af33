#include "safevln/eval/episode_viz.h"

#include <gtest/gtest.h>

#include "safevln/render/ray_scene.h"
#include "walled_room.h"

namespace safevln {
namespace {

bool IsMagenta(const TopDownMap& map, const Vec3f& p) {
  const Vec2f px = map.ToPixel(p);
  const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
  return map.image.at(x, y, 0) == 200 && map.image.at(x, y, 1) == 0 && map.image.at(x, y, 2) == 200;
}

TEST(EpisodeViz, DynamicObstaclesAreDrawnToScaleWhereTheyStand) {
  const Mesh room = test_support::WalledRoom(0, 0, 6, 4);
  const NavMesh nav = NavMesh::Build(room);
  const RayScene scene(room);
  Episode e;
  e.start_position = Vec3f(1, 0, 2);
  e.goals = {{Vec3f(5, 0, 2), 3.0f}};
  EpisodeTrace trace;
  trace.positions = {e.start_position, Vec3f(1.25f, 0, 2)};
  trace.collided = {false};
  trace.obstacles = {NavObstacle::Cylinder(Vec3f(3, 0, 1), 0.25f, 1.7f)};
  const float mpp = 0.04f;
  const TopDownMap map = DrawEpisodeMap(scene, nav, room, e, NavGraph(), trace, mpp);
  EXPECT_TRUE(IsMagenta(map, Vec3f(3, 0, 1)));
  EXPECT_TRUE(IsMagenta(map, Vec3f(3.2f, 0, 1)));    // inside the 0.25 m radius
  EXPECT_FALSE(IsMagenta(map, Vec3f(3.35f, 0, 1)));  // outside it
  EXPECT_FALSE(IsMagenta(map, Vec3f(3, 0, 3)));
  trace.obstacles.clear();
  EXPECT_FALSE(
      IsMagenta(DrawEpisodeMap(scene, nav, room, e, NavGraph(), trace, mpp), Vec3f(3, 0, 1)));
}

}  // namespace
}  // namespace safevln
