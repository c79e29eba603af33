// Numbers as text for people and CSVs.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace safevln {

// The shortest %g text (6 to 17 significant digits) that reads back as exactly `v`, so epoch
// timestamps and lengths keep every digit they have without padding short values; "" for NaN
// and infinities (CSV's empty cell).
inline std::string ExactNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace safevln
