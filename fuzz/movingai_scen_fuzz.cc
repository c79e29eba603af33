// MovingAI .scen files, checked against a map. The input is "<map text>\f<scenario text>" (the
// seeds pair each real map with its scenarios); without a form feed the whole input is the
// scenario text and the map is 32 x 32 free cells.
#include "fuzz_support.h"
#include "safevln/grid/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string bytes = fuzz::Bytes(data, size);
  const size_t split = bytes.find('\f');
  return fuzz::Expect([&] {
    const OccupancyGrid map = split == std::string::npos
                                  ? OccupancyGrid(32, 32)
                                  : ParseMovingAiMap(bytes.substr(0, split), "fuzz.map");
    const std::string scen = split == std::string::npos ? bytes : bytes.substr(split + 1);
    ParseMovingAiScenarios(scen, "fuzz.scen", map);
  });
}
