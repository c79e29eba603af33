#include "safevln/scene/house_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "safevln/core/error.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {
namespace {

Mesh House(uint64_t seed, HouseConfig cfg = HouseConfig()) {
  Rng rng(seed);
  return GenerateHouse(cfg, rng);
}

TEST(HouseGenerator, SameSeedSameBytesDifferentSeedDifferentHouse) {
  const Mesh a = House(3), b = House(3), c = House(4);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3f)));
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_TRUE(a.vertices.size() != c.vertices.size() ||
              std::memcmp(a.vertices.data(), c.vertices.data(), a.vertices.size() * sizeof(Vec3f)));
}

TEST(HouseGenerator, RoomCountsLabelsAndConsistency) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Mesh m = House(seed);
    m.CheckConsistent();
    EXPECT_NO_THROW(m.Validate("house"));
    EXPECT_GE(m.rooms.size(), 4u);
    EXPECT_LE(m.rooms.size(), 12u);
    for (const TriangleLabel& l : m.triangle_labels) {
      ASSERT_GE(l.instance_id, 0);
      ASSERT_GE(l.class_id, 0);
      ASSERT_LT(l.class_id, static_cast<int>(m.class_names.size()));
    }
  }
}

TEST(HouseGenerator, CatalogueCoversAtLeast25ClassesAcrossHouses) {
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    const Mesh m = House(seed);
    for (const TriangleLabel& l : m.triangle_labels) seen.insert(m.class_names[l.class_id]);
  }
  size_t furniture = 0;
  for (const auto& c : FurnitureCatalogue()) furniture += seen.count(c.name);
  EXPECT_GE(furniture, 25u);
  EXPECT_GE(FurnitureCatalogue().size(), 25u);
}

// Rich landmarks (the catalogue beyond its first 32 classes, the furniture of the templated
// benchmark): every rich house has some, no furniture-only house (the default) has any.
TEST(HouseGenerator, RichLandmarksOnlyWithTheirOption) {
  const auto& catalogue = FurnitureCatalogue();
  ASSERT_GT(catalogue.size(), 32u);
  std::set<std::string> rich_classes;
  for (size_t i = 32; i < catalogue.size(); ++i) rich_classes.insert(catalogue[i].name);
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    HouseConfig c;
    Rng a(seed);
    for (const std::string& n : GenerateHouse(c, a).class_names) {
      EXPECT_FALSE(rich_classes.count(n)) << n;
    }
    c.landmarks = HouseConfig::Landmarks::kRich;
    Rng b(seed);
    const Mesh m = GenerateHouse(c, b);
    int rich = 0;
    for (const TriangleLabel& l : m.triangle_labels) {
      const std::string& n = m.class_names[static_cast<size_t>(l.class_id)];
      rich += rich_classes.count(n) > 0;
      if (rich_classes.count(n)) seen.insert(n);
    }
    EXPECT_GT(rich, 0) << "seed " << seed;
  }
  EXPECT_GE(seen.size(), 10u);
}

// Height range of all triangles of one class.
std::pair<float, float> ClassHeightRange(const Mesh& m, const std::string& name) {
  float lo = INFINITY, hi = -INFINITY;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const int32_t c = m.triangle_labels[t].class_id;
    if (c < 0 || m.class_names[c] != name) continue;
    for (uint32_t v : m.triangles[t]) {
      lo = std::min(lo, m.vertices[v].y());
      hi = std::max(hi, m.vertices[v].y());
    }
  }
  return {lo, hi};
}

TEST(HouseGenerator, ObstacleShapesOfThePaper) {
  bool overhang = false, low = false;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Mesh m = House(seed);
    const auto cab = ClassHeightRange(m, "wall cabinet");
    if (std::isfinite(cab.first)) {
      // Overhang: missed by a LiDAR at 1.0 m, hit by a 1.5 m tall agent.
      EXPECT_GT(cab.first, 1.0f);
      EXPECT_LT(cab.first, 1.5f);
      overhang = true;
    }
    const auto table = ClassHeightRange(m, "coffee table");
    if (std::isfinite(table.first)) {
      EXPECT_NEAR(table.second, 0.45f, 1e-4f);
      low = true;
    }
  }
  EXPECT_TRUE(overhang);
  EXPECT_TRUE(low);
}

TEST(HouseGenerator, DoorsConnectEveryRoomOnTheMainIsland) {
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Mesh m = House(seed);
    const NavMesh nav = NavMesh::Build(m);
    double floor_area = 0;
    for (const Room& r : m.rooms) floor_area += r.bounds.Size().x() * r.bounds.Size().z();
    // Most of the floor is walkable and on one island (furniture and walls take the rest).
    EXPECT_GT(nav.IslandArea(0), 0.4 * floor_area) << "seed " << seed;
    Rng rng(seed);
    for (size_t i = 0; i < m.rooms.size(); ++i) {
      const Aabb& b = m.rooms[i].bounds;
      bool on_main = false;
      for (int k = 0; k < 400 && !on_main; ++k) {
        const Vec3f p(static_cast<float>(rng.Uniform(b.min.x(), b.max.x())), 0.0f,
                      static_cast<float>(rng.Uniform(b.min.z(), b.max.z())));
        on_main = nav.IsNavigable(p) && nav.IslandOf(p) == 0;
      }
      EXPECT_TRUE(on_main) << "seed " << seed << " room " << i << " " << m.rooms[i].type;
    }
  }
}

TEST(HouseGenerator, BadConfigIsRejected) {
  HouseConfig cfg;
  cfg.max_rooms = 2;
  cfg.min_rooms = 3;
  Rng rng(0);
  EXPECT_THROW(GenerateHouse(cfg, rng), ConfigError);
}

}  // namespace
}  // namespace safevln
