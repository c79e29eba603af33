// Load times of the real scene files (glTF/GLB and the IFC house) through LoadMesh().
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "safevln/scene/loader.h"

namespace {

void LoadFile(benchmark::State& state, const std::string& path, bool textures) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path).c_str());
    return;
  }
  safevln::LoadOptions options;
  options.texture_colors = textures;
  size_t triangles = 0;
  for (auto _ : state) {
    const safevln::Mesh mesh = safevln::LoadMesh(path, options);
    triangles = mesh.NumTriangles();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

const std::string kScenes = std::string(SAFEVLN_SHARED_DATA) + "/scenes/";

void BM_SimpleRoomGlb(benchmark::State& s) { LoadFile(s, kScenes + "simple_room.glb", true); }
void BM_ChairGlb(benchmark::State& s) { LoadFile(s, kScenes + "chair.glb", true); }
void BM_ChairGlbNoTextures(benchmark::State& s) { LoadFile(s, kScenes + "chair.glb", false); }
void BM_CornellBoxGlb(benchmark::State& s) { LoadFile(s, kScenes + "cornell-box.glb", true); }
void BM_FzkHausIfc(benchmark::State& s) {
  LoadFile(s, "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc", true);
}

BENCHMARK(BM_SimpleRoomGlb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChairGlb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChairGlbNoTextures)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CornellBoxGlb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FzkHausIfc)->Unit(benchmark::kMillisecond);

}  // namespace
