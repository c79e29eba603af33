// Serialises JSON the way Python's json.dumps does by default (", " and ": " separators,
// ensure_ascii), so that files we write look like the VLN-CE files they mirror.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace safevln::detail {

// `compact` selects (",", ":") separators, the style of the Matterport connectivity files.
std::string DumpPython(const nlohmann::ordered_json& j, bool compact = false);

// A float widened to double, so that the file shows the float's exact value as Python did.
inline double Widen(float f) { return static_cast<double>(f); }

}  // namespace safevln::detail
