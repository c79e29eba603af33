#include "safevln/scene/floorplan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "safevln/core/error.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {
namespace {

const std::string kPlans = std::string(SAFEVLN_SHARED_DATA) + "/floorplans/";
constexpr uint8_t kWallPx = 0, kFreePx = 254, kUnknownPx = 205;

// 20 x 20 px at 0.25 m/px (5 x 5 m): 1-px border wall and a wall along row 10 with a gap of
// columns 8..11 (x in [2, 3], 1 m) unless `gap` is false.
ImageU8 TwoRooms(bool gap) {
  ImageU8 img(20, 20, 1, kFreePx);
  for (int i = 0; i < 20; ++i) {
    img.at(i, 0) = img.at(i, 19) = img.at(0, i) = img.at(19, i) = kWallPx;
    if (!gap || i < 8 || i > 11) img.at(i, 10) = kWallPx;
  }
  return img;
}

FloorPlanConfig Config(float res) {
  FloorPlanConfig c;
  c.resolution_m_per_px = res;
  return c;
}

double FloorArea(const Mesh& m) {
  double a = 0;
  int32_t floor = -1;
  for (size_t i = 0; i < m.class_names.size(); ++i) {
    if (m.class_names[i] == "floor") floor = static_cast<int32_t>(i);
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.triangle_labels[t].class_id != floor) continue;
    const auto& tri = m.triangles[t];
    const Vec3f n =
        (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
    EXPECT_GT(n.y(), 0.0f) << "floor triangle " << t << " does not face up";
    a += 0.5 * n.norm();
  }
  return a;
}

// A fuzzer finding: 20 bytes that stb reads as a TGA header of 13364 x 13366 pixels took 30 s
// of decoding zeros; the header is refused at once.
TEST(FloorPlan, ImpossibleImageHeaderIsRefusedAtOnce) {
  const std::string path =
      std::string(SAFEVLN_SOURCE_DIR) + "/tests/scene/regress/floorplan_tga_header_13364x13366.img";
  try {
    LoadOccupancyImage(path);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be stored in 20 bytes"), std::string::npos)
        << e.what();
  }
}

TEST(FloorPlan, RosTrinaryThresholds) {
  // p = (255 - v) / 255: occupied when p > 0.65 (v <= 89), free when p < 0.196 (v >= 206).
  ImageU8 img(6, 1, 1);
  const uint8_t values[6] = {0, 89, 90, 205, 206, 255};
  for (int i = 0; i < 6; ++i) img.at(i, 0) = values[i];
  FloorPlanConfig c;
  const ImageU8 cells = ClassifyOccupancy(img, c);
  const PlanCell expected[6] = {PlanCell::kOccupied, PlanCell::kOccupied, PlanCell::kUnknown,
                                PlanCell::kUnknown,  PlanCell::kFree,     PlanCell::kFree};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(cells.at(i, 0), static_cast<uint8_t>(expected[i])) << i;
  c.negate = true;  // p = v / 255
  const ImageU8 neg = ClassifyOccupancy(img, c);
  EXPECT_EQ(neg.at(0, 0), static_cast<uint8_t>(PlanCell::kFree));
  EXPECT_EQ(neg.at(5, 0), static_cast<uint8_t>(PlanCell::kOccupied));
}

TEST(FloorPlan, PixelFrameAndMergedBoxes) {
  // One occupied pixel at column 3, row 1 of a 10 x 5 void image.
  ImageU8 img(10, 5, 1, kUnknownPx);
  img.at(3, 1) = kWallPx;
  FloorPlanConfig c = Config(0.5f);
  c.origin = Vec3f(1.0f, 0.25f, -2.0f);
  const Mesh m = ExtrudeFloorPlan(img, c);
  ASSERT_EQ(m.NumTriangles(), 12u);
  const Aabb b = m.Bounds();
  EXPECT_FLOAT_EQ(b.min.x(), 1.0f + 3 * 0.5f);
  EXPECT_FLOAT_EQ(b.max.x(), 1.0f + 4 * 0.5f);
  EXPECT_FLOAT_EQ(b.min.z(), -2.0f + 1 * 0.5f);  // image row grows along +z
  EXPECT_FLOAT_EQ(b.max.z(), -2.0f + 2 * 0.5f);
  EXPECT_FLOAT_EQ(b.min.y(), 0.25f);
  EXPECT_FLOAT_EQ(b.max.y(), 0.25f + c.wall_height_m);
  EXPECT_EQ(m.class_names[m.triangle_labels[0].class_id], "wall");

  // A fully occupied image is one box; an open room with a border wall is 4 wall boxes and one
  // floor quad whatever its size.
  FloorPlanStats s;
  EXPECT_EQ(ExtrudeFloorPlan(ImageU8(50, 40, 1, kWallPx), c, &s).NumTriangles(), 12u);
  ImageU8 room(300, 200, 1, kFreePx);
  for (int x = 0; x < 300; ++x) room.at(x, 0) = room.at(x, 199) = kWallPx;
  for (int y = 0; y < 200; ++y) room.at(0, y) = room.at(299, y) = kWallPx;
  const Mesh r = ExtrudeFloorPlan(room, c, &s);
  EXPECT_EQ(s.wall_boxes, 4u);
  EXPECT_EQ(s.floor_rects, 1u);
  EXPECT_EQ(r.NumTriangles(), 4u * 12 + 2);
  EXPECT_EQ(s.free_px, 298u * 198);
  r.Validate("room");
}

TEST(FloorPlan, TwoRoomsThroughAOneMetreGap) {
  const Mesh m = ExtrudeFloorPlan(TwoRooms(true), Config(0.25f));
  m.Validate("two rooms");
  EXPECT_NEAR(FloorArea(m), (18 * 18 - 14) * 0.0625, 1e-4);
  const NavMesh nav = NavMesh::Build(m);
  EXPECT_EQ(nav.NumIslands(), 1);
  // Walkable = free pixels eroded by the agent radius r = 0.1 m: top room x in [0.35, 4.65],
  // z in [0.35, 2.4]; gap x in [2.1, 2.9], z in [2.4, 2.85]; bottom room z >= 2.85. From
  // (1, 1) to (1, 4) the shortest path bends around the gap's left corners (2.1, 2.4) and
  // (2.1, 2.85).
  const Vec3f a(1.0f, 0.0f, 1.0f), b(1.0f, 0.0f, 4.0f);
  const double expected = std::hypot(1.1, 1.4) + 0.45 + std::hypot(1.1, 1.15);
  // One voxel (0.05 m) of rasterisation slack at each wall face the path touches.
  EXPECT_NEAR(nav.GeodesicDistance(a, b), expected, 0.06);
  EXPECT_EQ(nav.IslandOf(a), nav.IslandOf(b));
  const double free_area = (18 * 18 - 14) * 0.0625;
  EXPECT_LT(nav.NavigableArea(), free_area);
  const double eroded = 4.3 * 2.05 + 4.3 * 1.8 + 0.8 * 0.45;
  EXPECT_NEAR(nav.NavigableArea(), eroded, 0.05 * eroded);
}

TEST(FloorPlan, TwoRoomsWithoutGapAreTwoIslands) {
  const NavMesh nav = NavMesh::Build(ExtrudeFloorPlan(TwoRooms(false), Config(0.25f)));
  EXPECT_EQ(nav.NumIslands(), 2);
  EXPECT_TRUE(std::isinf(nav.GeodesicDistance({1, 0, 1}, {1, 0, 4})));
  EXPECT_NE(nav.IslandOf({1, 0, 1}), nav.IslandOf({1, 0, 4}));
}

TEST(FloorPlan, CeilingKeepsTheWalkableFloor) {
  FloorPlanConfig c = Config(0.25f);
  c.ceiling = true;
  const Mesh m = ExtrudeFloorPlan(TwoRooms(true), c);
  const Mesh open = ExtrudeFloorPlan(TwoRooms(true), Config(0.25f));
  EXPECT_EQ(m.NumTriangles(), open.NumTriangles() + (open.NumTriangles() - 12 * 6));
  const NavMesh nav = NavMesh::Build(m);
  EXPECT_EQ(nav.NumIslands(), 1);
  EXPECT_NEAR(nav.NavigableArea(), NavMesh::Build(open).NavigableArea(), 1e-3);
}

// Bounding box (in pixels) of the pixels that are not void.
struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
PixelBox NonVoidBox(const ImageU8& cells) {
  PixelBox b;
  for (int y = 0; y < cells.height; ++y) {
    for (int x = 0; x < cells.width; ++x) {
      if (cells.at(x, y) == static_cast<uint8_t>(PlanCell::kUnknown)) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x + 1), b.y1 = std::max(b.y1, y + 1);
    }
  }
  return b;
}

TEST(FloorPlan, WillowGarageOfficeAtTenCentimetres) {
  const ImageU8 img = LoadOccupancyImage(kPlans + "willow-full.pgm");  // binary PGM (P5)
  ASSERT_EQ(img.width, 584);
  ASSERT_EQ(img.height, 526);
  const FloorPlanConfig c = Config(0.1f);
  const float px = c.resolution_m_per_px;

  // Unknown as wall: the scene covers the whole image.
  FloorPlanConfig walled = c;
  walled.treat_unknown_as = UnknownAs::kWall;
  const Aabb full = ExtrudeFloorPlan(img, walled).Bounds();
  EXPECT_NEAR(full.Size().x(), img.width * px, px);
  EXPECT_NEAR(full.Size().z(), img.height * px, px);

  // Unknown as void (default): bounds are those of the known pixels; floor = free pixels.
  FloorPlanStats s;
  const Mesh m = ExtrudeFloorPlan(img, c, &s);
  m.Validate("willow-full.pgm");
  const PixelBox known = NonVoidBox(ClassifyOccupancy(img, c));
  const Aabb b = m.Bounds();
  EXPECT_NEAR(b.min.x(), known.x0 * px, px);
  EXPECT_NEAR(b.max.x(), known.x1 * px, px);
  EXPECT_NEAR(b.min.z(), known.y0 * px, px);
  EXPECT_NEAR(b.max.z(), known.y1 * px, px);
  const double free_area = s.free_px * px * px;
  EXPECT_NEAR(FloorArea(m), free_area, 1e-3 * free_area);
  // Greedy merging keeps the real plan far below one box per occupied pixel and one quad per
  // free pixel.
  EXPECT_LT(m.NumTriangles(), (s.occupied_px * 12 + s.free_px * 2) / 5);

  // Every free pixel would be navigable with a point agent; the agent radius (0.1 m = one
  // pixel) erodes a band along every wall and void edge, Recast drops regions under 1 m2 and
  // under 1.5 m of head room nothing counts. Open office space dominates, so the navigable
  // area must stay below the free area but above 60 % of it.
  const NavMesh nav = NavMesh::Build(m);
  EXPECT_LT(nav.NavigableArea(), free_area);
  EXPECT_GT(nav.NavigableArea(), 0.6 * free_area);
  EXPECT_GT(nav.IslandArea(0), 0.5 * free_area);  // the office is one connected floor
  RecordProperty("triangles", static_cast<int>(m.NumTriangles()));
  RecordProperty("navigable_m2", static_cast<int>(nav.NavigableArea()));
  std::printf(
      "willow: %zu triangles (%zu wall boxes, %zu floor quads), free %.1f m2, "
      "navigable %.1f m2, %d islands, largest %.1f m2\n",
      m.NumTriangles(), s.wall_boxes, s.floor_rects, free_area, nav.NavigableArea(),
      nav.NumIslands(), nav.IslandArea(0));
}

// The Stage bitmaps carry no resolution (Stage scales them to the world's `size`); 0.05 m/px
// gives rooms and corridors of plausible size (simple_rooms: 20 x 15 m).
TEST(FloorPlan, StageBitmapsAtFiveCentimetres) {
  for (const char* name : {"hospital_section.png", "simple_rooms.png"}) {
    const ImageU8 img = LoadOccupancyImage(kPlans + name);
    FloorPlanStats s;
    const Mesh m = ExtrudeFloorPlan(img, Config(0.05f), &s);
    m.Validate(name);
    // Pure black and white: the only void is the white outside, which covers most of the
    // border of hospital_section.png (drawn on white) and none of simple_rooms.png's (walled).
    EXPECT_EQ(s.void_px, s.outside_px) << name;
    EXPECT_EQ(s.outside_px > 0, s.border_free_fraction >= kAutoOutsideBorderFreeFraction);
    if (s.outside_px == 0) {
      EXPECT_NEAR(m.Bounds().Size().x(), img.width * 0.05f, 0.05f) << name;
      EXPECT_NEAR(m.Bounds().Size().z(), img.height * 0.05f, 0.05f) << name;
    }
    const NavMesh nav = NavMesh::Build(m);
    const double free_area = s.free_px * 0.05 * 0.05;
    EXPECT_LT(nav.NavigableArea(), free_area) << name;
    EXPECT_GT(nav.NavigableArea(), 0.6 * free_area) << name;
    std::printf(
        "%s: %zu triangles, free %.1f m2, navigable %.1f m2, %d islands, outside %zu px "
        "(border %.1f %% free)\n",
        name, m.NumTriangles(), free_area, nav.NavigableArea(), nav.NumIslands(), s.outside_px,
        100 * s.border_free_fraction);
  }
}

TEST(FloorPlan, SimpleRoomsIsOneConnectedFloor) {
  // Six rooms opening onto a corridor (doorways 7-8 px wide = 0.35-0.4 m at 0.05 m/px plus the
  // corridor): all connected for a 0.1 m agent.
  const NavMesh nav = NavMesh::Build(
      ExtrudeFloorPlan(LoadOccupancyImage(kPlans + "simple_rooms.png"), Config(0.05f)));
  EXPECT_EQ(nav.NumIslands(), 1);
}

// A building drawn black on white: the white around it is outside, not floor (and so no
// episode starts there); --outside free keeps today's floor everywhere.
TEST(FloorPlan, FreeSpaceConnectedToTheBorderIsOutside) {
  ImageU8 img(30, 30, 1, kFreePx);
  for (int i = 10; i < 20; ++i) {
    img.at(i, 10) = img.at(i, 19) = img.at(10, i) = img.at(19, i) = kWallPx;
  }
  FloorPlanStats s;
  const Mesh inside = ExtrudeFloorPlan(img, Config(0.25f), &s);
  EXPECT_EQ(s.free_px, 64u);  // the 8 x 8 px room
  EXPECT_EQ(s.occupied_px, 36u);
  EXPECT_EQ(s.outside_px, 900u - 100u);
  EXPECT_EQ(s.void_px, s.outside_px);
  EXPECT_NEAR(FloorArea(inside), 64 * 0.0625, 1e-4);
  EXPECT_NEAR(s.border_free_fraction, 1.0, 1e-12);
  FloorPlanConfig keep = Config(0.25f);
  keep.outside = OutsideAs::kFree;
  const Mesh all = ExtrudeFloorPlan(img, keep, &s);
  EXPECT_EQ(s.free_px, 864u);
  EXPECT_EQ(s.outside_px, 0u);
  EXPECT_NEAR(FloorArea(all), 864 * 0.0625, 1e-4);
  // Unknown treated as free is outside as well when it touches the border.
  ImageU8 grey = img;
  for (uint8_t& v : grey.data) v = v == kFreePx ? kUnknownPx : v;
  grey.at(15, 15) = kFreePx;
  FloorPlanConfig unknown_free = Config(0.25f);
  unknown_free.treat_unknown_as = UnknownAs::kFree;
  ExtrudeFloorPlan(grey, unknown_free, &s);
  EXPECT_EQ(s.free_px, 64u);
  EXPECT_EQ(s.outside_px, 800u);
  // auto leaves a plan alone whose free space only runs off a short stretch of the border
  // (a corridor cut by the map edge): here 4 of 116 border pixels.
  ImageU8 cut(30, 30, 1, kWallPx);
  for (int y = 1; y < 29; ++y) {
    for (int x = 1; x < 29; ++x) cut.at(x, y) = kFreePx;
  }
  for (int x = 13; x < 17; ++x) cut.at(x, 0) = kFreePx;
  ExtrudeFloorPlan(cut, Config(0.25f), &s);
  EXPECT_EQ(s.outside_px, 0u);
  EXPECT_EQ(s.free_px, 28u * 28u + 4u);
  FloorPlanConfig always = Config(0.25f);
  always.outside = OutsideAs::kVoid;
  ExtrudeFloorPlan(cut, always, &s);
  EXPECT_EQ(s.free_px, 0u);
  EXPECT_THROW(ParseOutsideAs("sea"), ConfigError);
}

TEST(FloorPlan, AsciiAndSixteenBitPgm) {
  const std::string path = ::testing::TempDir() + "/plan_p2.pgm";
  std::ofstream(path) << "P2\n# comment\n3 2\n65535\n0 65535 32768\n65535 0 0\n";
  const ImageU8 img = LoadOccupancyImage(path);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.at(0, 0), 0);
  EXPECT_EQ(img.at(1, 0), 255);
  EXPECT_EQ(img.at(2, 0), 128);
  EXPECT_EQ(img.at(0, 1), 255);
}

TEST(FloorPlan, BadInputs) {
  EXPECT_THROW(LoadOccupancyImage(kPlans + "no_such_plan.pgm"), InputError);
  const std::string corrupt = ::testing::TempDir() + "/corrupt_plan.pgm";
  std::ofstream(corrupt) << "P5\n584 526\n255\nshort";
  EXPECT_THROW(LoadOccupancyImage(corrupt), InputError);
  std::ofstream(corrupt) << "P5\n# no size\n\n";
  EXPECT_THROW(LoadOccupancyImage(corrupt), InputError);
  const std::string png = ::testing::TempDir() + "/corrupt_plan.png";
  std::ofstream(png) << "\x89PNG\r\n\x1a\nbroken";
  EXPECT_THROW(LoadOccupancyImage(png), InputError);
  for (float res : {0.0f, -0.1f, NAN}) {
    EXPECT_THROW(ExtrudeFloorPlan(TwoRooms(true), Config(res)), ConfigError) << res;
  }
  FloorPlanConfig c;
  c.wall_height_m = 0;
  EXPECT_THROW(c.Validate(), ConfigError);
  EXPECT_THROW(ParseUnknownAs("lava"), ConfigError);
  EXPECT_EQ(ParseUnknownAs("free"), UnknownAs::kFree);
}

}  // namespace
}  // namespace safevln
