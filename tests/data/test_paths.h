// Paths of the real R2R-CE files shared by the data tests, and a per-test scratch directory.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "safevln/core/file_io.h"

namespace safevln::testing {

inline std::string R2rDir() { return std::string(SAFEVLN_SHARED_DATA) + "/r2r-ce"; }
inline std::string ValUnseenPath() { return R2rDir() + "/val_unseen.json.gz"; }
inline std::string ValUnseenGtPath() { return R2rDir() + "/val_unseen_gt.json.gz"; }
inline std::string ConnectivityPath(const std::string& scan) {
  return R2rDir() + "/connectivity/" + scan + "_connectivity.json";
}

// Removes the registered directories when the test binary exits.
struct ScratchCleanup {
  std::vector<std::filesystem::path> dirs;
  ~ScratchCleanup() {
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};

// A fresh directory under the system temp dir, unique per process and name, removed at exit.
inline std::string ScratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("safevln_data_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  MakeDirs(dir.string());
  static ScratchCleanup cleanup;
  if (std::find(cleanup.dirs.begin(), cleanup.dirs.end(), dir) == cleanup.dirs.end()) {
    cleanup.dirs.push_back(dir);
  }
  return dir.string();
}

}  // namespace safevln::testing
