// Safe-VLN collision-avoidance geometry per decision step: simulated LiDAR from a 12-view
// 256 x 256 depth panorama, occupancy masks, heatmap fusion and NMS; and real CARMEN scans.
#include <benchmark/benchmark.h>

#include <string>

#include "../tests/support/synthetic_depth.h"
#include "safevln/agent/scan_waypoints.h"
#include "safevln/core/rng.h"
#include "safevln/safety/heatmap.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/sensors/carmen_log.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {
namespace {

struct Fixture {
  PanoramaGeometry geometry = PanoramaGeometry::Standard12(1.0f);
  std::vector<ImageF> views;
  Heatmap heatmap;

  Fixture() {
    const testing::BoxScene scene{Aabb::Of(-1.2f, 0.0f, -2.6f, 2.0f, 2.6f, 1.4f),
                                  {Aabb::Of(-0.4f, 0.0f, -2.4f, 0.4f, 0.45f, -1.8f),
                                   Aabb::Of(1.5f, 1.3f, -1.0f, 2.0f, 2.0f, 0.5f)}};
    views = testing::RenderPanorama(scene, Vec3f(0.0f, 1.0f, 0.0f), 0.2f, geometry, 256, 256);
    Rng rng(1);
    double sum = 0.0;
    for (float& v : heatmap.data) sum += v = static_cast<float>(std::exp(4.0 * rng.Uniform()));
    for (float& v : heatmap.data) v = static_cast<float>(v / sum);
  }
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

const DepthLidar& Lidar() {
  static const DepthLidar lidar(F().geometry, 256, 256);
  return lidar;
}

void BM_Lidar2DOneShot(benchmark::State& state) {  // includes the beam table
  for (auto _ : state) benchmark::DoNotOptimize(SimulateLidar2D(F().views, F().geometry));
}
BENCHMARK(BM_Lidar2DOneShot)->Unit(benchmark::kMicrosecond);

void BM_Lidar2D(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Lidar().Scan2D(F().views));
}
BENCHMARK(BM_Lidar2D)->Unit(benchmark::kMicrosecond);

void BM_Lidar3DDense(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(Lidar().Scan3D(F().views));
}
BENCHMARK(BM_Lidar3DDense)->Unit(benchmark::kMicrosecond);

void BM_Lidar3D16Channels(benchmark::State& state) {
  Lidar3DConfig c;
  c.num_channels = 16;
  for (auto _ : state) benchmark::DoNotOptimize(Lidar().Scan3D(F().views, c));
}
BENCHMARK(BM_Lidar3D16Channels)->Unit(benchmark::kMicrosecond);

void BM_OccupancyMask(benchmark::State& state) {
  const LaserScan scan = SimulateLidar2D(F().views, F().geometry);
  for (auto _ : state) benchmark::DoNotOptimize(OccupancyMask(scan));
}
BENCHMARK(BM_OccupancyMask)->Unit(benchmark::kMicrosecond);

// The configuration-space mask (clearance 0.25 m, as in the demo's full-cspace run).
void BM_OccupancyMaskClearance(benchmark::State& state) {
  const LaserScan scan = SimulateLidar2D(F().views, F().geometry);
  MaskConfig config;
  config.clearance_m = 0.25f;
  for (auto _ : state) benchmark::DoNotOptimize(OccupancyMask(scan, config));
}
BENCHMARK(BM_OccupancyMaskClearance)->Unit(benchmark::kMicrosecond);

void BM_FuseHeatmap(benchmark::State& state) {
  const PolarGrid mask = OccupancyMask(SimulateLidar2D(F().views, F().geometry));
  for (auto _ : state) benchmark::DoNotOptimize(FuseHeatmap(F().heatmap, mask));
}
BENCHMARK(BM_FuseHeatmap)->Unit(benchmark::kMicrosecond);

void BM_Nms(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(HeatmapNms(F().heatmap));
}
BENCHMARK(BM_Nms)->Unit(benchmark::kMicrosecond);

// One decision step (beam table built once, as a simulator would): 2-D + 3-D LiDAR, M = norm(M_2D +
// M_3D), H* = norm(H + delta M), NMS and candidate positions.
void BM_SafetyStep(benchmark::State& state) {
  const Vec3f pos(0.0f, 0.0f, 0.0f);
  for (auto _ : state) {
    const PolarGrid m2 = OccupancyMask(Lidar().Scan2D(F().views));
    const PolarGrid m3 = OccupancyMask(Lidar().Scan3D(F().views));
    const Heatmap fused = FuseHeatmap(F().heatmap, FuseMasks(m2, m3));
    benchmark::DoNotOptimize(ExtractCandidates(fused, pos, 0.2f));
  }
}
BENCHMARK(BM_SafetyStep)->Unit(benchmark::kMicrosecond);

const std::vector<CarmenLaser>& IntelScans() {
  static const std::vector<CarmenLaser> scans =
      ReadCarmenLog(std::string(SAFEVLN_SHARED_DATA) + "/lidar/carmen/intel-corrected.log.gz");
  return scans;
}

void BM_CarmenScanToMask(benchmark::State& state) {
  const auto& scans = IntelScans();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(OccupancyMask(scans[i].scan));
    i = (i + 1) % scans.size();
  }
}
BENCHMARK(BM_CarmenScanToMask)->Unit(benchmark::kMicrosecond);

// What a robot runs per scan (`safevln lidar waypoints`): heatmap from the scan, mask, fusion,
// NMS and the clearance of each waypoint. Arg = configuration-space clearance in cm.
void BM_CarmenScanToWaypoints(benchmark::State& state) {
  const auto& scans = IntelScans();
  ScanWaypointConfig config;
  config.mask.clearance_m = static_cast<float>(state.range(0)) / 100.0f;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ProposeScanWaypoints(scans[i].scan, config));
    i = (i + 1) % scans.size();
  }
}
BENCHMARK(BM_CarmenScanToWaypoints)->Arg(0)->Arg(25)->Unit(benchmark::kMicrosecond);

void BM_ReadCarmenLog(benchmark::State& state) {
  const std::string path =
      std::string(SAFEVLN_SHARED_DATA) + "/lidar/carmen/intel-corrected.log.gz";
  for (auto _ : state) benchmark::DoNotOptimize(ReadCarmenLog(path));
}
BENCHMARK(BM_ReadCarmenLog)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace safevln
