// MovingAI .map files.
#include "fuzz_support.h"
#include "safevln/grid/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  return fuzz::Expect([&] { ParseMovingAiMap(fuzz::Bytes(data, size), "fuzz.map"); });
}
