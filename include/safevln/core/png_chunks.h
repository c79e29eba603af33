// The chunk layer of PNG (and of animated PNG, which adds acTL/fcTL/fdAT chunks): length,
// four-letter type, data, CRC-32 of type + data (PNG specification, section 5).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace safevln {

struct PngChunk {
  std::string type;  // four ASCII letters
  std::string data;
};

extern const char kPngSignature[9];  // the 8 signature bytes (NUL-terminated)

void AppendBigEndian32(std::string* out, uint32_t v);
uint32_t ReadBigEndian32(const std::string& bytes, size_t offset);
// Appends one chunk (length, type, data, CRC).
void AppendPngChunk(std::string* out, const std::string& type, const std::string& data);
// The chunks of a PNG file in order. Throws InputError(`name`, "png", ...) on a missing
// signature, a truncated chunk or a CRC mismatch.
std::vector<PngChunk> ParsePngChunks(const std::string& bytes, const std::string& name);
// Scanlines of an 8-bit image, each prefixed by filter type 1 (Sub), zlib-compressed: the
// payload of IDAT / fdAT.
std::string CompressScanlines(const uint8_t* pixels, int width, int height, int channels,
                              int stride);
// Inflates a zlib stream; throws InputError(`name`, "png", ...) when it is corrupt.
std::string Inflate(const std::string& compressed, const std::string& name);

}  // namespace safevln
