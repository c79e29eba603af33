// Throughput of the simulator's hot paths on one scene (what `safevln bench sim` prints).
#pragma once

#include <cstdint>

#include "safevln/scene/mesh.h"

namespace safevln {

struct SimBenchResult {
  double navmesh_build_ms = 0;
  double ms_per_depth_panorama = 0;  // 12 x 256 x 256 depth
  double ms_per_rgb_panorama = 0;    // 12 x 224 x 224 RGB
  double rays_per_second = 0;        // primary rays of the depth panorama
  double us_per_geodesic = 0;
  double us_per_try_step = 0;
  int num_threads = 0;
  size_t triangles = 0;
};

// Renders `panoramas` panoramas at random navigable poses and runs `queries` geodesic and
// try_step queries between random points, all seeded. Throws ConfigError unless all counts
// are >= 1.
SimBenchResult RunSimBench(const Mesh& mesh, int num_threads, int panoramas = 50,
                           int queries = 2000, uint64_t seed = 1);

}  // namespace safevln
