#include "safevln/scene/recon_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "safevln/core/error.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/house_generator.h"

namespace safevln {
namespace {

void AddQuadFloor(Mesh& m, float x0, float z0, float x1, float z1) {
  const uint32_t b = static_cast<uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{x0, 0, z0}, {x0, 0, z1}, {x1, 0, z1}, {x1, 0, z0}});
  const TriangleLabel label{100, m.ClassId("floor"), 0};
  for (const auto& t : {std::array<uint32_t, 3>{b, b + 1, b + 2}, {b, b + 2, b + 3}}) {
    m.triangles.push_back(t);
    m.triangle_material.push_back(0);
    m.triangle_labels.push_back(label);
  }
}

// 8 x 6 m room: floor quad at y = 0, four 0.1 m walls 2.5 m tall, instances 100..104.
Mesh Room() {
  Mesh m;
  m.AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  AddQuadFloor(m, 0, 0, 8, 6);
  const int32_t wall = m.ClassId("wall");
  m.AddBox(Aabb::Of(-0.1f, 0, -0.1f, 8.1f, 2.5f, 0), 0, {101, wall, 0});
  m.AddBox(Aabb::Of(-0.1f, 0, 6, 8.1f, 2.5f, 6.1f), 0, {102, wall, 0});
  m.AddBox(Aabb::Of(-0.1f, 0, 0, 0, 2.5f, 6), 0, {103, wall, 0});
  m.AddBox(Aabb::Of(8, 0, 0, 8.1f, 2.5f, 6), 0, {104, wall, 0});
  return m;
}

Mesh House(uint64_t seed) {
  Rng rng(seed);
  return GenerateHouse(HouseConfig(), rng);
}

bool SameMesh(const Mesh& a, const Mesh& b) {
  if (a.vertices.size() != b.vertices.size() || a.triangles != b.triangles) return false;
  if (std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3f))) {
    return false;
  }
  if (a.triangle_material != b.triangle_material || a.class_names != b.class_names) return false;
  for (size_t t = 0; t < a.triangles.size(); ++t) {
    const TriangleLabel &x = a.triangle_labels[t], &y = b.triangle_labels[t];
    if (x.instance_id != y.instance_id || x.class_id != y.class_id || x.room_id != y.room_id) {
      return false;
    }
  }
  return a.materials.size() == b.materials.size();
}

// Area of the triangles whose class is (or, with `invert`, is not) `cls`.
double ClassArea(const Mesh& m, const std::string& cls, bool invert = false) {
  double a = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const bool is = m.class_names[m.triangle_labels[t].class_id] == cls;
    if (is == invert) continue;
    const auto& tri = m.triangles[t];
    a += 0.5 * (m.vertices[tri[1]] - m.vertices[tri[0]])
                   .cross(m.vertices[tri[2]] - m.vertices[tri[0]])
                   .norm();
  }
  return a;
}

std::set<std::string> ClassesPresent(const Mesh& m) {
  std::set<std::string> s;
  for (const TriangleLabel& l : m.triangle_labels) s.insert(m.class_names[l.class_id]);
  return s;
}

TEST(ReconNoise, LevelNoneIsTheIdentity) {
  const Mesh house = House(5);
  Rng rng(9), fresh(9);
  ReconNoiseStats s;
  const Mesh out =
      ApplyReconstructionNoise(house, ReconNoiseConfig::ForLevel(ReconNoiseLevel::kNone), rng, &s);
  EXPECT_TRUE(SameMesh(house, out));
  EXPECT_EQ(rng.NextU64(), fresh.NextU64());  // the stream is untouched
  EXPECT_EQ(s.triangles_out, house.NumTriangles());
}

TEST(ReconNoise, JitterHasTheConfiguredSigmaAndKeepsSharedCornersTogether) {
  const Mesh house = House(2);
  ReconNoiseConfig c;
  c.jitter_sigma_m = 0.015f;
  Rng rng(1);
  const Mesh out = ApplyReconstructionNoise(house, c, rng);
  ASSERT_EQ(out.vertices.size(), house.vertices.size());  // nothing removed, order kept
  ASSERT_EQ(out.triangles, house.triangles);
  // One sample per distinct input position (coincident vertices share their offset).
  std::map<std::tuple<float, float, float>, Vec3f> offset;
  for (size_t i = 0; i < house.vertices.size(); ++i) {
    const Vec3f& p = house.vertices[i];
    const Vec3f d = out.vertices[i] - p;
    auto [it, added] = offset.emplace(std::make_tuple(p.x(), p.y(), p.z()), d);
    if (!added) {
      ASSERT_EQ(it->second, d) << "coincident vertex " << i << " moved differently";
    }
  }
  const double n = static_cast<double>(offset.size());
  ASSERT_GT(n, 1000);
  for (int k = 0; k < 3; ++k) {
    double sum = 0, sq = 0;
    for (const auto& [p, d] : offset) sum += d[k], sq += double(d[k]) * d[k];
    const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4 * c.jitter_sigma_m / std::sqrt(n)) << "axis " << k;
    // The sample sd of n normals has a relative spread of 1/sqrt(2n) (< 2 % here).
    EXPECT_NEAR(sd, c.jitter_sigma_m, 0.06 * c.jitter_sigma_m) << "axis " << k;
  }
}

TEST(ReconNoise, TessellationKeepsTheSurfaceAndBoundsEdges) {
  Mesh m;
  m.AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  const Aabb slab = Aabb::Of(0, 0, 0, 3.0f, 0.07f, 1.3f);
  m.AddBox(slab, 0, {7, m.ClassId("slab"), -1});
  ReconNoiseConfig c;
  c.max_edge_m = 0.1f;
  Rng rng(2);
  const Mesh out = ApplyReconstructionNoise(m, c, rng);
  out.Validate("tessellated");
  EXPECT_NEAR(out.SurfaceArea(), m.SurfaceArea(), 1e-4 * m.SurfaceArea());
  for (const auto& t : out.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec3f& a = out.vertices[t[k]];
      ASSERT_LE((a - out.vertices[t[(k + 1) % 3]]).norm(), std::sqrt(2.0f) * c.max_edge_m);
      // Every vertex stays on one of the box faces.
      const bool on_face =
          std::abs(a.x() - slab.min.x()) < 1e-5f || std::abs(a.x() - slab.max.x()) < 1e-5f ||
          std::abs(a.y() - slab.min.y()) < 1e-5f || std::abs(a.y() - slab.max.y()) < 1e-5f ||
          std::abs(a.z() - slab.min.z()) < 1e-5f || std::abs(a.z() - slab.max.z()) < 1e-5f;
      ASSERT_TRUE(on_face) << a.transpose();
    }
  }
  // Outward winding kept: the signed volume (divergence theorem) is the box volume.
  double volume = 0;
  for (const auto& t : out.triangles) {
    volume += out.vertices[t[0]].cast<double>().dot(
                  out.vertices[t[1]].cast<double>().cross(out.vertices[t[2]].cast<double>())) /
              6;
  }
  EXPECT_NEAR(volume, 3.0 * 0.07 * 1.3, 1e-4);
  // Rows and pieces overshoot by less than one each: the 3 x 1.3 m faces need about
  // 2 x 3 / 0.1 x 1.3 / 0.1 triangles per face (here 4 faces incl. the thin sides, +slack).
  EXPECT_LT(out.NumTriangles(), 4 * m.SurfaceArea() / (c.max_edge_m * c.max_edge_m));
  for (const TriangleLabel& l : out.triangle_labels) EXPECT_EQ(l.instance_id, 7);
  // A rod grows linearly with its length (a uniform n x n split of its 3 m x 2 cm slivers would
  // give 4 * 2 * 31^2 = 7688 triangles): about 2 x 30 per long face triangle.
  Mesh rod;
  rod.AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  rod.AddBox(Aabb::Of(0, 0, 0, 3.0f, 0.02f, 0.02f), 0, {8, rod.ClassId("rod"), -1});
  Rng rng2(2);
  EXPECT_LE(ApplyReconstructionNoise(rod, c, rng2).NumTriangles(), 8u * 2 * 31 + 4);
}

TEST(ReconNoise, HolesRemoveTheConfiguredFractionInPatches) {
  const Mesh room = Room();
  ReconNoiseConfig c;
  c.max_edge_m = 0.1f;
  c.hole_fraction = 0.08f;
  Rng rng(3);
  ReconNoiseStats s;
  const Mesh out = ApplyReconstructionNoise(room, c, rng, &s);
  out.Validate("noisy room");
  const double walls_in = ClassArea(room, "floor", true), walls_out = ClassArea(out, "floor", true);
  const double removed = 1.0 - walls_out / walls_in;
  // The last patch overshoots by at most one patch (2 x pi 0.4^2 m2 on both wall faces).
  EXPECT_GE(removed, c.hole_fraction);
  EXPECT_LE(removed, c.hole_fraction + 2 * kPi * 0.16 / walls_in);
  EXPECT_NEAR(ClassArea(out, "floor"), 48.0, 1e-3);  // floors untouched without floor holes
  // Patches, not scattered triangles: tens of triangles per patch at 0.1 m edges.
  const size_t lost = s.triangles_tessellated - out.NumTriangles();
  EXPECT_GT(lost, 20 * s.hole_patches);
}

TEST(ReconNoise, SmallFloorHoles) {
  ReconNoiseConfig c;
  c.max_edge_m = 0.05f;
  c.floor_hole_fraction = 0.01f;
  Rng rng(4);
  const Mesh out = ApplyReconstructionNoise(Room(), c, rng);
  const double floor_lost = 1.0 - ClassArea(out, "floor") / 48.0;
  EXPECT_GE(floor_lost, 0.01);
  EXPECT_LE(floor_lost, 0.01 + 2 * kPi * 0.08 * 0.08 / 48.0);
  EXPECT_NEAR(ClassArea(out, "floor", true), ClassArea(Room(), "floor", true), 1e-2);
}

TEST(ReconNoise, ThinPartsDisappearBigPartsStay) {
  Mesh m = Room();
  m.AddBox(Aabb::Of(2, 0, 2, 3, 0.8f, 3), 0, {200, m.ClassId("cabinet"), 0});
  m.AddCylinder(Vec3f(5, 0, 3), 0.015f, 1.6f, 8, 0, {201, m.ClassId("lamp pole"), 0});
  m.AddBox(Aabb::Of(1, 0.5f, 4, 2.2f, 0.53f, 4.03f), 0, {202, m.ClassId("rail"), 0});
  m.AddBox(Aabb::Of(4, 0.4f, 4, 5, 0.42f, 5), 0, {203, m.ClassId("shelf board"), 0});  // thin plate
  ReconNoiseConfig c;
  c.thin_drop_probability = 1.0f;
  Rng rng(5);
  ReconNoiseStats s;
  const Mesh out = ApplyReconstructionNoise(m, c, rng, &s);
  const std::set<std::string> present = ClassesPresent(out);
  EXPECT_FALSE(present.count("lamp pole"));
  EXPECT_FALSE(present.count("rail"));
  for (const char* kept : {"floor", "wall", "cabinet", "shelf board"}) {
    EXPECT_TRUE(present.count(kept)) << kept;
  }
  EXPECT_EQ(s.thin_parts_removed, 2u);
  EXPECT_EQ(out.NumTriangles(), m.NumTriangles() - 8 * 4 - 12);
  c.thin_drop_probability = 0.5f;  // on average half of many poles
  Mesh poles = Room();
  const int32_t pole = poles.ClassId("pole");
  for (int i = 0; i < 200; ++i) {
    poles.AddCylinder(Vec3f(0.5f + 0.035f * i, 0, 1), 0.01f, 1.0f, 6, 0, {300 + i, pole, 0});
  }
  ApplyReconstructionNoise(poles, c, rng, &s);
  EXPECT_NEAR(static_cast<double>(s.thin_parts_removed), 100.0, 25.0);  // 3.5 sigma
}

TEST(ReconNoise, FragmentsFloatAboveTheFloorAndAreLabelled) {
  const Mesh room = Room();
  ReconNoiseConfig c;
  c.fragments_per_100m2 = 40.0f;  // about 19 in 48 m2
  Rng rng(6);
  ReconNoiseStats s;
  const Mesh out = ApplyReconstructionNoise(room, c, rng, &s);
  out.Validate("fragments");
  EXPECT_GE(s.fragments, 15u);
  EXPECT_LE(s.fragments, 20u);
  std::map<int32_t, Aabb> fragments;
  for (size_t t = 0; t < out.triangles.size(); ++t) {
    const TriangleLabel& l = out.triangle_labels[t];
    if (out.class_names[l.class_id] != "fragment") continue;
    EXPECT_GT(l.instance_id, 104);  // new ids, none reused
    for (uint32_t i : out.triangles[t]) fragments[l.instance_id].Extend(out.vertices[i]);
  }
  EXPECT_EQ(fragments.size(), s.fragments);
  for (const auto& [id, b] : fragments) {
    EXPECT_GE(b.min.y(), c.fragment_height_min_m - 1e-4f) << id;
    EXPECT_LE(b.max.y(), c.fragment_height_max_m + c.fragment_size_max_m + 1e-4f) << id;
    // Inside the room, clear of the walls.
    EXPECT_GT(b.min.x(), 0.0f);
    EXPECT_LT(b.max.x(), 8.0f);
    EXPECT_GT(b.min.z(), 0.0f);
    EXPECT_LT(b.max.z(), 6.0f);
  }
  EXPECT_EQ(out.NumTriangles() - room.NumTriangles(), s.triangles_out - s.triangles_in);
}

TEST(ReconNoise, SameSeedSameMeshDifferentSeedDifferentMesh) {
  const Mesh house = House(7);
  const ReconNoiseConfig c = ReconNoiseConfig::ForLevel(ReconNoiseLevel::kHigh);
  Rng a(11), b(11), d(12);
  const Mesh ma = ApplyReconstructionNoise(house, c, a);
  EXPECT_TRUE(SameMesh(ma, ApplyReconstructionNoise(house, c, b)));
  EXPECT_FALSE(SameMesh(ma, ApplyReconstructionNoise(house, c, d)));
}

TEST(ReconNoise, PresetsKeepLabelsAndStayNavigable) {
  const Mesh house = House(3);
  std::set<std::tuple<int32_t, std::string, int32_t>> labels;
  for (const TriangleLabel& l : house.triangle_labels) {
    labels.emplace(l.instance_id, house.class_names[l.class_id], l.room_id);
  }
  const NavMesh clean = NavMesh::Build(house);
  for (ReconNoiseLevel level :
       {ReconNoiseLevel::kLow, ReconNoiseLevel::kMedium, ReconNoiseLevel::kHigh}) {
    Rng rng(21);
    ReconNoiseStats s;
    const Mesh out = ApplyReconstructionNoise(house, ReconNoiseConfig::ForLevel(level), rng, &s);
    const char* name = ReconNoiseLevelName(level);
    EXPECT_NO_THROW(out.Validate(name));
    for (const TriangleLabel& l : out.triangle_labels) {
      const std::string& cls = out.class_names[l.class_id];
      if (cls == "fragment") continue;
      ASSERT_TRUE(labels.count({l.instance_id, cls, l.room_id})) << name << " " << cls;
    }
    const NavMesh nav = NavMesh::Build(out);
    // Floor holes and fragments only nibble at the walkable area.
    EXPECT_GT(nav.NavigableArea(), 0.75 * clean.NavigableArea()) << name;
    EXPECT_LT(nav.NavigableArea(), 1.1 * clean.NavigableArea()) << name;
    std::printf(
        "%s: %zu -> %zu triangles (%zu tessellated), %zu thin parts, %zu fragments, "
        "navigable %.1f m2 (clean %.1f), %d islands (clean %d)\n",
        name, s.triangles_in, s.triangles_out, s.triangles_tessellated, s.thin_parts_removed,
        s.fragments, nav.NavigableArea(), clean.NavigableArea(), nav.NumIslands(),
        clean.NumIslands());
  }
}

TEST(ReconNoise, ConfigValidation) {
  EXPECT_EQ(ParseReconNoiseLevel("medium"), ReconNoiseLevel::kMedium);
  EXPECT_THROW(ParseReconNoiseLevel("extreme"), ConfigError);
  for (ReconNoiseLevel l : {ReconNoiseLevel::kNone, ReconNoiseLevel::kLow, ReconNoiseLevel::kMedium,
                            ReconNoiseLevel::kHigh}) {
    EXPECT_NO_THROW(ReconNoiseConfig::ForLevel(l).Validate());
    EXPECT_EQ(ParseReconNoiseLevel(ReconNoiseLevelName(l)), l);
  }
  EXPECT_TRUE(ReconNoiseConfig().IsIdentity());
  EXPECT_FALSE(ReconNoiseConfig::ForLevel(ReconNoiseLevel::kLow).IsIdentity());
  ReconNoiseConfig c;
  c.hole_fraction = 1.5f;
  EXPECT_THROW(c.Validate(), ConfigError);
  c = ReconNoiseConfig();
  c.jitter_sigma_m = NAN;
  EXPECT_THROW(c.Validate(), ConfigError);
  c = ReconNoiseConfig();
  c.hole_radius_min_m = 0.5f;
  c.hole_radius_max_m = 0.2f;
  EXPECT_THROW(c.Validate(), ConfigError);
  c = ReconNoiseConfig();
  c.max_edge_m = -1;
  EXPECT_THROW(c.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
