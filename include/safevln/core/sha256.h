// SHA-256 (FIPS 180-4) of bytes and of files, for the hashes that manifests and evaluation
// metadata record of the models and data a run used.
#pragma once

#include <string>

namespace safevln {

// Lower-case hex digest (64 characters) of `bytes`.
std::string Sha256Hex(const std::string& bytes);

// Digest of the file's raw bytes (a .gz file is hashed as stored, not gunzipped). Throws
// InputError(path, "sha256", ...) when it cannot be read.
std::string FileSha256(const std::string& path);

}  // namespace safevln
