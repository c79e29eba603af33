// Loader tests on the real scenes in ../shared/data/scenes (expected numbers are derived from
// the node transforms and accessor min/max in each file's glTF JSON), the real IFC house from
// Debian's assimp-testmodels, and small files written by the tests.
#include "safevln/scene/loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/scene/scene_stats.h"

namespace safevln {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(SAFEVLN_SHARED_DATA) + "/scenes/";
const char* const kIfcHouse = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("safevln_scene_test_" + std::to_string(getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::string p = File(name);
    fs::create_directories(fs::path(p).parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

// Bounds of the triangles whose class is `cls`.
Aabb ClassBounds(const Mesh& m, const std::string& cls) {
  Aabb b;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const int32_t c = m.triangle_labels[t].class_id;
    if (c < 0 || m.class_names[c] != cls) continue;
    for (uint32_t i : m.triangles[t]) b.Extend(m.vertices[i]);
  }
  return b;
}

Vec3f Normal(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
}

std::string ExpectInputError(const std::string& path, const LoadOptions& options = {}) {
  try {
    LoadMesh(path, options);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

// simple_room.glb stores z-up data (its stage config says up [0,0,1]). The floor node "Cube"
// is the unit cube rotated -90 deg about x, scaled (5.263, 0.103, 5.423), translated
// (0.016, 0.025, 0.042): in the file it spans z = 0.042 +- 0.103; the 2 m cube "Cube.001"
// spans file z 1.154 +- 1. In the Habitat frame file z becomes y.
TEST(LoadGlb, SimpleRoomFloorIsHorizontalInYUp) {
  const std::string path = kScenes + "simple_room.glb";
  EXPECT_EQ(ResolveUpAxis(path, {}).up, UpAxis::kZUp);
  const Mesh m = LoadMesh(path);
  EXPECT_EQ(m.NumTriangles(), 7u * 12u);                       // 7 mesh nodes, each a 36-index box
  ASSERT_EQ(m.class_names, std::vector<std::string>{"Cube"});  // "Cube.00N" are Cubes
  EXPECT_EQ(ComputeStats(m).num_objects, 7u);
  const Aabb b = m.Bounds();
  EXPECT_NEAR(b.min.y(), 0.042 - 0.103, 2e-3);
  EXPECT_NEAR(b.max.y(), 1.154 + 1.0, 2e-3);
  EXPECT_NEAR(b.Size().x(), 2 * 5.263, 2e-3);
  EXPECT_NEAR(b.Size().z(), 2 * 5.423, 2e-3);
  // The floor top (10.5 m x 10.8 m) faces +y.
  EXPECT_GT(ComputeStats(m).up_facing_area_m2, 2 * 5.263 * 2 * 5.423);
  // Forcing y-up leaves the file coordinates alone: the floor is then a vertical wall.
  LoadOptions y_up;
  y_up.up = UpAxis::kYUp;
  EXPECT_NEAR(LoadMesh(path, y_up).Bounds().Size().y(), 2 * 5.423, 2e-3);
}

// chair.glb: one node scaled by 0.01; POSITION min/max are (-33.47, -65.72, -21.05) and
// (18.66, 24.32, 22.24); 3024 indices. A chair is taller (y) than it is wide.
TEST(LoadGlb, ChairBoundsFollowNodeScale) {
  const Mesh m = LoadMesh(kScenes + "chair.glb");
  EXPECT_EQ(m.NumTriangles(), 3024u / 3);
  const Aabb b = m.Bounds();
  EXPECT_NEAR(b.min.x(), -0.3347193, 1e-5);
  EXPECT_NEAR(b.min.y(), -0.6572497, 1e-5);
  EXPECT_NEAR(b.max.y(), 0.2432333, 1e-5);
  EXPECT_NEAR(b.max.z(), 0.2223679, 1e-5);
  EXPECT_GT(b.Size().y(), b.Size().x());
  // Its only material has just a JPEG base-colour texture: the albedo is the decoded mean,
  // not the grey fallback, and the same texture gives the same colour again.
  ASSERT_EQ(m.materials.size(), 1u);
  const Vec3f albedo = m.materials[0].albedo;
  EXPECT_NE(albedo, Vec3f(0.5f, 0.5f, 0.5f));
  EXPECT_GT(albedo.minCoeff(), 0.0f);
  EXPECT_LT(albedo.maxCoeff(), 1.0f);
  LoadOptions no_textures;
  no_textures.texture_colors = false;
  EXPECT_EQ(LoadMesh(kScenes + "chair.glb", no_textures).materials[0].albedo,
            Vec3f(0.5f, 0.5f, 0.5f));
}

// cornell-box.glb: a closed room of about 2 m a side (walls at x ~ +-1.05, floor and ceiling
// at y ~ -0.96 / +0.9 with their thickness), colours from baseColorFactor.
TEST(LoadGlb, CornellBoxIsATwoMetreRoomWithColouredWalls) {
  const Mesh m = LoadMesh(kScenes + "cornell-box.glb");
  EXPECT_EQ(m.NumTriangles(), 6u * 12u + 2904u / 3u);  // six boxes + Suzanne
  const Vec3f size = m.Bounds().Size();
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(size[k], 1.9f);
    EXPECT_LT(size[k], 2.4f);
  }
  EXPECT_EQ(ComputeStats(m).num_classes, 7u);
  ASSERT_EQ(m.materials.size(), 5u);
  // Every GreenWall triangle uses GreenMaterial, baseColorFactor (0, 1, 0).
  const Aabb green = ClassBounds(m, "GreenWall");
  ASSERT_FALSE(green.Empty());
  EXPECT_GT(green.min.x(), 0.9f);  // the +x wall
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.class_names[m.triangle_labels[t].class_id] != "GreenWall") continue;
    EXPECT_EQ(m.materials[m.triangle_material[t]].albedo, Vec3f(0, 1, 0));
  }
  // The floor node's children (walls, ceiling) are placed relative to it: the ceiling ends
  // up above the floor, i.e. the parent transform was applied.
  EXPECT_GT(ClassBounds(m, "Ceiling").min.y(), ClassBounds(m, "Floor").max.y() + 1.5f);
}

// A .gltf with an embedded data-URI buffer: one up-facing triangle used by a node with a
// column-major matrix (translation y = 2) and by a mirrored node (scale x = -1). Both copies
// must still face +y: the mirror flips the winding and the loader flips it back.
TEST(LoadGltf, NodeMatrixAndMirroringKeepFrontFaces) {
  TempDir dir;
  const std::string path = dir.Write("tri.gltf", R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0, 1]}],
    "nodes": [
      {"name": "lifted", "mesh": 0,
       "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,2,0,1]},
      {"name": "mirrored", "mesh": 0, "scale": [-1, 1, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36,
  "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAAAAAIC/"}]
  })");
  const Mesh m = LoadMesh(path);
  ASSERT_EQ(m.NumTriangles(), 2u);
  EXPECT_EQ(ClassBounds(m, "lifted").min, Vec3f(0, 2, -1));
  EXPECT_EQ(ClassBounds(m, "mirrored").min, Vec3f(-1, 0, -1));
  for (size_t t = 0; t < 2; ++t) EXPECT_GT(Normal(m, t).y(), 0.99f) << t;
  EXPECT_EQ(m.materials.size(), 1u);  // no source material: one default
}

int CountInFile(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// AC14-FZK-Haus: two storeys at elevations 0 and 2.7 (IFCBUILDINGSTOREY records), a pitched
// roof. Element counts are taken from the IFC text itself.
TEST(LoadIfc, FzkHouseIsUprightWithTwoStoreys) {
  if (!fs::exists(kIfcHouse)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const Mesh m = LoadMesh(kIfcHouse);
  const Aabb house = ClassBounds(m, "IfcWallStandardCase");
  EXPECT_NEAR(house.min.y(), 0.0, 1e-3);  // walls stand on the ground floor
  const float height = ClassBounds(m, "IfcSlab").max.y() - house.min.y();
  EXPECT_GT(height, 6.0f);
  EXPECT_LT(height, 9.0f);
  // Horizontal extent of the walls is larger than a storey: x and z are the ground plane.
  EXPECT_GT(house.Size().x(), 8.0f);
  EXPECT_GT(house.Size().z(), 8.0f);
  // Upward slab faces lie at the two storey elevations.
  std::set<int> levels_cm;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.class_names[m.triangle_labels[t].class_id] != "IfcSlab") continue;
    const Vec3f n = Normal(m, t);
    if (n.norm() > 0 && n.normalized().y() > 0.99f) {
      levels_cm.insert(static_cast<int>(std::lround(m.vertices[m.triangles[t][0]].y() * 100)));
    }
  }
  EXPECT_TRUE(levels_cm.count(0));
  EXPECT_TRUE(levels_cm.count(270));
  // One instance per building element.
  const std::string text = ReadFileBytes(kIfcHouse);
  std::map<std::string, std::set<int32_t>> instances;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& l = m.triangle_labels[t];
    instances[m.class_names[l.class_id]].insert(l.instance_id);
    EXPECT_EQ(l.room_id, -1);
  }
  EXPECT_EQ(static_cast<int>(instances["IfcDoor"].size()), CountInFile(text, "IFCDOOR("));
  EXPECT_EQ(static_cast<int>(instances["IfcWindow"].size()), CountInFile(text, "IFCWINDOW("));
  EXPECT_EQ(static_cast<int>(instances["IfcWallStandardCase"].size()),
            CountInFile(text, "IFCWALLSTANDARDCASE("));
}

// One triangle facing +z in a z-up file must face +y after conversion, with (x, y, z) ->
// (x, z, -y) and the winding (front face) kept.
TEST(UpAxis, ZUpObjMapsToHabitatFrame) {
  TempDir dir;
  const std::string obj = "v 1 2 3\nv 4 2 3\nv 1 5 3\nf 1 2 3\n";
  const std::string path = dir.Write("tri.obj", obj);
  LoadOptions z_up;
  z_up.up = UpAxis::kZUp;
  const Mesh m = LoadMesh(path, z_up);
  ASSERT_EQ(m.NumTriangles(), 1u);
  const auto& t = m.triangles[0];
  EXPECT_EQ(m.vertices[t[0]], Vec3f(1, 3, -2));
  EXPECT_EQ(m.vertices[t[1]], Vec3f(4, 3, -2));
  EXPECT_EQ(m.vertices[t[2]], Vec3f(1, 3, -5));
  EXPECT_GT(Normal(m, 0).normalized().y(), 0.999f);
  // Default for OBJ is y-up: unchanged.
  EXPECT_EQ(LoadMesh(path).vertices[LoadMesh(path).triangles[0][2]], Vec3f(1, 5, 3));
  // Matterport paths are z-up by default.
  const std::string mp3d = dir.Write("mp3d/scan/scan.obj", obj);
  EXPECT_EQ(ResolveUpAxis(mp3d, {}).up, UpAxis::kZUp);
  EXPECT_EQ(LoadMesh(mp3d).Bounds().max, Vec3f(4, 3, -2));
}

TEST(UpAxis, StageConfigWithOddFrontIsRejected) {
  TempDir dir;
  const std::string path = dir.Write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string config =
      dir.Write("a.stage_config.json", R"({"up": [0, 0, 1], "front": [1, 0, 0]})");
  try {
    LoadMesh(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), config);
    EXPECT_EQ(e.field(), "up");
  }
  LoadOptions no_config;
  no_config.use_stage_config = false;
  EXPECT_EQ(ResolveUpAxis(path, no_config).up, UpAxis::kYUp);
}

// Two labelled boxes with their own materials; OBJ and PLY must give back the same triangles
// (positions bit-exact, order kept), labels and material colours.
Mesh TwoBoxes() {
  Mesh m;
  const uint32_t red = m.AddMaterial("red", Vec3f(0.9f, 0.1f, 0.1f));
  const uint32_t wood = m.AddMaterial("wood", Vec3f(0.55f, 0.35f, 0.2f));
  Aabb a, b;
  a.Extend(Vec3f(0, 0, 0));
  a.Extend(Vec3f(1, 2, 0.5f));
  b.Extend(Vec3f(3.25f, 0, -1));
  b.Extend(Vec3f(4.125f, 0.75f, -0.1f));
  m.AddBox(a, red, {0, m.ClassId("wardrobe"), -1});
  m.AddBox(b, wood, {1, m.ClassId("table"), -1});
  return m;
}

void ExpectSameScene(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.NumTriangles(), b.NumTriangles());
  EXPECT_EQ(b.vertices.size(), 16u);  // two boxes, 8 shared corners each
  for (size_t t = 0; t < a.NumTriangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.vertices[a.triangles[t][k]], b.vertices[b.triangles[t][k]]) << "tri " << t;
    }
    const auto& la = a.triangle_labels[t];
    const auto& lb = b.triangle_labels[t];
    EXPECT_EQ(la.instance_id, lb.instance_id);
    EXPECT_EQ(a.class_names[la.class_id], b.class_names[lb.class_id]);
    EXPECT_EQ(a.materials[a.triangle_material[t]].albedo,
              b.materials[b.triangle_material[t]].albedo);
    EXPECT_EQ(a.materials[a.triangle_material[t]].name, b.materials[b.triangle_material[t]].name);
  }
  EXPECT_NEAR(a.SurfaceArea(), b.SurfaceArea(), 1e-9);
}

TEST(RoundTrip, ObjKeepsGeometryLabelsAndMaterials) {
  TempDir dir;
  const Mesh boxes = TwoBoxes();
  SaveObj(boxes, dir.File("boxes.obj"));
  EXPECT_TRUE(fs::exists(dir.File("boxes.mtl")));
  ExpectSameScene(boxes, LoadMesh(dir.File("boxes.obj")));
}

TEST(RoundTrip, PlyKeepsGeometryLabelsAndMaterials) {
  TempDir dir;
  const Mesh boxes = TwoBoxes();
  SavePly(boxes, dir.File("boxes.ply"));
  ExpectSameScene(boxes, LoadMesh(dir.File("boxes.ply")));
}

TEST(LoadPly, AsciiQuadIsTriangulated) {
  TempDir dir;
  const std::string path =
      dir.Write("quad.ply",
                "ply\nformat ascii 1.0\ncomment a unit quad in the floor plane\nelement vertex 4\n"
                "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                "property list uchar int vertex_indices\nend_header\n"
                "0 0 0\n0 0 -1\n1 0 -1\n1 0 0\n4 0 3 2 1\n");
  const Mesh m = LoadMesh(path);
  EXPECT_EQ(m.NumTriangles(), 2u);
  EXPECT_NEAR(m.SurfaceArea(), 1.0, 1e-6);
  EXPECT_NEAR(ComputeStats(m).up_facing_area_m2, 1.0, 1e-6);  // CCW seen from +y
}

TEST(BadInput, TruncatedGlbNamesFileAndSizes) {
  TempDir dir;
  const std::string full = ReadFileBytes(kScenes + "simple_room.glb");
  const std::string path = dir.Write("half.glb", full.substr(0, full.size() / 2));
  const std::string what = ExpectInputError(path);
  EXPECT_NE(what.find("truncated"), std::string::npos) << what;
  EXPECT_NE(what.find(std::to_string(full.size())), std::string::npos) << what;
  EXPECT_NE(what.find(std::to_string(full.size() / 2)), std::string::npos) << what;
}

// Every prefix and many single-byte corruptions of a real GLB either load or throw InputError
// (never crash, never another exception type).
TEST(BadInput, CorruptedGlbNeverCrashes) {
  TempDir dir;
  const std::string full = ReadFileBytes(kScenes + "cornell-box.glb");
  const std::string path = dir.File("c.glb");
  for (size_t cut = 0; cut < full.size(); cut += 61) {
    WriteFileAtomic(path, full.substr(0, cut));
    ExpectInputError(path);
  }
  int loaded = 0;
  for (size_t at = 0; at < full.size(); at += 37) {
    std::string bad = full;
    bad[at] = static_cast<char>(bad[at] ^ 0x5A);
    WriteFileAtomic(path, bad);
    try {
      loaded += LoadMesh(path).NumTriangles() > 0;
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(loaded, 0);  // flipped bytes inside vertex data still load
}

TEST(BadInput, GarbageObjIsRejected) {
  TempDir dir;
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<char>((i * 7919 + 13) % 256));
  ExpectInputError(dir.Write("garbage.obj", garbage));
  ExpectInputError(dir.Write("garbage.ply", garbage));
  ExpectInputError(dir.Write("garbage.glb", garbage));
  ExpectInputError(dir.Write("garbage.ifc", garbage));
  ExpectInputError(dir.Write("text.obj", "this is not an obj file\n"));
}

// A fuzzer finding: an mtllib name longer than the file system allows made the existence check
// throw std::filesystem::filesystem_error. Such a library cannot exist: the mesh loads without
// its colours, like any missing .mtl.
TEST(BadInput, MtllibNameTooLongLoadsWithoutColours) {
  TempDir dir;
  const std::string obj = "mtllib " + std::string(300, 'a') + ".mtl\nusemtl red\n" +
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const Mesh m = LoadMesh(dir.Write("long_mtllib.obj", obj));
  EXPECT_EQ(m.NumTriangles(), 1u);
  const std::string found =
      std::string(SAFEVLN_SOURCE_DIR) + "/tests/scene/regress/obj_mtllib_name_too_long.obj";
  ASSERT_TRUE(FileExists(found));
  try {
    LoadMesh(found);
  } catch (const InputError&) {  // either outcome is fine; any other exception is not
  }
}

TEST(BadInput, NanVertexIsRejected) {
  TempDir dir;
  std::string what =
      ExpectInputError(dir.Write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"));
  EXPECT_NE(what.find("line 3"), std::string::npos) << what;
  EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
  what = ExpectInputError(dir.Write(
      "nan.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"));
  EXPECT_NE(what.find("vertex 2"), std::string::npos) << what;
}

TEST(BadInput, BadIndicesAndTruncatedPlyAreRejected) {
  TempDir dir;
  std::string what = ExpectInputError(dir.Write("idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"));
  EXPECT_NE(what.find("out of range"), std::string::npos) << what;
  // A binary PLY cut in the middle of its face list.
  SavePly(TwoBoxes(), dir.File("full.ply"));
  const std::string full = ReadFileBytes(dir.File("full.ply"));
  what = ExpectInputError(dir.Write("cut.ply", full.substr(0, full.size() - 30)));
  EXPECT_NE(what.find("truncated"), std::string::npos) << what;
}

// An ASCII value must fit its declared type: -2 is no uchar, 1e20 no instance id.
TEST(BadInput, AsciiPlyValueOutsideItsTypeIsRejected) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 1\n"
      "property list uchar int vertex_indices\nproperty float instance_id\nend_header\n";
  std::string what =
      ExpectInputError(dir.Write("red.ply", head + "0 0 0 -2\n1 0 0 0\n0 0 1 0\n3 0 1 2 0\n"));
  EXPECT_NE(what.find("line 12:"), std::string::npos) << what;  // 11 header lines
  EXPECT_NE(what.find("-2 does not fit"), std::string::npos) << what;
  what = ExpectInputError(dir.Write("half.ply", head + "0 0 0 1.5\n1 0 0 0\n0 0 1 0\n3 0 1 2 0\n"));
  EXPECT_NE(what.find("1.5 does not fit"), std::string::npos) << what;
  what =
      ExpectInputError(dir.Write("inst.ply", head + "0 0 0 9\n1 0 0 0\n0 0 1 0\n3 0 1 2 1e20\n"));
  EXPECT_NE(what.find("instance_id out of range"), std::string::npos) << what;
  EXPECT_EQ(LoadMesh(dir.Write("ok.ply", head + "0 0 0 255\n1 0 0 0\n0 0 1 0\n3 0 1 2 4\n"))
                .NumTriangles(),
            1u);
}

TEST(BadInput, MissingFileAndUnknownExtension) {
  TempDir dir;
  std::string what = ExpectInputError(dir.File("nope.glb"));
  EXPECT_NE(what.find("no such file"), std::string::npos) << what;
  what = ExpectInputError(dir.File(""));
  EXPECT_NE(what.find("is a directory"), std::string::npos) << what;
  what = ExpectInputError(dir.Write("scene.xyz", "v 0 0 0\n"));
  EXPECT_NE(what.find(".xyz"), std::string::npos) << what;
}

TEST(SceneStats, BoxAnalyticValues) {
  Mesh m;
  Aabb box;
  box.Extend(Vec3f(0, 0, 0));
  box.Extend(Vec3f(2, 3, 4));
  m.AddBox(box, m.AddMaterial("m", Vec3f(1, 1, 1)), {0, m.ClassId("box"), -1});
  const SceneStats s = ComputeStats(m);
  EXPECT_EQ(s.num_triangles, 12u);
  EXPECT_EQ(s.num_vertices, 8u);
  EXPECT_NEAR(s.surface_area_m2, 2 * (2 * 3 + 3 * 4 + 2 * 4), 1e-9);
  EXPECT_NEAR(s.up_facing_area_m2, 2 * 4, 1e-9);  // only the top faces +y
  EXPECT_EQ(s.num_objects, 1u);
  EXPECT_EQ(s.num_classes, 1u);
  EXPECT_EQ(s.bounds.max, Vec3f(2, 3, 4));
}

}  // namespace
}  // namespace safevln
