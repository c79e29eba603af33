// CARMEN laser logs (FLASER / ROBOTLASER1 lines).
#include "fuzz_support.h"
#include "safevln/sensors/carmen_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  return fuzz::Expect([&] { ParseCarmenLog(fuzz::Bytes(data, size), "fuzz.log"); });
}
