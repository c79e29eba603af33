// Scene semantics (<house>.semantic.json of the generated benchmark).
#include "fuzz_support.h"
#include "safevln/data/scene_semantics.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("house.semantic.json", fuzz::Bytes(data, size));
  return fuzz::Expect([&] { ReadSceneSemantics(path); });
}
