#include "py_json.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln::detail {
namespace {

constexpr const char* kNonFiniteWords[] = {"-Infinity", "Infinity", "NaN"};

// `text` with the bare words NaN / Infinity / -Infinity outside strings quoted.
std::string QuoteNonFiniteWords(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') in_string = true;
    bool replaced = false;
    for (const char* word : kNonFiniteWords) {
      const std::string w = word;
      if (text.compare(i, w.size(), w) == 0) {
        out += '"' + w + '"';
        i += w.size() - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

// Python's float repr: the shortest digits that read back to the same double (ties to even,
// which std::to_chars guarantees and nlohmann's Grisu2 does not), in fixed notation when the
// decimal exponent is in [-4, 16) and as "1e-05" / "1.5e+16" otherwise.
std::string PythonFloat(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::scientific);
  const std::string sci(buf, res.ptr);  // "-d.ddde+XX"
  const size_t e_pos = sci.find('e');
  const bool negative = sci[0] == '-';
  std::string digits;
  for (size_t k = negative ? 1 : 0; k < e_pos; ++k) {
    if (sci[k] != '.') digits += sci[k];
  }
  const int exp10 = std::atoi(sci.c_str() + e_pos + 1);
  const int decpt = exp10 + 1;  // value = 0.<digits> * 10^decpt
  std::string out = negative ? "-" : "";
  const int n = static_cast<int>(digits.size());
  if (decpt <= -4 || decpt > 16) {
    out += digits[0];
    if (n > 1) out += "." + digits.substr(1);
    const int e = decpt - 1;
    out += e < 0 ? "e-" : "e+";
    const std::string mag = std::to_string(std::abs(e));
    out += (mag.size() < 2 ? "0" : "") + mag;
  } else if (decpt <= 0) {
    out += "0." + std::string(static_cast<size_t>(-decpt), '0') + digits;
  } else if (decpt >= n) {
    out += digits + std::string(static_cast<size_t>(decpt - n), '0') + ".0";
  } else {
    out += digits.substr(0, static_cast<size_t>(decpt)) + "." +
           digits.substr(static_cast<size_t>(decpt));
  }
  return out;
}

struct Writer {
  std::string& out;
  const char* item_sep;
  const char* key_sep;

  void Scalar(const nlohmann::ordered_json& j) {
    if (j.is_number_float()) {
      out += PythonFloat(j.get<double>());
    } else {
      // ensure_ascii escapes non-ASCII as \uXXXX (surrogate pairs above the BMP), like json.dumps.
      out += j.dump(-1, ' ', /*ensure_ascii=*/true);
    }
  }

  void Value(const nlohmann::ordered_json& j) {
    if (j.is_object()) {
      out += '{';
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) out += item_sep;
        first = false;
        Scalar(nlohmann::ordered_json(it.key()));
        out += key_sep;
        Value(it.value());
      }
      out += '}';
    } else if (j.is_array()) {
      out += '[';
      bool first = true;
      for (const auto& v : j) {
        if (!first) out += item_sep;
        first = false;
        Value(v);
      }
      out += ']';
    } else {
      Scalar(j);
    }
  }
};

}  // namespace

std::string DumpPython(const nlohmann::ordered_json& j, bool compact) {
  std::string out;
  Writer w{out, compact ? "," : ", ", compact ? ":" : ": "};
  w.Value(j);
  return out;
}

nlohmann::json ReadPythonJsonFile(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  try {
    try {
      return nlohmann::json::parse(bytes);
    } catch (const nlohmann::json::parse_error& e) {
      try {
        return nlohmann::json::parse(QuoteNonFiniteWords(bytes));
      } catch (const nlohmann::json::parse_error&) {
        ThrowInput(path, "json", "malformed JSON at byte " + std::to_string(e.byte));
      }
    }
  } catch (const nlohmann::json::out_of_range&) {
    ThrowInput(path, "json", "a number does not fit in a double");  // e.g. 1e400
  }
}

bool IsPythonNonFinite(const nlohmann::json& j) {
  if (!j.is_string()) return false;
  for (const char* word : kNonFiniteWords) {
    if (j.get_ref<const std::string&>() == word) return true;
  }
  return false;
}

}  // namespace safevln::detail
