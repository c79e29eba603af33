// glTF scenes: binary .glb when the bytes start with the GLB magic, JSON .gltf otherwise.
#include <cstring>

#include "scene_mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  return safevln::fuzz::FuzzSceneFile(glb ? "scene.glb" : "scene.gltf", data, size);
}
