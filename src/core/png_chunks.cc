#include "safevln/core/png_chunks.h"

#include <zlib.h>

#include "safevln/core/error.h"

namespace safevln {

const char kPngSignature[9] = "\x89PNG\r\n\x1a\n";

void AppendBigEndian32(std::string* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<char>((v >> shift) & 255));
}

uint32_t ReadBigEndian32(const std::string& bytes, size_t offset) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<uint8_t>(bytes[offset + i]);
  return v;
}

void AppendPngChunk(std::string* out, const std::string& type, const std::string& data) {
  AppendBigEndian32(out, static_cast<uint32_t>(data.size()));
  const std::string body = type + data;
  out->append(body);
  AppendBigEndian32(out,
                    static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                                static_cast<uInt>(body.size()))));
}

std::vector<PngChunk> ParsePngChunks(const std::string& bytes, const std::string& name) {
  if (bytes.compare(0, 8, kPngSignature, 8) != 0) ThrowInput(name, "png", "no PNG signature");
  std::vector<PngChunk> chunks;
  size_t at = 8;
  while (at < bytes.size()) {
    if (bytes.size() - at < 12) ThrowInput(name, "png", "truncated chunk header");
    const uint32_t length = ReadBigEndian32(bytes, at);
    if (length > bytes.size() - at - 12) ThrowInput(name, "png", "truncated chunk");
    const std::string body = bytes.substr(at + 4, 4 + length);
    const uint32_t crc = ReadBigEndian32(bytes, at + 8 + length);
    if (crc !=
        crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))) {
      ThrowInput(name, "png", "CRC mismatch in chunk at byte " + std::to_string(at));
    }
    chunks.push_back({body.substr(0, 4), body.substr(4)});
    at += 12 + length;
  }
  return chunks;
}

std::string CompressScanlines(const uint8_t* pixels, int width, int height, int channels,
                              int stride) {
  const size_t row_bytes = static_cast<size_t>(width) * channels;
  std::string raw;
  raw.reserve((row_bytes + 1) * height);
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = pixels + static_cast<size_t>(y) * stride;
    raw.push_back(1);  // Sub: each byte minus the same channel of the pixel to its left
    for (size_t i = 0; i < row_bytes; ++i) {
      const uint8_t left = i >= static_cast<size_t>(channels) ? row[i - channels] : 0;
      raw.push_back(static_cast<char>(static_cast<uint8_t>(row[i] - left)));
    }
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string out(size, '\0');
  compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
            static_cast<uLong>(raw.size()), 6);
  out.resize(size);
  return out;
}

std::string Inflate(const std::string& compressed, const std::string& name) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) ThrowInput(name, "png", "zlib init failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  zs.avail_in = static_cast<uInt>(compressed.size());
  std::string out;
  char buffer[65536];
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = reinterpret_cast<Bytef*>(buffer);
    zs.avail_out = sizeof(buffer);
    rc = inflate(&zs, Z_NO_FLUSH);
    out.append(buffer, sizeof(buffer) - zs.avail_out);
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) ThrowInput(name, "png", "corrupt zlib stream");
  return out;
}

}  // namespace safevln
