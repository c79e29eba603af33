// The agent's LiDAR occupancy sensor: one rig per LiDAR height, so the paper's mixed-height
// fusions (2-D at 1.0 m with 3-D at 1.5 m) see what each height sees.
#include "safevln/agent/occupancy_sensor.h"

#include <gtest/gtest.h>

#include "agent_fixtures.h"
#include "safevln/core/error.h"
#include "safevln/render/ray_scene.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln {
namespace {

using agent_test::AddSolid;
using agent_test::Room;

// A low box 1.5 m ahead (up to 1.2 m high) and a shelf 1.5 m to the right (1.3 m to 2.0 m):
// a scan at 1.0 m sees only the box, one at 1.5 m only the shelf. The walls are 4 m away,
// beyond the mask's 3 m.
class OccupancySensorTest : public ::testing::Test {
 protected:
  OccupancySensorTest() : room_(Room(-4, -4, 4, 4)) {
    AddSolid(&room_, Aabb::Of(-0.3f, 0.0f, -1.6f, 0.3f, 1.2f, -1.4f), "box");
    AddSolid(&room_, Aabb::Of(1.4f, 1.3f, -0.3f, 1.6f, 2.0f, 0.3f), "shelf");
    scene_ = std::make_unique<RayScene>(room_);
  }
  PolarGrid Sense(bool use_2d, bool use_3d, float height_m, float height_3d_m = 0.0f,
                  int* rigs = nullptr) {
    OccupancySensorConfig c;
    c.use_2d = use_2d;
    c.use_3d = use_3d;
    c.lidar_height_m = height_m;
    c.lidar_3d_height_m = height_3d_m;
    OccupancySensor s(PanoramaConfig(), c);
    if (rigs) *rigs = s.num_rigs();
    return s.Sense(*scene_, Vec3f(0, 0, 0), 0.0f);
  }
  static constexpr int kAhead = 0, kRight = 30;  // heading rows (3 deg each, clockwise)
  static constexpr int kBeyond = 8;              // 2.25 m: behind both obstacles
  Mesh room_;
  std::unique_ptr<RayScene> scene_;
};

TEST_F(OccupancySensorTest, EachHeightSeesWhatIsAtItsHeight) {
  const PolarGrid low = Sense(true, false, 1.0f);
  EXPECT_LT(low.at(kAhead, kBeyond), 0.0f);
  EXPECT_EQ(low.at(kRight, kBeyond), 0.0f);
  const PolarGrid high = Sense(true, false, 1.5f);
  EXPECT_EQ(high.at(kAhead, kBeyond), 0.0f);
  EXPECT_LT(high.at(kRight, kBeyond), 0.0f);
}

TEST_F(OccupancySensorTest, MixedHeightsFuseTheMasksOfTwoRigs) {
  int rigs = 0;
  const PolarGrid mixed = Sense(true, true, 1.0f, 1.5f, &rigs);
  EXPECT_EQ(rigs, 2);
  const PolarGrid expected = FuseMasks(Sense(true, false, 1.0f), Sense(false, true, 1.5f));
  EXPECT_EQ(mixed.data, expected.data);
  EXPECT_LT(mixed.at(kAhead, kBeyond), 0.0f);  // the 2-D LiDAR's box
  EXPECT_LT(mixed.at(kRight, kBeyond), 0.0f);  // the 3-D LiDAR's shelf
  // The 2-D LiDAR alone at 1.0 m misses the shelf that the fusion adds.
  EXPECT_NE(Sense(true, false, 1.0f).data, mixed.data);
}

TEST_F(OccupancySensorTest, OneHeightUsesOneRigAndTheSameFusion) {
  int rigs = 0;
  const PolarGrid both = Sense(true, true, 1.0f, 0.0f, &rigs);
  EXPECT_EQ(rigs, 1);
  EXPECT_EQ(both.data, FuseMasks(Sense(true, false, 1.0f), Sense(false, true, 1.0f)).data);
  EXPECT_EQ(Sense(true, true, 1.0f, 1.0f, &rigs).data, both.data);
  EXPECT_EQ(rigs, 1);
  // A 3-D LiDAR alone at its own height.
  EXPECT_EQ(Sense(false, true, 1.0f, 1.5f).data, Sense(false, true, 1.5f).data);
}

TEST(OccupancySensorConfig, RefusesANegativeHeight) {
  OccupancySensorConfig c;
  c.lidar_3d_height_m = -1.0f;
  EXPECT_THROW(c.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
