#include "safevln/agent/safe_vln_mode.h"

namespace safevln {

const char* SafeVlnModeName(SafeVlnMode m) {
  switch (m) {
    case SafeVlnMode::kOff:
      return "off";
    case SafeVlnMode::kMask:
      return "mask";
    case SafeVlnMode::kReselect:
      return "reselect";
    case SafeVlnMode::kFull:
      return "full";
  }
  return "off";
}

std::optional<SafeVlnMode> ParseSafeVlnMode(const std::string& s) {
  for (SafeVlnMode m :
       {SafeVlnMode::kOff, SafeVlnMode::kMask, SafeVlnMode::kReselect, SafeVlnMode::kFull}) {
    if (s == SafeVlnModeName(m)) return m;
  }
  return std::nullopt;
}

}  // namespace safevln
