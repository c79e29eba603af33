#include "flag_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "safevln/core/printable.h"

namespace safevln::cli {
namespace {

// A decimal integer [+-]?[0-9]+ with no leading zero and within [INT64_MIN, UINT64_MAX],
// as sign + magnitude; nullopt for anything else.
struct Integer {
  bool negative = false;
  uint64_t magnitude = 0;
};

std::optional<Integer> ParseDecimal(const std::string& text) {
  size_t i = 0;
  Integer v;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) v.negative = text[i++] == '-';
  if (i == text.size() || (text[i] == '0' && i + 1 < text.size())) return std::nullopt;
  for (; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return std::nullopt;
    const uint64_t digit = static_cast<uint64_t>(text[i] - '0');
    if (v.magnitude > (kNoMax - digit) / 10) return std::nullopt;
    v.magnitude = v.magnitude * 10 + digit;
  }
  if (v.negative && v.magnitude > uint64_t{1} << 63) return std::nullopt;
  if (v.magnitude == 0) v.negative = false;
  return v;
}

bool AtLeast(const Integer& v, int64_t min) {
  if (min >= 0) return !v.negative && v.magnitude >= static_cast<uint64_t>(min);
  if (!v.negative) return true;
  return v.magnitude <= uint64_t{0} - static_cast<uint64_t>(min);  // |v| <= |min|
}

bool AtMost(const Integer& v, uint64_t max) { return v.negative || v.magnitude <= max; }

std::string Decimal(const Integer& v) {
  return (v.negative ? "-" : "") + std::to_string(v.magnitude);
}

std::string IntDescription(int64_t min, uint64_t max) {
  if (max == kNoMax) return ">= " + std::to_string(min);
  return "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

std::string Got(const std::string& text) { return ", got '" + PrintableExcerpt(text) + "'"; }

std::string Number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

std::string RealDescription(double min, double max, Ends ends) {
  const bool open_min = ends == Ends::kOpenMin || ends == Ends::kOpen;
  const bool open_max = ends == Ends::kOpenMax || ends == Ends::kOpen;
  if (std::isinf(min) && std::isinf(max)) return "finite";
  if (std::isinf(max)) return (open_min ? "> " : ">= ") + Number(min);
  if (std::isinf(min)) return (open_max ? "< " : "<= ") + Number(max);
  return std::string("in ") + (open_min ? "(" : "[") + Number(min) + ", " + Number(max) +
         (open_max ? ")" : "]");
}

}  // namespace

CLI::Validator IntRange(int64_t min, uint64_t max) {
  const std::string desc = IntDescription(min, max);
  return CLI::Validator(
      [min, max, desc](std::string& text) -> std::string {
        const std::optional<Integer> v = ParseDecimal(text);
        if (!v || !AtLeast(*v, min) || !AtMost(*v, max)) {
          return "expected an integer " + desc + Got(text);
        }
        text = Decimal(*v);
        return {};
      },
      desc);
}

CLI::Validator IntAtLeastOrAll(int64_t min, int64_t all_value) {
  const std::string desc = ">= " + std::to_string(min) + " or " + std::to_string(all_value);
  return CLI::Validator(
      [min, all_value, desc](std::string& text) -> std::string {
        const std::optional<Integer> v = ParseDecimal(text);
        if (!v || !(AtLeast(*v, min) || Decimal(*v) == std::to_string(all_value))) {
          return "expected an integer " + desc + Got(text);
        }
        text = Decimal(*v);
        return {};
      },
      desc);
}

CLI::Validator RealRange(double min, double max, Ends ends) {
  const std::string desc = RealDescription(min, max, ends);
  const bool open_min = ends == Ends::kOpenMin || ends == Ends::kOpen;
  const bool open_max = ends == Ends::kOpenMax || ends == Ends::kOpen;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double x = text.empty() ? NAN : std::strtod(text.c_str(), &end);
        const bool parsed = !text.empty() && end == text.c_str() + text.size() && errno == 0;
        const bool in_range = (open_min ? x > min : x >= min) && (open_max ? x < max : x <= max);
        if (!parsed || !std::isfinite(x) || !in_range) {
          return "expected a " +
                 std::string(desc == "finite" ? "finite number" : "number " + desc) + Got(text);
        }
        return {};
      },
      desc);
}

CLI::Validator Finite() { return RealRange(-INFINITY, INFINITY); }

}  // namespace safevln::cli
