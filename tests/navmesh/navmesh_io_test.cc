// .navmesh files: round trips, Habitat version-2 settings blocks and malformed input.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "navmesh_fixtures.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void ExpectSameQueries(const NavMesh& a, const NavMesh& b) {
  ASSERT_EQ(a.NumIslands(), b.NumIslands());
  ASSERT_EQ(a.NumPolygons(), b.NumPolygons());
  EXPECT_DOUBLE_EQ(a.NavigableArea(), b.NavigableArea());
  Rng rng(11);
  for (int i = 0; i < 50; ++i) {
    const Vec3f p = a.RandomNavigablePoint(rng), q = a.RandomNavigablePoint(rng);
    EXPECT_EQ(a.GeodesicDistance(p, q), b.GeodesicDistance(p, q));
    const Vec3f e = p + Vec3f(0.3f, 0, -0.2f);
    EXPECT_EQ(a.TryStep(p, e), b.TryStep(p, e));
  }
}

TEST(NavMeshIoTest, SaveLoadRoundTrip) {
  const NavMesh built = NavMesh::Build(testing_fixtures::CorridorRooms());
  const std::string path = TempPath("corridor.navmesh");
  built.Save(path);
  const std::string bytes = ReadFileBytes(path);
  int header[3];
  std::memcpy(header, bytes.data(), sizeof(header));
  EXPECT_EQ(header[0], 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T');
  EXPECT_EQ(header[1], 1);
  EXPECT_EQ(header[2], 1);
  const NavMesh loaded = NavMesh::Load(path);
  ExpectSameQueries(built, loaded);
  EXPECT_FALSE(loaded.CanEditObstacles());
  NavMesh copy = NavMesh::Load(path);
  EXPECT_EQ(copy.AddObstacle(NavObstacle::Cylinder(Vec3f(0, 0, 0), 0.3f, 1.0f)), -1);
  // Saving the loaded mesh again gives the same bytes.
  const std::string path2 = TempPath("corridor2.navmesh");
  loaded.Save(path2);
  EXPECT_EQ(ReadFileBytes(path2), bytes);
  // Gzipped files are read transparently.
  built.Save(path + ".gz");
  ExpectSameQueries(built, NavMesh::Load(path + ".gz"));
}

// habitat-sim version 2 writes its NavMeshSettings struct raw after the header; both of its
// historic layouts (56 bytes: 13 floats + 4 bools; 80 bytes: + two vec3f bounds) must load.
TEST(NavMeshIoTest, LoadsHabitatVersion2) {
  const NavMesh built = NavMesh::Build(testing_fixtures::PillarRoom());
  const std::string v1 = TempPath("v1.navmesh");
  built.Save(v1);
  const std::string bytes = ReadFileBytes(v1);
  for (size_t block : {size_t{56}, size_t{80}}) {
    std::string settings(block, '\0');
    const float f[13] = {0.05f, 0.2f, 1.5f, 0.18f, 0.2f, 45, 20, 20, 12, 1.3f, 6, 6, 1};
    std::memcpy(&settings[0], f, sizeof(f));
    settings[block == 56 ? 52 : 76] = 1;  // filterLowHangingObstacles on, the others off
    std::string v2 = bytes.substr(0, 40) + settings + bytes.substr(40);
    const int version = 2;
    std::memcpy(&v2[4], &version, sizeof(version));
    const std::string path = TempPath("v2_" + std::to_string(block) + ".navmesh");
    WriteFileAtomic(path, v2);
    const NavMesh loaded = NavMesh::Load(path);
    ExpectSameQueries(built, loaded);
    EXPECT_FLOAT_EQ(loaded.settings().agent_radius, 0.18f);
    EXPECT_TRUE(loaded.settings().filter_low_hanging_obstacles);
    EXPECT_FALSE(loaded.settings().filter_ledge_spans);
  }
}

void ExpectInputError(const std::string& path, const std::string& field) {
  try {
    NavMesh::Load(path);
    FAIL() << "expected InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    if (!field.empty()) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(NavMeshIoTest, MalformedFilesThrowInputError) {
  const NavMesh built = NavMesh::Build(testing_fixtures::PillarRoom());
  const std::string good = TempPath("good.navmesh");
  built.Save(good);
  const std::string bytes = ReadFileBytes(good);

  const std::string magic = TempPath("magic.navmesh");
  WriteFileAtomic(magic, "XSET" + bytes.substr(4));
  ExpectInputError(magic, "magic");

  const std::string version = TempPath("version.navmesh");
  std::string v = bytes;
  const int seven = 7;
  std::memcpy(&v[4], &seven, sizeof(seven));
  WriteFileAtomic(version, v);
  ExpectInputError(version, "version");

  const std::string truncated = TempPath("truncated.navmesh");
  WriteFileAtomic(truncated, bytes.substr(0, bytes.size() / 2));
  ExpectInputError(truncated, "tile 0");

  const std::string tiny = TempPath("tiny.navmesh");
  WriteFileAtomic(tiny, bytes.substr(0, 20));
  ExpectInputError(tiny, "header");

  std::string corrupt = bytes;
  corrupt[40 + 8] ^= 0x55;  // first byte of the Detour tile magic
  const std::string bad_tile = TempPath("badtile.navmesh");
  WriteFileAtomic(bad_tile, corrupt);
  ExpectInputError(bad_tile, "tile 0");

  ExpectInputError(TempPath("does_not_exist.navmesh"), "");
}

// Detour takes tile data on trust; a file whose header, magic and sizes are fine but whose
// tile counts or indices are damaged must be rejected before Detour indexes with them.
TEST(NavMeshIoTest, DamagedTileDataIsInputError) {
  const NavMesh built = NavMesh::Build(LoadMesh(SAFEVLN_SHARED_DATA "/scenes/simple_room.glb"));
  const std::string good = TempPath("simple_room.navmesh");
  built.Save(good);
  const std::string bytes = ReadFileBytes(good);
  // Set header (40 bytes), tile header (8), then dtMeshHeader (100): polyCount at +24,
  // vertCount at +28; then the vertices (12 bytes each) and the polygons, whose vertex
  // indices follow their 4-byte firstLink.
  constexpr size_t kTile = 48;
  int vert_count = 0;
  std::memcpy(&vert_count, bytes.data() + kTile + 28, sizeof(int));
  ASSERT_GT(vert_count, 2);
  const size_t first_poly_verts = kTile + 100 + 12 * static_cast<size_t>(vert_count) + 4;
  auto damaged = [&](size_t offset, const std::string& patch, const std::string& name) {
    std::string b = bytes;
    b.replace(offset, patch.size(), patch);
    const std::string path = TempPath(name);
    WriteFileAtomic(path, b);
    return path;
  };
  auto expect_problem = [](const std::string& path, const std::string& problem) {
    ExpectInputError(path, "tile 0");
    try {
      NavMesh::Load(path);
    } catch (const InputError& e) {
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    }
  };
  // vertCount's low bytes ff ff: the vertex array would run past the tile data.
  expect_problem(damaged(kTile + 28, "\xff\xff", "vertcount.navmesh"), "vertCount 65535");
  expect_problem(damaged(kTile + 24, std::string("\xff\xff\xff\xff", 4), "negative.navmesh"),
                 "polyCount is negative");
  // The first polygon's first vertex index past the vertex array.
  expect_problem(damaged(first_poly_verts, "\xff\xff", "vertindex.navmesh"),
                 "polygon 0: vertex index outside");
  // The first vertex's x at 1e30 m: Detour's distance squares overflow (a null read in
  // closestPointOnPoly).
  const float far_m = 1e30f;
  expect_problem(damaged(kTile + 100, std::string(reinterpret_cast<const char*>(&far_m), 4),
                         "farvertex.navmesh"),
                 "vertex 0 outside the tile bounds");
  // The first detail mesh (after the polygons, 32 bytes each, and the links, 12 bytes each)
  // with no triangles: Detour's closest-point search needs one.
  int poly_count = 0;
  int max_links = 0;
  std::memcpy(&poly_count, bytes.data() + kTile + 24, sizeof(int));
  std::memcpy(&max_links, bytes.data() + kTile + 32, sizeof(int));
  const size_t first_detail = kTile + 100 + 12 * static_cast<size_t>(vert_count) +
                              32 * static_cast<size_t>(poly_count) +
                              12 * static_cast<size_t>(max_links);
  expect_problem(damaged(first_detail + 9, std::string(1, '\0'), "notris.navmesh"),
                 "polygon 0: no detail triangles");
  // Polygon 0's detail triangles with their edge flags cleared: no boundary edge.
  int detail_meshes = 0, detail_verts = 0;
  uint32_t tri_base = 0;
  unsigned char tri_count = 0;
  std::memcpy(&detail_meshes, bytes.data() + kTile + 36, sizeof(int));
  std::memcpy(&detail_verts, bytes.data() + kTile + 40, sizeof(int));
  std::memcpy(&tri_base, bytes.data() + first_detail + 4, sizeof(tri_base));
  std::memcpy(&tri_count, bytes.data() + first_detail + 9, 1);
  ASSERT_GT(tri_count, 0);
  const size_t tris = first_detail + 12 * static_cast<size_t>(detail_meshes) +
                      12 * static_cast<size_t>(detail_verts);
  std::string no_boundary = bytes;
  for (uint32_t i = 0; i < tri_count; ++i) no_boundary[tris + 4 * (tri_base + i) + 3] = 0;
  const std::string no_boundary_path = TempPath("noboundary.navmesh");
  WriteFileAtomic(no_boundary_path, no_boundary);
  expect_problem(no_boundary_path, "polygon 0: no detail triangle edge on the polygon's boundary");
  // maxTiles (set header + 32) that Detour would allocate 2^30 tile slots for.
  ExpectInputError(damaged(32, std::string("\x00\x00\x00\x40", 4), "maxtiles.navmesh"), "params");
  // The undamaged file still loads.
  EXPECT_EQ(NavMesh::Load(good).NumPolygons(), built.NumPolygons());
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// Loading the regression file `name` (tests/navmesh/regress/) is one InputError whose problem
// contains `problem`.
void ExpectRegressionRefused(const std::string& name, const std::string& problem) {
  const std::string path = std::string(SAFEVLN_SOURCE_DIR) + "/tests/navmesh/regress/" + name;
  ASSERT_TRUE(FileExists(path));
  try {
    NavMesh::Load(path);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

// A fuzzer-found tile (161 polygons, no detail vertices) with a few vertex floats mutated to
// 1e29..1e37: it passed the structural checks and loaded, then snapping a point segfaulted in
// Detour. Vertices outside the tile bounds are refused at load.
TEST(NavMeshIoTest, VertexFarOutsideTileBoundsIsRefused) {
  ExpectRegressionRefused("navmesh_snap_segv.navmesh", "outside the tile bounds");
}

// The same tile mutated elsewhere: polygon 109's detail triangles have no boundary edge flag,
// and Detour's closest-point search found no edge and read through a null pointer.
TEST(NavMeshIoTest, PolygonWithoutBoundaryEdgeIsRefused) {
  ExpectRegressionRefused("navmesh_no_boundary_edge.navmesh",
                          "polygon 109: no detail triangle edge");
}

// A fuzzer-found file whose settings block stores verts_per_poly as -3.5e25: casting it to int
// was undefined behaviour; it must be one InputError/ConfigError, never a crash.
TEST(NavMeshIoTest, SettingsFloatBeyondIntIsRefused) {
  const std::string path =
      std::string(SAFEVLN_SOURCE_DIR) + "/tests/navmesh/regress/verts_per_poly_1e25.navmesh";
  ASSERT_TRUE(FileExists(path));
  try {
    NavMesh::Load(path);
    FAIL() << "loaded";
  } catch (const InputError&) {
  } catch (const ConfigError&) {
  }
}

}  // namespace
}  // namespace safevln
