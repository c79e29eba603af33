#include "safevln/core/printable.h"

#include <cstdio>

namespace safevln {
namespace {

// Length of the valid UTF-8 sequence of a printable code point starting at text[i], or 0.
size_t Utf8Length(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  size_t n = 0;
  unsigned code = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 2, code = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 3, code = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 4, code = lead & 0x07u;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  const unsigned min_code = n == 2 ? 0x80u : n == 3 ? 0x800u : 0x10000u;
  const bool surrogate = code >= 0xD800u && code <= 0xDFFFu;
  const bool c1_control = code <= 0x9Fu;
  if (code < min_code || surrogate || code > 0x10FFFFu || c1_control) return 0;
  return n;
}

void AppendEscaped(unsigned char c, std::string* out) {
  if (c == '\n') {
    *out += "\\n";
  } else if (c == '\r') {
    *out += "\\r";
  } else if (c == '\t') {
    *out += "\\t";
  } else {
    char hex[5];
    std::snprintf(hex, sizeof(hex), "\\x%02X", static_cast<unsigned>(c));
    *out += hex;
  }
}

}  // namespace

std::string PrintableExcerpt(std::string_view text, size_t max_bytes) {
  const std::string_view kept = text.substr(0, max_bytes);
  std::string out;
  out.reserve(kept.size());
  for (size_t i = 0; i < kept.size();) {
    const unsigned char c = static_cast<unsigned char>(kept[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    const size_t n = c >= 0x80 ? Utf8Length(kept, i) : 0;
    if (n > 0) {
      out.append(kept.substr(i, n));
      i += n;
    } else {
      AppendEscaped(c, &out);
      ++i;
    }
  }
  if (kept.size() < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace safevln
