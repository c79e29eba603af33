#include "safevln/sim/sim_bench.h"

#include "safevln/core/error.h"
#include "safevln/core/progress.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/render/panorama.h"

namespace safevln {

SimBenchResult RunSimBench(const Mesh& mesh, int num_threads, int panoramas, int queries,
                           uint64_t seed) {
  // Zero panoramas would index an empty pose list; zero queries would divide by zero.
  if (num_threads < 1) throw ConfigError("sim_bench.threads", "must be >= 1");
  if (panoramas < 1) throw ConfigError("sim_bench.panoramas", "must be >= 1");
  if (queries < 1) throw ConfigError("sim_bench.queries", "must be >= 1");
  SimBenchResult r;
  r.num_threads = num_threads;
  r.triangles = mesh.NumTriangles();
  Stopwatch watch;
  const NavMesh nav = NavMesh::Build(mesh);
  r.navmesh_build_ms = 1e3 * watch.Seconds();
  const RayScene scene(mesh);
  Rng rng(seed);
  PanoramaConfig cfg;
  cfg.render.num_threads = num_threads;
  std::vector<Vec3f> poses;
  for (int i = 0; i < panoramas; ++i) poses.push_back(nav.RandomNavigablePoint(rng, 0));
  RenderPanorama(scene, poses[0], 0.0f, cfg);  // warm-up
  watch.Reset();
  for (int i = 0; i < panoramas; ++i) RenderPanorama(scene, poses[i], 0.3f * i, cfg);
  const double depth_s = watch.Seconds();
  r.ms_per_depth_panorama = 1e3 * depth_s / panoramas;
  r.rays_per_second = static_cast<double>(panoramas) * cfg.num_views * cfg.depth_resolution *
                      cfg.depth_resolution / depth_s;
  cfg.modalities = kModalityRgb;
  watch.Reset();
  for (int i = 0; i < panoramas; ++i) RenderPanorama(scene, poses[i], 0.3f * i, cfg);
  r.ms_per_rgb_panorama = 1e3 * watch.Seconds() / panoramas;

  std::vector<Vec3f> a(queries), b(queries);
  for (int i = 0; i < queries; ++i) {
    a[i] = nav.RandomNavigablePoint(rng, 0);
    b[i] = nav.RandomNavigablePoint(rng, 0);
  }
  volatile float sink = 0;
  watch.Reset();
  for (int i = 0; i < queries; ++i) sink = sink + nav.GeodesicDistance(a[i], b[i]);
  r.us_per_geodesic = 1e6 * watch.Seconds() / queries;
  watch.Reset();
  for (int i = 0; i < queries; ++i) {
    const Vec3f dir = (b[i] - a[i]).normalized() * 0.25f;
    sink = sink + nav.TryStep(a[i], a[i] + dir).x();
  }
  r.us_per_try_step = 1e6 * watch.Seconds() / queries;
  return r;
}

}  // namespace safevln
