// One decision step of the waypoint pipeline on one thread: 12 depth views through the encoder
// and predictor, the 2-D LiDAR occupancy mask from depth views at 1.0 m, fusion and NMS.
// Rendering is not included (the simulator's job; see bench_render).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include "safevln/core/file_io.h"
#include "safevln/core/rng.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/render/panorama.h"
#include "safevln/safety/heatmap.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {
namespace {

struct Fixture {
  WaypointPredictor model = FileExists(DefaultWaypointModelPath())
                                ? WaypointPredictor::Load(DefaultWaypointModelPath())
                                : WaypointPredictor::Create(WaypointModelConfig{});
  Panorama pano, lidar_pano;
  Vec3f floor;
  Fixture() {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    SetTorchThreads(1);
    GeneratedHousesConfig g;
    g.count = 1;
    const auto houses = GenerateWaypointHouses(g);
    const RayScene scene(houses[0].mesh);
    floor = houses[0].floor[0];
    PanoramaConfig rig;
    rig.depth_resolution = model.input_resolution();
    pano = RenderPanorama(scene, floor, 0.3f, rig);
    rig.camera_height_m = 1.0f;
    rig.depth_resolution = 128;
    lidar_pano = RenderPanorama(scene, floor, 0.3f, rig);
  }
};

Fixture& Get() {
  static Fixture f;
  return f;
}

void BM_WaypointPredict(benchmark::State& state) {
  Fixture& f = Get();
  for (auto _ : state) benchmark::DoNotOptimize(f.model.Predict(f.pano.depth));
}
BENCHMARK(BM_WaypointPredict)->Unit(benchmark::kMillisecond);

void BM_WaypointPipeline(benchmark::State& state) {
  Fixture& f = Get();
  const DepthLidar lidar(PanoramaGeometry::Standard12(1.0f), 128, 128);
  for (auto _ : state) {
    const Heatmap h = f.model.Predict(f.pano.depth);
    const PolarGrid m = OccupancyMask(lidar.Scan2D(f.lidar_pano.depth));
    const auto c = ExtractCandidates(FuseHeatmap(h, m, 1e-4f), f.floor, 0.3f);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_WaypointPipeline)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
