// Model checkpoints (.ckpt): waypoint predictor, planner and RGB encoder. Each loader checks
// its own magic first, so one input reaches the container, the JSON config and the LibTorch
// weight archive of whichever model it resembles.
#include "fuzz_support.h"
#include "safevln/nn/planner_model.h"
#include "safevln/nn/rgb_encoder.h"
#include "safevln/nn/waypoint_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("model.ckpt", fuzz::Bytes(data, size));
  fuzz::Expect([&] { WaypointPredictor::Load(path); });
  fuzz::Expect([&] { PlannerModel::Load(path); });
  return fuzz::Expect([&] { RgbEncoder::Load(path); });
}
