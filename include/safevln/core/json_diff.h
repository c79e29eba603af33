// The first difference between two JSON documents, for refusing to continue a run whose
// recorded configuration is not the one given now.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

namespace safevln {

struct JsonDifference {
  std::string field;     // dotted path, e.g. "model.d_model" ("" = the documents' roots)
  std::string recorded;  // compact JSON of each side ("(missing)" when absent)
  std::string now;
};

// Objects are compared key by key in sorted order (keys in `ignored` are skipped at every
// depth); anything else must be equal as JSON. nullopt when equal.
std::optional<JsonDifference> FirstJsonDifference(const nlohmann::json& recorded,
                                                  const nlohmann::json& now,
                                                  const std::set<std::string>& ignored = {});

}  // namespace safevln
