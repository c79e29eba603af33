#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace safevln::fuzz {
namespace {

// One directory per process: libFuzzer's -jobs/-fork workers must not share input files. The
// path is never destroyed, so that the exit handler removing the directory can still use it.
const std::string& TempDir() {
  static const std::string* dir = [] {
    const char* base = std::getenv("TMPDIR");
    auto* d = new std::string(std::string(base && *base ? base : "/tmp") + "/safevln_fuzz." +
                              std::to_string(::getpid()));
    std::filesystem::create_directories(*d);
    std::atexit([] { std::filesystem::remove_all(TempDir()); });
    return d;
  }();
  return *dir;
}

}  // namespace

std::string WriteInput(const std::string& name, const std::string& bytes) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void AbortOnUnexpected(const char* kind, const char* what) {
  std::fprintf(stderr, "fuzz harness: %s: %s\n", kind, what);
  std::abort();
}

}  // namespace safevln::fuzz
