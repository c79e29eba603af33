// One scene-mesh harness per format: the bytes are written under a name with the format's
// extension (LoadMesh picks the decoder by extension) and loaded with the default options.
#pragma once

#include "fuzz_support.h"
#include "safevln/scene/loader.h"

namespace safevln::fuzz {

inline int FuzzSceneFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = WriteInput(name, Bytes(data, size));
  return Expect([&] {
    const Mesh mesh = LoadMesh(path);
    mesh.Bounds();
  });
}

}  // namespace safevln::fuzz
