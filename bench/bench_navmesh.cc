// Navmesh build, geodesic, try_step and obstacle-rebuild timings on a 20 x 15 m, 10-room box
// house (walls with doorways, furniture boxes), constructed inline.
#include <benchmark/benchmark.h>

#include <vector>

#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/mesh.h"

namespace safevln {
namespace {

constexpr float kW = 20.0f, kD = 15.0f, kT = 0.1f, kH = 2.5f, kDoor = 1.0f;

// Wall of thickness kT centred on x = x, spanning z0..z1, with a doorway centred at door_z.
void WallAlongZ(Mesh* m, float x, float z0, float z1, float door_z) {
  const float a = door_z - kDoor / 2, b = door_z + kDoor / 2;
  m->AddBox(Aabb::Of(x - kT / 2, 0, z0, x + kT / 2, kH, a), 0, {});
  m->AddBox(Aabb::Of(x - kT / 2, 0, b, x + kT / 2, kH, z1), 0, {});
}

void WallAlongX(Mesh* m, float z, float x0, float x1, float door_x) {
  const float a = door_x - kDoor / 2, b = door_x + kDoor / 2;
  m->AddBox(Aabb::Of(x0, 0, z - kT / 2, a, kH, z + kT / 2), 0, {});
  m->AddBox(Aabb::Of(b, 0, z - kT / 2, x1, kH, z + kT / 2), 0, {});
}

// 5 x 2 rooms of 4 x 7.5 m; every room has a table and a bed-sized box.
Mesh House() {
  Mesh m;
  m.AddMaterial("grey", Vec3f(0.7f, 0.7f, 0.7f));
  m.AddBox(Aabb::Of(-kT, -0.2f, -kT, kW + kT, 0, kD + kT), 0, {});
  m.AddBox(Aabb::Of(-kT, 0, -kT, kW + kT, kH, 0), 0, {});
  m.AddBox(Aabb::Of(-kT, 0, kD, kW + kT, kH, kD + kT), 0, {});
  m.AddBox(Aabb::Of(-kT, 0, 0, 0, kH, kD), 0, {});
  m.AddBox(Aabb::Of(kW, 0, 0, kW + kT, kH, kD), 0, {});
  for (int c = 1; c < 5; ++c) {
    const float x = 4.0f * c;
    WallAlongZ(&m, x, 0, kD / 2, 2.0f + 0.5f * c);
    WallAlongZ(&m, x, kD / 2, kD, kD - 2.0f - 0.4f * c);
  }
  for (int c = 0; c < 5; ++c) {
    const float x0 = 4.0f * c, x1 = x0 + 4.0f;
    m.AddBox(Aabb::Of(x0, 0, kD / 2 - kT / 2, x0 + 0.3f, kH, kD / 2 + kT / 2), 0, {});
    WallAlongX(&m, kD / 2, x0 + 0.3f, x1, x0 + 2.0f);
    for (float z0 : {0.0f, kD / 2}) {
      m.AddBox(Aabb::Of(x0 + 0.8f, 0, z0 + 3.0f, x0 + 2.0f, 0.75f, z0 + 3.8f), 0, {});  // table
      m.AddBox(Aabb::Of(x0 + 2.3f, 0, z0 + 5.0f, x0 + 3.8f, 0.5f, z0 + 7.0f), 0, {});   // bed
    }
  }
  return m;
}

const Mesh& HouseMesh() {
  static const Mesh mesh = House();
  return mesh;
}

NavMesh& HouseNav() {
  static NavMesh nav = NavMesh::Build(HouseMesh());
  return nav;
}

void BM_BuildHouse(benchmark::State& state) {
  for (auto _ : state) {
    NavMesh nav = NavMesh::Build(HouseMesh());
    benchmark::DoNotOptimize(nav.NumPolygons());
  }
  const NavMesh& nav = HouseNav();
  state.counters["polys"] = nav.NumPolygons();
  state.counters["islands"] = nav.NumIslands();
  state.counters["area_m2"] = nav.NavigableArea();
  state.counters["largest_m2"] = nav.IslandArea(0);
}
BENCHMARK(BM_BuildHouse)->Unit(benchmark::kMillisecond);

std::vector<Vec3f> RandomPoints(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3f> pts;
  for (int i = 0; i < n; ++i) pts.push_back(HouseNav().RandomNavigablePoint(rng, 0));
  return pts;
}

void BM_GeodesicRandomPairs(benchmark::State& state) {
  const NavMesh& nav = HouseNav();
  const std::vector<Vec3f> pts = RandomPoints(512, 1);
  size_t i = 0;
  double total = 0.0;
  for (auto _ : state) {
    const float d = nav.GeodesicDistance(pts[i % 512], pts[(i + 1) % 512]);
    total += d;
    benchmark::DoNotOptimize(d);
    ++i;
  }
  state.counters["mean_geo_m"] = total / static_cast<double>(i);
}
BENCHMARK(BM_GeodesicRandomPairs)->Unit(benchmark::kMicrosecond);

void RunTryStep(benchmark::State& state, bool sliding) {
  const NavMesh& nav = HouseNav();
  const std::vector<Vec3f> pts = RandomPoints(512, 2);
  Rng rng(3);
  std::vector<Vec3f> ends;
  for (const Vec3f& p : pts) {
    ends.push_back(p + 0.25f * ForwardFromYaw(static_cast<float>(rng.Uniform(0, 2 * kPi))));
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nav.TryStep(pts[i % 512], ends[i % 512], sliding));
    ++i;
  }
}
void BM_TryStep(benchmark::State& state) { RunTryStep(state, true); }
void BM_TryStepNoSliding(benchmark::State& state) { RunTryStep(state, false); }
BENCHMARK(BM_TryStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TryStepNoSliding)->Unit(benchmark::kMicrosecond);

void BM_Snap(benchmark::State& state) {
  const NavMesh& nav = HouseNav();
  const std::vector<Vec3f> pts = RandomPoints(512, 4);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nav.Snap(pts[i++ % 512] + Vec3f(0, 0.3f, 0)));
}
BENCHMARK(BM_Snap)->Unit(benchmark::kMicrosecond);

// One AddObstacle (= one full rebuild with the obstacle carved) per iteration; the removal
// rebuild runs outside the timed region.
void BM_AddObstacleRebuild(benchmark::State& state) {
  NavMesh nav = NavMesh::Build(HouseMesh());
  for (auto _ : state) {
    const int id = nav.AddObstacle(NavObstacle::Cylinder(Vec3f(6.0f, 0, 4.0f), 0.3f, 1.2f));
    state.PauseTiming();
    nav.RemoveObstacle(id);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_AddObstacleRebuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
