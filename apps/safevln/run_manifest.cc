#include "run_manifest.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/sha256.h"

#ifndef SAFEVLN_SOURCE_DIR
#define SAFEVLN_SOURCE_DIR "."
#endif

namespace safevln::cli {
namespace {

// stdout of `command` with trailing whitespace removed; ok = exit status 0.
std::string RunCommand(const std::string& command, bool* ok) {
  std::string out;
  *ok = false;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof(buf), p)) out += buf;
    *ok = pclose(p) == 0;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

}  // namespace

std::string GitCommit() {
  const std::string dir = SAFEVLN_SOURCE_DIR;
  const std::string git = "git -c safe.directory='*' -C '" + dir + "' ";
  bool ok = false;
  const std::string head = RunCommand(git + "rev-parse --verify HEAD 2>/dev/null", &ok);
  if (!ok || head.empty()) return "not a git checkout: " + dir;
  const std::string changes =
      RunCommand(git + "status --porcelain --untracked-files=no 2>/dev/null", &ok);
  return ok && changes.empty() ? head : head + "-dirty";
}

std::string BuildSha256() {
  static const std::string hash = [] {
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
    std::string bytes = ReadFileBytes(exe.string());
    for (const char* lib : {"libsafevln_nn.so", "libsafevln_nn_torch.so"}) {
      const std::filesystem::path p = exe.parent_path().parent_path() / "lib" / lib;
      if (std::filesystem::exists(p)) bytes += Sha256Hex(ReadFileBytes(p.string()));
    }
    return Sha256Hex(bytes);
  }();
  return hash;
}

std::string CommandLine(const CLI::App* c, const std::string& prefix) {
  std::string s = prefix;
  for (const CLI::Option* o : c->get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    if (o->nonpositional()) s += " " + o->get_name();  // positionals: the value only
    if (o->get_expected_max() == 0) continue;          // a flag: its name says it all
    for (const auto& r : o->results()) s += " " + r;
  }
  return s;
}

nlohmann::json FlagValues(const CLI::App* c) {
  nlohmann::json out = nlohmann::json::object();
  for (const CLI::Option* o : c->get_options()) {
    const std::string name = o->get_name();
    if (name == "--help" || name == "--version") continue;
    if (o->get_expected_max() == 0) {  // a flag
      out[name] = o->count() > 0;
      continue;
    }
    const bool vector = o->get_expected_max() > 1;
    if (o->count() > 0) {
      out[name] = vector ? nlohmann::json(o->results()) : nlohmann::json(o->results().back());
    } else if (o->get_default_str().empty()) {
      out[name] = nullptr;
    } else {
      out[name] = o->get_default_str();
    }
  }
  return out;
}

std::string SourceDir() { return SAFEVLN_SOURCE_DIR; }

std::string RecordedPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(SourceDir(), ec);
  const fs::path p = fs::weakly_canonical(path, ec);
  if (ec || root.empty()) return path;
  const fs::path rel = p.lexically_relative(root);
  if (rel.empty() || *rel.begin() == "..") return path;
  return rel.string();
}

nlohmann::json FileRecord(const std::string& path) {
  return {{"path", RecordedPath(path)}, {"sha256", FileSha256(path)}};
}

void ValidateAsFlags(const std::function<void()>& validate,
                     const std::map<std::string, std::string>& flags) {
  try {
    validate();
  } catch (const ConfigError& e) {
    const auto it = flags.find(e.field());
    ThrowInput("", it == flags.end() ? e.field() : it->second, e.problem());
  }
}

}  // namespace safevln::cli
