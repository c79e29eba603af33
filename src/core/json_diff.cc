#include "safevln/core/json_diff.h"

namespace safevln {
namespace {

std::optional<JsonDifference> Diff(const nlohmann::json& a, const nlohmann::json& b,
                                   const std::set<std::string>& ignored, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      if (ignored.count(k)) continue;
      const std::string p = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) {
        return JsonDifference{p, a.contains(k) ? a[k].dump() : "(missing)",
                              b.contains(k) ? b[k].dump() : "(missing)"};
      }
      if (auto d = Diff(a[k], b[k], ignored, p)) return d;
    }
    return std::nullopt;
  }
  if (a == b) return std::nullopt;
  return JsonDifference{path, a.dump(), b.dump()};
}

}  // namespace

std::optional<JsonDifference> FirstJsonDifference(const nlohmann::json& recorded,
                                                  const nlohmann::json& now,
                                                  const std::set<std::string>& ignored) {
  return Diff(recorded, now, ignored, "");
}

}  // namespace safevln
