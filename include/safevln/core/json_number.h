// JSON has no inf or NaN: results write such numbers as null.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace safevln {

inline nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace safevln
