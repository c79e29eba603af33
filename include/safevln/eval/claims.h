// A claim of the paper checked against a paired comparison: reproduced or not, decided by the
// 95 % CI of the paired difference (b - a), never by hand. "Lower" needs the whole CI below 0,
// "higher" above 0; "not lower" holds unless the whole CI is below 0 (the difference is not
// significantly negative), "not higher" unless it is above 0.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "safevln/eval/compare.h"

namespace safevln {

enum class ClaimExpect { kLower, kHigher, kNotLower, kNotHigher };
const char* ClaimExpectName(ClaimExpect expect);  // "lower", "higher", "not lower", ...

struct Claim {
  std::string claim;  // e.g. "N-C falls with Safe-VLN"
  bool reproduced = false;
  std::string expect;                               // ClaimExpectName
  std::string metric;                               // the compared column
  double diff = 0, ci_low = 0, ci_high = 0, p = 1;  // in the column's unit
  std::string unit;  // "points" for percentages, else the column's unit
  size_t n = 0;      // paired episodes
  // "N-C falls with Safe-VLN: reproduced, -3.8 points [-5.1, -2.5]"
  std::string Line() const;
  nlohmann::json ToJson() const;
};

// `scale` turns the comparison's values into the column's unit (100 for rates in percent).
Claim ClaimFromComparison(const std::string& claim, ClaimExpect expect, const MetricComparison& m,
                          double scale, const std::string& unit);

}  // namespace safevln
