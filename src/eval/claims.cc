#include "safevln/eval/claims.h"

#include <cmath>
#include <cstdio>

#include "safevln/core/json_number.h"

namespace safevln {

const char* ClaimExpectName(ClaimExpect expect) {
  switch (expect) {
    case ClaimExpect::kLower:
      return "lower";
    case ClaimExpect::kHigher:
      return "higher";
    case ClaimExpect::kNotLower:
      return "not lower";
    case ClaimExpect::kNotHigher:
      return "not higher";
  }
  return "?";
}

namespace {

bool Holds(ClaimExpect expect, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
  switch (expect) {
    case ClaimExpect::kLower:
      return hi < 0;
    case ClaimExpect::kHigher:
      return lo > 0;
    case ClaimExpect::kNotLower:
      return hi >= 0;
    case ClaimExpect::kNotHigher:
      return lo <= 0;
  }
  return false;
}

}  // namespace

Claim ClaimFromComparison(const std::string& claim, ClaimExpect expect, const MetricComparison& m,
                          double scale, const std::string& unit) {
  Claim c;
  c.claim = claim;
  c.expect = ClaimExpectName(expect);
  c.metric = m.metric;
  c.diff = scale * m.diff;
  c.ci_low = scale * m.ci_low;
  c.ci_high = scale * m.ci_high;
  c.p = m.p_value;
  c.unit = unit;
  c.n = m.n;
  c.reproduced = m.n > 0 && Holds(expect, c.ci_low, c.ci_high);
  return c;
}

std::string Claim::Line() const {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%+.2f %s [%+.2f, %+.2f]", diff, unit.c_str(), ci_low, ci_high);
  return claim + ": " + (reproduced ? "reproduced" : "not reproduced") + ", " + buf;
}

nlohmann::json Claim::ToJson() const {
  return {{"claim", claim},
          {"reproduced", reproduced},
          {"expect", expect},
          {"metric", metric},
          {"diff", FiniteOrNull(diff)},
          {"ci", {FiniteOrNull(ci_low), FiniteOrNull(ci_high)}},
          {"p", FiniteOrNull(p)},
          {"unit", unit},
          {"n", n},
          {"line", Line()}};
}

}  // namespace safevln
