#include "safevln/core/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {
void AppendToString(void* ctx, void* data, int size) {
  static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size);
}
}  // namespace

void WritePng(const std::string& path, const ImageU8& img) {
  SAFEVLN_CHECK(img.width > 0 && img.height > 0);
  std::string bytes;
  if (!stbi_write_png_to_func(&AppendToString, &bytes, img.width, img.height, img.channels,
                              img.data.data(), img.width * img.channels)) {
    ThrowInput(path, "png", "encoding failed");
  }
  WriteFileAtomic(path, bytes);
}

// No format stb reads packs more pixels into one byte than this (deflate stays below 1032:1,
// GIF's LZW below about 2730:1); a header that claims more lies, and decoding it would fill
// gigabytes from a few bytes (a fuzzer found a 20-byte TGA header asking for 64 M pixels).
constexpr double kMaxPixelsPerByte = 4096;

ImageU8 ReadImage8(const std::string& path, int channels) {
  const std::string bytes = ReadFileBytes(path);
  int w = 0, h = 0, c = 0;
  if (stbi_info_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                            static_cast<int>(bytes.size()), &w, &h, &c) &&
      static_cast<double>(w) * h > kMaxPixelsPerByte * static_cast<double>(bytes.size())) {
    ThrowInput(path, "image",
               std::to_string(w) + " x " + std::to_string(h) + " pixels cannot be stored in " +
                   std::to_string(bytes.size()) + " bytes (a damaged or truncated header)");
  }
  unsigned char* pixels =
      stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                            static_cast<int>(bytes.size()), &w, &h, &c, channels);
  if (!pixels) ThrowInput(path, "image", std::string("cannot decode: ") + stbi_failure_reason());
  ImageU8 img(w, h, channels ? channels : c);
  std::copy(pixels, pixels + img.data.size(), img.data.begin());
  stbi_image_free(pixels);
  return img;
}

void TurboColor(float t, uint8_t rgb[3]) {
  // Polynomial approximation of Google's turbo colour map.
  t = std::clamp(t, 0.0f, 1.0f);
  const float r =
      0.13572138f +
      t * (4.61539260f +
           t * (-42.66032258f + t * (132.13108234f + t * (-152.94239396f + t * 59.28637943f))));
  const float g =
      0.09140261f +
      t * (2.19418839f +
           t * (4.84296658f + t * (-14.18503333f + t * (4.27729857f + t * 2.82956604f))));
  const float b =
      0.10667330f +
      t * (12.64194608f +
           t * (-60.58204836f + t * (110.36276771f + t * (-89.90310912f + t * 27.34824973f))));
  rgb[0] = static_cast<uint8_t>(std::clamp(r, 0.0f, 1.0f) * 255.0f + 0.5f);
  rgb[1] = static_cast<uint8_t>(std::clamp(g, 0.0f, 1.0f) * 255.0f + 0.5f);
  rgb[2] = static_cast<uint8_t>(std::clamp(b, 0.0f, 1.0f) * 255.0f + 0.5f);
}

ImageU8 ColorizeDepth(const ImageF& depth, float lo, float hi) {
  ImageU8 out(depth.width, depth.height, 3);
  const float span = hi > lo ? hi - lo : 1.0f;
  for (int y = 0; y < depth.height; ++y) {
    for (int x = 0; x < depth.width; ++x) {
      const float v = depth.at(x, y);
      uint8_t* px = &out.at(x, y);
      if (!(v > 0.0f)) {
        px[0] = px[1] = px[2] = 0;
      } else {
        TurboColor((v - lo) / span, px);
      }
    }
  }
  return out;
}

ImageU8 ColorizeLabels(const ImageI32& labels) {
  ImageU8 out(labels.width, labels.height, 3);
  for (size_t i = 0; i < labels.data.size(); ++i) {
    const int32_t l = labels.data[i];
    if (l < 0) continue;
    uint32_t h = static_cast<uint32_t>(l) * 2654435761u + 0x9e3779b9u;
    h ^= h >> 15;
    out.data[3 * i + 0] = static_cast<uint8_t>(64 + (h & 0xbf));
    out.data[3 * i + 1] = static_cast<uint8_t>(64 + ((h >> 8) & 0xbf));
    out.data[3 * i + 2] = static_cast<uint8_t>(64 + ((h >> 16) & 0xbf));
  }
  return out;
}

ImageU8 HStack(const std::vector<ImageU8>& images) {
  SAFEVLN_CHECK(!images.empty());
  int w = 0;
  const int h = images[0].height, c = images[0].channels;
  for (const auto& im : images) {
    SAFEVLN_CHECK(im.height == h && im.channels == c);
    w += im.width;
  }
  ImageU8 out(w, h, c);
  int x0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < h; ++y) {
      std::copy_n(&im.at(0, y), im.width * c, &out.at(x0, y));
    }
    x0 += im.width;
  }
  return out;
}

}  // namespace safevln
