// Which of Safe-VLN's two additions an agent runs: --safe-vln off | mask | reselect | full.
#pragma once

#include <optional>
#include <string>

namespace safevln {

enum class SafeVlnMode { kOff, kMask, kReselect, kFull };
const char* SafeVlnModeName(SafeVlnMode m);
// "off", "mask", "reselect", "full"; nullopt otherwise.
std::optional<SafeVlnMode> ParseSafeVlnMode(const std::string& s);
inline bool MaskOn(SafeVlnMode m) { return m == SafeVlnMode::kMask || m == SafeVlnMode::kFull; }
inline bool ReselectOn(SafeVlnMode m) {
  return m == SafeVlnMode::kReselect || m == SafeVlnMode::kFull;
}

}  // namespace safevln
