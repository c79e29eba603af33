// Matterport3D connectivity graphs (JSON).
#include "fuzz_support.h"
#include "safevln/data/nav_graph.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("connectivity.json", fuzz::Bytes(data, size));
  return fuzz::Expect([&] {
    const NavGraph g = ReadNavGraph(path);
    g.NumUnobstructedEdges();
    NearestViewpoint(g, Vec3f(0, 0, 0), 1.0f);
  });
}
