// Habitat .navmesh files: loading, then the queries every command makes (snap, island, random
// point, geodesic distance, a step), since Detour reads the tile data lazily.
#include "fuzz_support.h"
#include "safevln/core/rng.h"
#include "safevln/navmesh/navmesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("scene.navmesh", fuzz::Bytes(data, size));
  return fuzz::Expect([&] {
    const NavMesh nav = NavMesh::Load(path);
    Rng rng(1);
    const Vec3f a = nav.RandomNavigablePoint(rng);
    const Vec3f b = nav.RandomNavigablePoint(rng);
    nav.Snap(Vec3f(0, 0, 0));
    nav.IslandOf(a);
    nav.NavigableArea();
    nav.GeodesicDistance(a, b);
    nav.TryStep(a, a + Vec3f(0.25f, 0, 0));
  });
}
