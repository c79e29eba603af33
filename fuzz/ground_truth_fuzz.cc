// R2R-CE ground-truth files (JSON, optionally gzipped).
#include "fuzz_support.h"
#include "safevln/data/ground_truth.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("gt.json", fuzz::Bytes(data, size));
  return fuzz::Expect([&] {
    const GroundTruth gt = ReadGroundTruth(path);
    GroundTruthToText(gt);
  });
}
