#include "safevln/grid/egocentric_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "safevln/core/error.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/mesh.h"

namespace safevln {
namespace {

// Interior [-2.2, 2.6] x [-2.4, 1.9] (walls 0.2 m thick, 2.5 m tall) with a 0.8 m tall box at
// x [0.7, 1.3], z [-1.6, -0.9]. The box is lower than the 1.25 m camera, so its whole top
// face is seen and its footprint is fully observed.
struct Room {
  float x0 = -2.2f, x1 = 2.6f, z0 = -2.4f, z1 = 1.9f;
  Aabb box = Aabb::Of(0.7f, 0.0f, -1.6f, 1.3f, 0.8f, -0.9f);

  Mesh MakeMesh() const {
    Mesh m;
    const uint32_t mat = m.AddMaterial("grey", Vec3f(0.6f, 0.6f, 0.6f));
    const TriangleLabel label{};
    const float t = 0.2f, h = 2.5f;
    m.AddBox(Aabb::Of(x0 - t, -0.1f, z0 - t, x1 + t, 0.0f, z1 + t), mat, label);
    m.AddBox(Aabb::Of(x0 - t, 0, z0 - t, x0, h, z1 + t), mat, label);
    m.AddBox(Aabb::Of(x1, 0, z0 - t, x1 + t, h, z1 + t), mat, label);
    m.AddBox(Aabb::Of(x0, 0, z0 - t, x1, h, z0), mat, label);
    m.AddBox(Aabb::Of(x0, 0, z1, x1, h, z1 + t), mat, label);
    m.AddBox(box, mat, label);
    return m;
  }

  // Horizontal distance from (x, z) to the seen obstacle surfaces in the height band: the
  // inner wall faces and the box footprint.
  float DistanceToObstacles(float x, float z) const {
    auto rect = [&](float ax, float az, float bx, float bz) {
      const float dx = std::max({ax - x, 0.0f, x - bx});
      const float dz = std::max({az - z, 0.0f, z - bz});
      return std::hypot(dx, dz);
    };
    return std::min({rect(x0, z0, x0, z1), rect(x1, z0, x1, z1), rect(x0, z0, x1, z0),
                     rect(x0, z1, x1, z1),
                     rect(box.min.x(), box.min.z(), box.max.x(), box.max.z())});
  }
};

std::vector<ImageF> RenderDepth(const Mesh& mesh, const Vec3f& agent, float yaw) {
  const RayScene scene(mesh);
  PanoramaConfig cfg;  // camera at 1.25 m, 12 x 256^2 depth
  return RenderPanorama(scene, agent, yaw, cfg).depth;
}

// Every cell against the analytic footprint: a cell whose centre lies within r of a seen
// obstacle surface must be blocked (less 4 cm for the pixel spacing on the box top at grazing
// view), and a blocked cell must lie within r + one cell diagonal of one (its raw cell touches
// the surface). Surfaces outside the grid are not seen by it. Everything else, including the unseen
// space behind the walls, is free.
void ExpectFootprint(const Room& room, const Vec3f& agent, float yaw, float margin) {
  EgocentricGridConfig cfg;
  cfg.inflation_margin_m = margin;
  const EgocentricGridBuilder builder(PanoramaGeometry::Standard12(1.25f), 256, 256, cfg);
  OccupancyGrid grid, raw;
  builder.Build(RenderDepth(room.MakeMesh(), agent, yaw), &grid, &raw);
  ASSERT_EQ(grid.width(), 50);
  ASSERT_EQ(grid.height(), 50);
  const float r = cfg.agent_radius_m + margin;
  const float diag = static_cast<float>(cfg.cell_size_m * std::sqrt(2.0));
  int must_block = 0, must_free = 0;
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 50; ++x) {
      const Vec3f w = EgocentricToWorld(agent, yaw, grid.CellCenter({x, y}));
      const float d = room.DistanceToObstacles(w.x(), w.z());
      // Surfaces outside the grid mark nothing: only cells whose r-disc lies inside it.
      const Vec2f c = grid.CellCenter({x, y});
      const bool inner = std::max(std::fabs(c.x()), std::fabs(c.y())) < 3.125f - r;
      if (d <= r - 0.04f && inner) {
        EXPECT_TRUE(grid.Blocked(x, y)) << x << "," << y << " d=" << d;
        ++must_block;
      } else if (d > r + diag + 0.01f) {
        EXPECT_TRUE(grid.Passable(x, y)) << x << "," << y << " d=" << d;
        ++must_free;
      }
      if (raw.Blocked(x, y)) {
        EXPECT_LE(d, 0.5f * diag + 0.01f) << x << "," << y;
      }
    }
  }
  EXPECT_GT(must_block, 100);
  EXPECT_GT(must_free, 1000);
  EXPECT_TRUE(grid.Passable(builder.AgentCell()));
}

TEST(EgocentricGrid, BlockedCellsMatchInflatedFootprintAxisAligned) {
  ExpectFootprint(Room(), Vec3f(0.05f, 0.0f, 0.1f), 0.0f, 0.0f);
}

TEST(EgocentricGrid, BlockedCellsMatchInflatedFootprintRotatedAndWithMargin) {
  ExpectFootprint(Room(), Vec3f(-0.3f, 0.0f, 0.2f), 0.4f, 0.0f);
  ExpectFootprint(Room(), Vec3f(-0.3f, 0.0f, 0.2f), -1.1f, 0.15f);
}

TEST(EgocentricGrid, AxesAreRightAndForward) {
  const Room room;
  const Vec3f agent(0.05f, 0.0f, 0.1f);
  const EgocentricGridBuilder builder(PanoramaGeometry::Standard12(1.25f), 256, 256);
  EXPECT_EQ(builder.AgentCell(), (Cell{25, 25}));
  const OccupancyGrid grid = builder.Build(RenderDepth(room.MakeMesh(), agent, 0.0f));
  // The box centre (1.0, -1.25) is 0.95 m to the right and 1.35 m ahead of the agent.
  EXPECT_TRUE(grid.Blocked(32, 35));
  EXPECT_TRUE(grid.Passable(50 - 1 - 32, 35));  // mirrored to the left
  EXPECT_TRUE(grid.Passable(32, 50 - 1 - 35));  // mirrored behind
}

TEST(EgocentricGrid, FrameConversionsRoundTrip) {
  const Vec3f agent(1.0f, 0.3f, -2.0f);
  // Yaw 0 faces -z: right is +x.
  Vec2f l = WorldToEgocentric(agent, 0.0f, agent + Vec3f(1.0f, 0.0f, -2.0f));
  EXPECT_NEAR(l.x(), 1.0f, 1e-6f);
  EXPECT_NEAR(l.y(), 2.0f, 1e-6f);
  // Yaw +90 deg faces -x: right is -z.
  const float q = static_cast<float>(kPi / 2);
  l = WorldToEgocentric(agent, q, agent + Vec3f(-2.0f, 0.0f, -1.0f));
  EXPECT_NEAR(l.x(), 1.0f, 1e-6f);
  EXPECT_NEAR(l.y(), 2.0f, 1e-6f);
  const Vec3f p(3.1f, 0.3f, 0.7f);
  const Vec3f back = EgocentricToWorld(agent, 0.7f, WorldToEgocentric(agent, 0.7f, p));
  EXPECT_LT((back - p).norm(), 1e-5f);
  // Forward in the egocentric frame is the agent's forward vector.
  const Vec3f f = EgocentricToWorld(agent, 0.7f, Vec2f(0.0f, 1.0f)) - agent;
  EXPECT_LT((f - ForwardFromYaw(0.7f)).norm(), 1e-6f);
}

TEST(EgocentricGrid, InflationKernelAndValidation) {
  const PanoramaGeometry g = PanoramaGeometry::Standard12(1.25f);
  EXPECT_EQ(EgocentricGridBuilder(g, 8, 8).inflation_kernel().size(), 9u);  // r = 0.8 cells
  EgocentricGridConfig cfg;
  cfg.agent_radius_m = 0.0f;
  EXPECT_EQ(EgocentricGridBuilder(g, 8, 8, cfg).inflation_kernel().size(), 1u);
  cfg.size_cells = 1;
  EXPECT_THROW(cfg.Validate(), ConfigError);
  cfg = EgocentricGridConfig();
  cfg.agent_height_m = 0.1f;
  EXPECT_THROW(cfg.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
