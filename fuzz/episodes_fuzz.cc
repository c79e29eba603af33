// R2R-CE episode files (JSON, optionally gzipped): the reader and `safevln data check`.
#include "fuzz_support.h"
#include "safevln/data/data_check.h"
#include "safevln/data/episode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace safevln;
  const std::string path = fuzz::WriteInput("episodes.json", fuzz::Bytes(data, size));
  fuzz::Expect([&] { ReadEpisodes(path); });
  return fuzz::Expect([&] { CheckEpisodeFile(path); });
}
