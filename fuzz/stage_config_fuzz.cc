// Habitat stage configs (<scene>.stage_config.json beside a scene), read to pick the up axis.
#include "fuzz_support.h"
#include "safevln/scene/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string config = fuzz::WriteInput("scene.stage_config.json", fuzz::Bytes(data, size));
  const std::string scene = config.substr(0, config.size() - 18) + ".glb";
  return fuzz::Expect([&] { ResolveUpAxis(scene, LoadOptions()); });
}
