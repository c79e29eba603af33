#include "pgm_reader.h"

#include <cctype>
#include <cstdint>
#include <string>

#include "safevln/core/error.h"

namespace safevln::scene_internal {
namespace {

class PgmParser {
 public:
  PgmParser(const std::string& path, const std::string& bytes) : path_(path), b_(bytes) {}

  // Next unsigned decimal integer; header comments run from '#' to the end of the line.
  long Number(const char* field) {
    for (;;) {
      while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
      if (pos_ >= b_.size() || b_[pos_] != '#') break;
      while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
    }
    if (pos_ >= b_.size() || !std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      ThrowInput(path_, field, "expected a decimal number");
    }
    long v = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      v = v * 10 + (b_[pos_++] - '0');
      if (v > (1L << 30)) ThrowInput(path_, field, "number too large");
    }
    return v;
  }

  // Skips the single whitespace byte that separates the header from binary data.
  void EndHeader() {
    if (pos_ >= b_.size() || !std::isspace(static_cast<unsigned char>(b_[pos_]))) {
      ThrowInput(path_, "header", "expected whitespace after maxval");
    }
    ++pos_;
  }

  size_t pos() const { return pos_; }
  void Skip(size_t n) { pos_ += n; }

 private:
  const std::string& path_;
  const std::string& b_;
  size_t pos_ = 2;  // after the magic
};

}  // namespace

bool LooksLikePgm(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5');
}

ImageU8 DecodePgm(const std::string& path, const std::string& bytes) {
  if (!LooksLikePgm(bytes)) ThrowInput(path, "magic", "expected P2 or P5 (greyscale PGM)");
  const bool binary = bytes[1] == '5';
  PgmParser p(path, bytes);
  const long w = p.Number("width"), h = p.Number("height"), maxval = p.Number("maxval");
  if (w <= 0 || h <= 0 || w * h > (1L << 28)) ThrowInput(path, "size", "must be 1..2^28 pixels");
  if (maxval < 1 || maxval > 65535) ThrowInput(path, "maxval", "must be in 1..65535");
  ImageU8 img(static_cast<int>(w), static_cast<int>(h), 1);
  const size_t n = img.data.size();
  auto scaled = [&](long v) -> uint8_t {
    if (v > maxval) ThrowInput(path, "pixels", "value above maxval");
    return static_cast<uint8_t>((v * 255 + maxval / 2) / maxval);
  };
  if (!binary) {
    for (size_t i = 0; i < n; ++i) img.data[i] = scaled(p.Number("pixels"));
    return img;
  }
  p.EndHeader();
  const size_t bpp = maxval < 256 ? 1 : 2;
  const size_t have = bytes.size() - p.pos();
  if (have < n * bpp) {
    ThrowInput(path, "pixels", "truncated data (expected " + std::to_string(n * bpp) +
                                   " bytes, got " + std::to_string(have) + ")");
  }
  const auto* d = reinterpret_cast<const uint8_t*>(bytes.data() + p.pos());
  for (size_t i = 0; i < n; ++i) {
    img.data[i] = scaled(bpp == 1 ? d[i] : (d[2 * i] << 8) | d[2 * i + 1]);
  }
  return img;
}

}  // namespace safevln::scene_internal
