#include "safevln/grid/occupancy_grid.h"

#include <gtest/gtest.h>

namespace safevln {
namespace {

TEST(OccupancyGrid, PassableHonoursBoundsAndBlockedCells) {
  OccupancyGrid g(4, 3);
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 3);
  EXPECT_EQ(g.CountBlocked(), 0u);
  g.SetBlocked(2, 1);
  EXPECT_FALSE(g.Passable(2, 1));
  EXPECT_TRUE(g.Blocked(2, 1));
  EXPECT_TRUE(g.Passable(1, 1));
  EXPECT_TRUE(g.Passable(3, 2));
  for (const Cell c : {Cell{-1, 0}, Cell{0, -1}, Cell{4, 0}, Cell{0, 3}, Cell{-5, 9}}) {
    EXPECT_FALSE(g.InBounds(c));
    EXPECT_FALSE(g.Passable(c));
    EXPECT_TRUE(g.Blocked(c.x, c.y));
  }
  EXPECT_EQ(g.CountBlocked(), 1u);
  g.SetBlocked(2, 1, false);
  EXPECT_TRUE(g.Passable(2, 1));
}

TEST(OccupancyGrid, MaskRoundTripAndPaddedBorderIsBlocked) {
  const std::vector<uint8_t> mask = {0, 1, 0, 0, 0, 7, 1, 0, 0, 0, 0, 1};
  OccupancyGrid g(4, 3, mask);
  std::vector<uint8_t> expected = mask;
  for (auto& v : expected) v = v != 0;
  EXPECT_EQ(g.ToBlockedMask(), expected);
  EXPECT_EQ(g.CountBlocked(), 4u);
  const uint8_t* p = g.padded_data();
  for (int x = -1; x <= g.width(); ++x) {
    EXPECT_EQ(p[g.Index(x, -1)], 1);
    EXPECT_EQ(p[g.Index(x, g.height())], 1);
  }
  for (int y = -1; y <= g.height(); ++y) {
    EXPECT_EQ(p[g.Index(-1, y)], 1);
    EXPECT_EQ(p[g.Index(g.width(), y)], 1);
  }
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(g.CellOf(g.Index(x, y)), (Cell{x, y}));
      EXPECT_EQ(p[g.Index(x, y)] != 0, mask[y * 4 + x] != 0);
    }
  }
  g.Fill(true);
  EXPECT_EQ(g.CountBlocked(), 12u);
}

TEST(OccupancyGrid, WorldFrameUsesCellSizeAndOrigin) {
  OccupancyGrid g(50, 50, 0.1, Vec2f(-2.5f, -2.5f));
  EXPECT_DOUBLE_EQ(g.cell_size(), 0.1);
  const Vec2f c = g.CellCenter({0, 0});
  EXPECT_NEAR(c.x(), -2.45f, 1e-6);
  EXPECT_NEAR(c.y(), -2.45f, 1e-6);
  const Vec2f m = g.CellCenter({25, 10});
  EXPECT_NEAR(m.x(), 0.05f, 1e-6);
  EXPECT_NEAR(m.y(), -1.45f, 1e-6);
  for (int x = 0; x < 50; x += 7) {
    for (int y = 0; y < 50; y += 5) {
      const auto back = g.WorldToCell(g.CellCenter({x, y}));
      ASSERT_TRUE(back.has_value());
      EXPECT_EQ(*back, (Cell{x, y}));
    }
  }
  EXPECT_FALSE(g.WorldToCell(Vec2f(-2.51f, 0.f)).has_value());
  EXPECT_FALSE(g.WorldToCell(Vec2f(0.f, 2.51f)).has_value());
}

}  // namespace
}  // namespace safevln
