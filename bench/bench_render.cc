// Render module speed: depth/RGB panoramas, a LiDAR-like sweep and single rays in a ~10-room
// house built inline. Thread count is the benchmark argument. Reports rays/s as items/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <utility>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/core/rng.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/render/render.h"
#include "safevln/scene/mesh.h"

namespace safevln {
namespace {

constexpr float kWallHeight = 2.5f, kWallThick = 0.1f, kDoorWidth = 0.9f, kDoorHeight = 2.1f;

// A wall along x (axis 0) or z (axis 2) from `from` to `to` at coordinate `at`, with a doorway
// centred in it (a lintel above the door).
void AddWall(Mesh* m, int axis, float at, float from, float to, uint32_t mat, int32_t cls) {
  const TriangleLabel label{-1, cls, -1};
  auto box = [&](float a0, float a1, float y0, float y1) {
    Aabb b;
    if (axis == 0) {
      b.min = Vec3f(a0, y0, at - kWallThick / 2);
      b.max = Vec3f(a1, y1, at + kWallThick / 2);
    } else {
      b.min = Vec3f(at - kWallThick / 2, y0, a0);
      b.max = Vec3f(at + kWallThick / 2, y1, a1);
    }
    m->AddBox(b, mat, label);
  };
  const float mid = 0.5f * (from + to);
  box(from, mid - kDoorWidth / 2, 0, kWallHeight);
  box(mid + kDoorWidth / 2, to, 0, kWallHeight);
  box(mid - kDoorWidth / 2, mid + kDoorWidth / 2, kDoorHeight, kWallHeight);
}

// 20 x 15 m, 5 x 2 rooms (4 x 7.5 m each), doorways in every interior wall, floor, ceiling and
// 30 furniture boxes.
Mesh House() {
  Mesh m;
  const uint32_t wall = m.AddMaterial("wall", Vec3f(0.8f, 0.78f, 0.7f));
  const uint32_t floor = m.AddMaterial("floor", Vec3f(0.5f, 0.35f, 0.2f));
  const uint32_t furn = m.AddMaterial("furniture", Vec3f(0.3f, 0.4f, 0.7f));
  const int32_t wall_cls = m.ClassId("wall"), floor_cls = m.ClassId("floor");
  const int32_t furn_cls = m.ClassId("furniture");
  m.AddBox({Vec3f(0, -0.1f, 0), Vec3f(20, 0, 15)}, floor, {-1, floor_cls, -1});
  m.AddBox({Vec3f(0, kWallHeight, 0), Vec3f(20, kWallHeight + 0.1f, 15)}, wall, {-1, wall_cls, -1});
  for (float z : {0.0f, 7.5f, 15.0f}) {
    for (int i = 0; i < 5; ++i) AddWall(&m, 0, z, 4.0f * i, 4.0f * (i + 1), wall, wall_cls);
  }
  for (int i = 0; i <= 5; ++i) {
    for (float z0 : {0.0f, 7.5f}) AddWall(&m, 2, 4.0f * i, z0, z0 + 7.5f, wall, wall_cls);
  }
  Rng rng(7);
  for (int k = 0; k < 30; ++k) {
    const int room = k % 10;
    const float x0 = 4.0f * (room % 5) + 0.5f, z0 = 7.5f * (room / 5) + 0.5f;
    const float x = x0 + static_cast<float>(rng.Uniform()) * 2.5f;
    const float z = z0 + static_cast<float>(rng.Uniform()) * 5.5f;
    const float h = 0.4f + static_cast<float>(rng.Uniform()) * 1.4f;
    m.AddBox({Vec3f(x, 0, z), Vec3f(x + 0.8f, h, z + 0.6f)}, furn, {k, furn_cls, room});
  }
  return m;
}

const RayScene& HouseScene() {
  static const RayScene* scene = new RayScene(House());
  return *scene;
}

const Vec3f kAgent(6.0f, 0.0f, 3.5f);

void BM_DepthPanorama256(benchmark::State& state) {
  PanoramaConfig cfg;
  cfg.render.num_threads = static_cast<int>(state.range(0));
  Panorama p;  // reused across steps, as in the simulator
  for (auto _ : state) {
    RenderPanorama(HouseScene(), kAgent, 0.3f, cfg, &p);
    benchmark::DoNotOptimize(p.depth.data());
  }
  state.SetItemsProcessed(state.iterations() * 12 * 256 * 256);
}
BENCHMARK(BM_DepthPanorama256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The simple-room case that toolchain.md measured (one closed 5 x 3 x 6 m room, no furniture).
void BM_DepthPanorama256SimpleRoom(benchmark::State& state) {
  Mesh room;
  room.AddMaterial("wall", Vec3f(0.8f, 0.8f, 0.8f));
  room.AddBox({Vec3f(0, 0, 0), Vec3f(5, 3, 6)}, 0, {});
  for (auto& t : room.triangles) std::swap(t[1], t[2]);  // face inward
  const RayScene scene(room);
  PanoramaConfig cfg;
  cfg.render.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Panorama p = RenderPanorama(scene, Vec3f(2, 0, 3), 0.3f, cfg);
    benchmark::DoNotOptimize(p.depth.data());
  }
  state.SetItemsProcessed(state.iterations() * 12 * 256 * 256);
}
BENCHMARK(BM_DepthPanorama256SimpleRoom)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RgbPanorama224(benchmark::State& state) {
  PanoramaConfig cfg;
  cfg.modalities = kModalityRgb;
  cfg.render.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Panorama p = RenderPanorama(HouseScene(), kAgent, 0.3f, cfg);
    benchmark::DoNotOptimize(p.rgb.data());
  }
  state.SetItemsProcessed(state.iterations() * 12 * 224 * 224);
}
BENCHMARK(BM_RgbPanorama224)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AllModalitiesPanorama(benchmark::State& state) {
  PanoramaConfig cfg;
  cfg.modalities = kModalityAll;
  cfg.render.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Panorama p = RenderPanorama(HouseScene(), kAgent, 0.3f, cfg);
    benchmark::DoNotOptimize(p.depth.data());
  }
  state.SetItemsProcessed(state.iterations() * 12 * (256 * 256 + 224 * 224));
}
BENCHMARK(BM_AllModalitiesPanorama)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

std::vector<Vec3f> SweepDirections(int beams) {
  std::vector<Vec3f> dirs;
  for (int i = 0; i < beams; ++i) {
    const float a = static_cast<float>(2 * kPi * i / beams);
    dirs.emplace_back(-std::sin(a), 0.0f, -std::cos(a));
  }
  return dirs;
}

void BM_LidarSweep1440(benchmark::State& state) {
  const std::vector<Vec3f> dirs = SweepDirections(1440);
  const std::vector<Vec3f> origin = {kAgent + Vec3f(0, 1.0f, 0)};
  std::vector<float> dist;
  for (auto _ : state) {
    HouseScene().CastMany(origin, dirs, 30.0f, &dist);
    benchmark::DoNotOptimize(dist.data());
  }
  state.SetItemsProcessed(state.iterations() * 1440);
}
BENCHMARK(BM_LidarSweep1440)->Unit(benchmark::kMicrosecond);

void BM_SingleRay(benchmark::State& state) {
  const std::vector<Vec3f> dirs = SweepDirections(1440);
  const Vec3f origin = kAgent + Vec3f(0, 1.0f, 0);
  size_t i = 0;
  for (auto _ : state) {
    auto hit = HouseScene().Cast(origin, dirs[i], 30.0f);
    benchmark::DoNotOptimize(hit);
    i = (i + 1) % dirs.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SingleRay);

void BM_AddRemoveObstacle(benchmark::State& state) {
  static RayScene* scene = new RayScene(House());
  Mesh person;
  person.AddMaterial("person", Vec3f(0.8f, 0.6f, 0.5f));
  person.AddCylinder(kAgent + Vec3f(1, 0, 0), 0.25f, 1.7f, 24, 0, {});
  for (auto _ : state) {
    const int id = scene->AddObstacle(person);
    scene->RemoveObstacle(id);
  }
}
BENCHMARK(BM_AddRemoveObstacle)->Unit(benchmark::kMicrosecond)->UseRealTime();

// A Matterport-sized static scene: the house plus ~200k triangles of clutter boxes.
Mesh LargeScene() {
  Mesh m = House();
  Rng rng(11);
  for (int k = 0; k < 16000; ++k) {
    const Vec3f lo(static_cast<float>(rng.Uniform(0, 19.8)), static_cast<float>(rng.Uniform(0, 2)),
                   static_cast<float>(rng.Uniform(0, 14.8)));
    m.AddBox({lo, lo + Vec3f(0.05f, 0.05f, 0.05f)}, 0, {});
  }
  return m;
}

void BM_BuildLargeScene(benchmark::State& state) {
  const Mesh m = LargeScene();
  for (auto _ : state) {
    RayScene scene(m);
    benchmark::DoNotOptimize(&scene);
  }
  state.counters["triangles"] = static_cast<double>(m.NumTriangles());
}
BENCHMARK(BM_BuildLargeScene)->Unit(benchmark::kMillisecond)->UseRealTime();

// Attaching an obstacle must not rebuild the static BVH (two-level scene).
void BM_AddRemoveObstacleLargeScene(benchmark::State& state) {
  static RayScene* scene = new RayScene(LargeScene());
  Mesh person;
  person.AddMaterial("person", Vec3f(0.8f, 0.6f, 0.5f));
  person.AddCylinder(kAgent + Vec3f(1, 0, 0), 0.25f, 1.7f, 24, 0, {});
  for (auto _ : state) {
    const int id = scene->AddObstacle(person);
    scene->RemoveObstacle(id);
  }
}
BENCHMARK(BM_AddRemoveObstacleLargeScene)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace safevln
