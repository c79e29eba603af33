// Serialises JSON the way Python's json.dumps does by default (", " and ": " separators,
// ensure_ascii), so that files we write look like the VLN-CE files they mirror.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace safevln::detail {

// `compact` selects (",", ":") separators, the style of the Matterport connectivity files.
std::string DumpPython(const nlohmann::ordered_json& j, bool compact = false);

// The JSON document in `path` (gzip or plain). Python's json.dump writes non-finite floats as
// the bare words NaN, Infinity and -Infinity, which JSON lacks; when a document fails to parse,
// those words (outside strings) are read as the strings "NaN", "Infinity" and "-Infinity", so
// that the schema check can name the episode and field that holds one (IsPythonNonFinite).
// Other malformed JSON throws InputError(path, "json", ...) with the byte offset.
nlohmann::json ReadPythonJsonFile(const std::string& path);
// True for the strings ReadPythonJsonFile gives a non-finite number.
bool IsPythonNonFinite(const nlohmann::json& j);

// A float widened to double, so that the file shows the float's exact value as Python did.
inline double Widen(float f) { return static_cast<double>(f); }

}  // namespace safevln::detail
