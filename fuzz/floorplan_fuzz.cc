// Floor-plan images (PGM or PNG): loading, classification and, for plans up to 256 x 256
// pixels (to keep executions fast), the extrusion into a scene.
#include "fuzz_support.h"
#include "safevln/scene/floorplan.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("plan.img", fuzz::Bytes(data, size));
  return fuzz::Expect([&] {
    const ImageU8 image = LoadOccupancyImage(path);
    const FloorPlanConfig config;
    const ImageU8 occupancy = ClassifyOccupancy(image, config);
    if (static_cast<int64_t>(image.width) * image.height <= 256 * 256) {
      ExtrudeFloorPlan(occupancy, config);
    }
  });
}
