// PLY scenes (ASCII and binary), as written by `safevln gen houses`.
#include "scene_mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return safevln::fuzz::FuzzSceneFile("scene.ply", data, size);
}
