// Whole-file I/O: gzip transparently by magic on read and by ".gz" suffix on write, and
// atomic writes (temp file + rename) so that no partial output is ever left looking complete.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace safevln {

// Reads a file; gunzips it when it starts with the gzip magic. Throws InputError.
std::string ReadFileBytes(const std::string& path);
// Writes `bytes` to `path` via `path.tmp.<pid>` + rename; gzips when path ends in ".gz".
void WriteFileAtomic(const std::string& path, const std::string& bytes);

std::string Gzip(const std::string& raw);
// Throws InputError naming `path_for_errors` on corrupt or truncated data.
std::string Gunzip(const std::string& gz, const std::string& path_for_errors);

// Parses JSON (optionally gzipped). Throws InputError with the file and the parse position.
nlohmann::json ReadJsonFile(const std::string& path);
// Writes JSON atomically (gzip when ".gz"); indent < 0 gives the compact form.
void WriteJsonFile(const std::string& path, const nlohmann::json& j, int indent = 2);

bool FileExists(const std::string& path);
// Creates a directory and its parents; throws InputError on failure.
void MakeDirs(const std::string& path);

}  // namespace safevln
