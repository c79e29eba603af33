// JSON has no inf or NaN: results write such numbers as null.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "safevln/core/number_text.h"

namespace safevln {

inline nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// A results value as a table cell (number_text.h's TableCell); "-" for null or a non-number.
inline std::string TableCell(const nlohmann::json& v, int decimals) {
  return v.is_number() ? TableCell(v.get<double>(), decimals) : kUndefinedCell;
}

}  // namespace safevln
