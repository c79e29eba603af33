// Wavefront OBJ scenes (no material library beside them).
#include "scene_mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return safevln::fuzz::FuzzSceneFile("scene.obj", data, size);
}
