// Internal (src/nn): reading the model configurations stored in checkpoint headers.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "safevln/core/error.h"

namespace safevln::nn_internal {

// j[key] as an int; InputError(file, key, "expected integer") when missing or not an integer.
inline int GetInt(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_number_integer()) ThrowInput(file, key, "expected integer");
  return j[key].get<int>();
}

}  // namespace safevln::nn_internal
