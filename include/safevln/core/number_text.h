// Numbers as text for people and CSVs: the one place every table and CSV writer formats a
// number, so that an undefined value (NaN, an infinity) is always printed as "-" and never as
// "nan" or "inf". (JSON writers use FiniteOrNull in json_number.h: null.)
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace safevln {

// The text of an undefined number in tables and CSVs.
inline constexpr const char* kUndefinedCell = "-";

// The shortest %g text (6 to 17 significant digits) that reads back as exactly `v`, so epoch
// timestamps and lengths keep every digit they have without padding short values; "-" for NaN
// and infinities. For CSVs meant for machines.
inline std::string ExactNumber(double v) {
  if (!std::isfinite(v)) return kUndefinedCell;
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// A table cell: `v` with `decimals` digits after the point ("%.*f"); "-" when undefined.
inline std::string TableCell(double v, int decimals) {
  if (!std::isfinite(v)) return kUndefinedCell;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// A table cell of a rate: the fraction `v` in percent (100 v) with `decimals` digits.
inline std::string PercentTableCell(double fraction, int decimals) {
  return TableCell(100.0 * fraction, decimals);
}

// A table cell of a difference: always signed ("+1.5", "-0.2"); "-" when undefined.
inline std::string SignedCell(double v, int decimals) {
  if (!std::isfinite(v)) return kUndefinedCell;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%+.*f", decimals, v);
  return buf;
}

// A table cell with a printf format of one double (e.g. "%.0e"); "-" when undefined.
inline std::string FormatCell(const char* format, double v) {
  if (!std::isfinite(v)) return kUndefinedCell;
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

}  // namespace safevln
