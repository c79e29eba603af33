// What the training and evaluation commands check and record about how they are run: their
// configuration in terms of flags, the source commit, the command line and the hashes of the
// files (models, data) a run read.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace safevln::cli {

// The commit of the source checkout this binary was built from (SAFEVLN_SOURCE_DIR, not the
// working directory, so that runs started elsewhere still record it), with "-dirty" appended
// when tracked files differ from it. Never empty: "not a git checkout: <dir>" when git or the
// repository is missing.
std::string GitCommit();
// sha256 of the code that computes results: this executable and the nn libraries beside it
// (<exe dir>/../lib/libsafevln_nn*.so). Unlike GitCommit it ignores edits outside the built
// code (docs, notes) and changes with every rebuild of changed code; computed once.
std::string BuildSha256();

// The options given to `c` as one command line, e.g. "safevln train agent --seed 1" for
// prefix "safevln train agent". Flags appear without their "true".
std::string CommandLine(const CLI::App* c, const std::string& prefix);

// Every option of `c` (not --help) with its value after defaults, keyed by flag name: the given
// values, else the default (CLI11's captured default text; null when it has none); a vector
// option as an array; a flag as true / false. The "every flag" part of a run's configuration.
nlohmann::json FlagValues(const CLI::App* c);

// The source checkout this binary was built from (manifests record paths relative to it).
std::string SourceDir();

// `path` as a manifest records it: relative to the source checkout when it lies inside it
// (models/waypoint/waypoint.ckpt, not the build machine's absolute path), else as given.
std::string RecordedPath(const std::string& path);

// {"path": RecordedPath(path), "sha256": hex} of a file a run read (raw bytes; throws InputError
// when it cannot be read).
nlohmann::json FileRecord(const std::string& path);

// Runs `validate` (config structs' Validate()) and turns a ConfigError into
// InputError("", flag, problem) naming the flag that sets the field (`flags`: config field ->
// flag; an unmapped field keeps its config name). For checks before any work starts.
void ValidateAsFlags(const std::function<void()>& validate,
                     const std::map<std::string, std::string>& flags);

}  // namespace safevln::cli
