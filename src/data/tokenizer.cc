// VLN-CE tokenizer. The reference is habitat-lab's habitat/datasets/utils.py:
//   SENTENCE_SPLIT_REGEX = re.compile(r"([^\w-]+)")
//   tokenize(sentence, keep=["'s"], remove=[",", "?"]): lower(); replace(k, " " + k) for keep;
//   replace(r, "") for remove; regex.split(); strip(); drop empty.
// Python's re.split with a capturing group returns the separator runs too, which is why
// punctuation runs such as "." or "..." (after stripping spaces) become tokens.
#include <algorithm>
#include <cstdint>

#include "safevln/data/vocab.h"

namespace safevln {
namespace {

using CodePoints = std::u32string;

// Reads UTF-8; a byte that does not start a valid sequence is taken as a Latin-1 character.
CodePoints DecodeUtf8(const std::string& s) {
  CodePoints out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    int len = b0 < 0x80           ? 1
              : (b0 >> 5) == 0x6  ? 2
              : (b0 >> 4) == 0xE  ? 3
              : (b0 >> 3) == 0x1E ? 4
                                  : 0;
    char32_t cp = len == 1 ? b0 : len == 2 ? (b0 & 0x1F) : len == 3 ? (b0 & 0x0F) : (b0 & 0x07);
    bool ok = len > 0 && i + static_cast<size_t>(len) <= s.size();
    for (int k = 1; ok && k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<size_t>(k)]);
      ok = (b & 0xC0) == 0x80;
      cp = (cp << 6) | (b & 0x3F);
    }
    if (!ok) {
      out.push_back(b0);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<size_t>(len);
  }
  return out;
}

void AppendUtf8(char32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Single-code-point part of str.lower() for Latin-1, Latin Extended-A, Greek and Cyrillic.
char32_t LowerOne(char32_t c) {
  if (c < 0x80) return (c >= 'A' && c <= 'Z') ? c + 32 : c;
  if (c >= 0xC0 && c <= 0xDE && c != 0xD7) return c + 32;
  if (c >= 0x100 && c <= 0x17F) {
    if (c == 0x178) return 0xFF;
    const bool odd_upper = (c >= 0x139 && c <= 0x148) || (c >= 0x179 && c <= 0x17E);
    const bool even_upper =
        (c <= 0x12F) || (c >= 0x132 && c <= 0x137) || (c >= 0x14A && c <= 0x177);
    if (odd_upper && (c & 1)) return c + 1;
    if (even_upper && !(c & 1)) return c + 1;
    return c;
  }
  if (c == 0x386) return 0x3AC;
  if (c >= 0x388 && c <= 0x38A) return c + 0x25;
  if (c == 0x38C) return 0x3CC;
  if (c == 0x38E || c == 0x38F) return c + 0x3F;
  if ((c >= 0x391 && c <= 0x3A1) || (c >= 0x3A3 && c <= 0x3AB)) return c + 0x20;
  if (c >= 0x400 && c <= 0x40F) return c + 0x50;
  if (c >= 0x410 && c <= 0x42F) return c + 0x20;
  return c;
}

CodePoints Lower(const CodePoints& in) {
  CodePoints out;
  out.reserve(in.size());
  for (const char32_t c : in) {
    if (c == 0x130) {  // İ lower-cases to "i" + COMBINING DOT ABOVE in Python
      out.push_back(U'i');
      out.push_back(0x307);
    } else {
      out.push_back(LowerOne(c));
    }
  }
  return out;
}

// Python str.isspace() (what str.strip() removes).
bool IsSpace(char32_t c) {
  return (c >= 0x09 && c <= 0x0D) || (c >= 0x1C && c <= 0x20) || c == 0x85 || c == 0xA0 ||
         c == 0x1680 || (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F ||
         c == 0x205F || c == 0x3000;
}

struct Range {
  char32_t lo, hi;
};

// Code points >= U+0100 that are not alphanumeric for Python (punctuation, symbols, marks).
constexpr Range kNonWord[] = {
    {0x2C2, 0x2C5},   {0x2D2, 0x2DF},   {0x2E5, 0x2EB},     {0x2ED, 0x2ED},     {0x2EF, 0x36F},
    {0x37E, 0x37E},   {0x387, 0x387},   {0x2000, 0x206F},   {0x207A, 0x207E},   {0x208A, 0x208E},
    {0x20A0, 0x20FF}, {0x2103, 0x2103}, {0x2109, 0x2109},   {0x2116, 0x2118},   {0x2120, 0x2122},
    {0x2190, 0x245F}, {0x249C, 0x24E9}, {0x2500, 0x2775},   {0x2794, 0x2BFF},   {0x2E00, 0x2E7F},
    {0x3000, 0x3004}, {0x3008, 0x3020}, {0x302A, 0x3030},   {0x3036, 0x3037},   {0x303D, 0x303F},
    {0xFE00, 0xFE0F}, {0xFE30, 0xFE6F}, {0xFF01, 0xFF0F},   {0xFF1A, 0xFF20},   {0xFF3B, 0xFF40},
    {0xFF5B, 0xFF65}, {0xFFF0, 0xFFFF}, {0x1F000, 0x1F0FF}, {0x1F10D, 0x1FAFF}, {0xE0000, 0xE007F},
};

// Python's \w (str.isalnum() or '_').
bool IsWord(char32_t c) {
  if (c < 0x80) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  }
  if (c < 0x100) {
    return c == 0xAA || c == 0xB2 || c == 0xB3 || c == 0xB5 || c == 0xB9 || c == 0xBA ||
           (c >= 0xBC && c <= 0xBE) || (c >= 0xC0 && c != 0xD7 && c != 0xF7);
  }
  const auto* end = std::end(kNonWord);
  const auto* it = std::upper_bound(std::begin(kNonWord), end, c,
                                    [](char32_t v, const Range& r) { return v < r.lo; });
  return it == std::begin(kNonWord) || c > (it - 1)->hi;
}

bool IsTokenChar(char32_t c) { return c == U'-' || IsWord(c); }

// str.replace for every (old, new) pair, in order, non-overlapping left to right.
CodePoints Replace(const CodePoints& s, const CodePoints& from, const CodePoints& to) {
  CodePoints out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    if (s.compare(i, from.size(), from) == 0) {
      out += to;
      i += from.size();
    } else {
      out.push_back(s[i++]);
    }
  }
  return out;
}

void EmitStripped(const CodePoints& s, size_t begin, size_t end, std::vector<std::string>& out) {
  while (begin < end && IsSpace(s[begin])) ++begin;
  while (end > begin && IsSpace(s[end - 1])) --end;
  if (begin == end) return;
  std::string tok;
  for (size_t k = begin; k < end; ++k) AppendUtf8(s[k], tok);
  out.push_back(std::move(tok));
}

}  // namespace

std::vector<std::string> Tokenize(const std::string& text) {
  CodePoints s = Lower(DecodeUtf8(text));
  s = Replace(s, U"'s", U" 's");
  s = Replace(s, U",", U"");
  s = Replace(s, U"?", U"");
  std::vector<std::string> tokens;
  size_t i = 0;
  while (i < s.size()) {
    const bool word = IsTokenChar(s[i]);
    size_t j = i;
    while (j < s.size() && IsTokenChar(s[j]) == word) ++j;
    EmitStripped(s, i, j, tokens);
    i = j;
  }
  return tokens;
}

}  // namespace safevln
