// Floor-plan extrusion of the real Willow Garage map and the reconstruction-noise presets on the
// standard house (seed-1 demo house) and on the extruded office.
#include <benchmark/benchmark.h>

#include <string>

#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/floorplan.h"
#include "safevln/scene/house_generator.h"
#include "safevln/scene/recon_noise.h"

namespace safevln {
namespace {

const ImageU8& Willow() {
  static const ImageU8 img =
      LoadOccupancyImage(std::string(SAFEVLN_SHARED_DATA) + "/floorplans/willow-full.pgm");
  return img;
}

FloorPlanConfig WillowConfig() {
  FloorPlanConfig c;
  c.resolution_m_per_px = 0.1f;
  return c;
}

void BM_ExtrudeWillow(benchmark::State& state) {
  size_t triangles = 0;
  for (auto _ : state) triangles = ExtrudeFloorPlan(Willow(), WillowConfig()).NumTriangles();
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_ExtrudeWillow)->Unit(benchmark::kMillisecond);

void BM_NavMeshWillow(benchmark::State& state) {
  const Mesh m = ExtrudeFloorPlan(Willow(), WillowConfig());
  double area = 0;
  for (auto _ : state) area = NavMesh::Build(m).NavigableArea();
  state.counters["navigable_m2"] = area;
}
BENCHMARK(BM_NavMeshWillow)->Unit(benchmark::kMillisecond);

void BM_ReconNoise(benchmark::State& state, bool house) {
  Rng scene_rng(DeriveSeed(1, 0));
  const Mesh m = house ? GenerateHouse(HouseConfig(), scene_rng)
                       : ExtrudeFloorPlan(Willow(), WillowConfig());
  const auto level = static_cast<ReconNoiseLevel>(state.range(0));
  const ReconNoiseConfig c = ReconNoiseConfig::ForLevel(level);
  size_t triangles = 0;
  for (auto _ : state) {
    Rng rng(7);
    triangles = ApplyReconstructionNoise(m, c, rng).NumTriangles();
  }
  state.counters["triangles_in"] = static_cast<double>(m.NumTriangles());
  state.counters["triangles_out"] = static_cast<double>(triangles);
  state.SetLabel(ReconNoiseLevelName(level));
}
BENCHMARK_CAPTURE(BM_ReconNoise, house, true)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReconNoise, willow, false)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
