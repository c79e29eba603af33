#include "safevln/core/output_path.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "safevln/core/error.h"

namespace safevln {
namespace fs = std::filesystem;

namespace {

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

fs::path WithSuffix(const fs::path& p, int n, OutputKind kind) {
  const std::string tag = "-" + std::to_string(n);
  if (kind == OutputKind::kDirectory || !p.has_extension()) return p.string() + tag;
  return p.parent_path() / (p.stem().string() + tag + p.extension().string());
}

}  // namespace

std::string FreeOutputPath(const std::string& preferred, OutputKind kind) {
  fs::path p(preferred);
  while (!p.has_filename() && p.has_parent_path() && p != p.parent_path()) {
    p = p.parent_path();  // "out/eval/" names the directory "out/eval"
  }
  if (!Exists(p)) return p.string();
  for (int n = 2;; ++n) {
    const fs::path candidate = WithSuffix(p, n, kind);
    if (!Exists(candidate)) return candidate.string();
  }
}

void CheckOutputWritable(const std::string& path, OutputKind kind, const std::string& flag) {
  if (path.empty()) ThrowInput(path, flag, "empty output path");
  const fs::path p(path);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st)) {
    const bool is_dir = fs::is_directory(st);
    if (kind == OutputKind::kDirectory && !is_dir) {
      ThrowInput(path, flag, "exists and is not a directory (expected an output directory)");
    }
    if (kind == OutputKind::kFile && is_dir) {
      ThrowInput(path, flag, "is a directory (expected an output file)");
    }
    if (access(path.c_str(), W_OK) != 0) ThrowInput(path, flag, "not writable");
    return;
  }
  fs::path ancestor = p.has_parent_path() ? p.parent_path() : fs::path(".");
  while (!ancestor.empty() && !fs::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty()) ancestor = ".";
  if (!fs::is_directory(ancestor, ec)) {
    ThrowInput(path, flag,
               "cannot be created: '" + ancestor.string() + "' is a file, not a directory");
  }
  if (access(ancestor.c_str(), W_OK) != 0) {
    ThrowInput(path, flag, "cannot be created: '" + ancestor.string() + "' is not writable");
  }
}

}  // namespace safevln
