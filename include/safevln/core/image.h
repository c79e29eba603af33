// Row-major images (row 0 is the top) and PNG output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace safevln {

template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c = 1, T fill = T()) : width(w), height(h), channels(c),
        data(static_cast<size_t>(w) * h * c, fill) {}
  T& at(int x, int y, int c = 0) { return data[(static_cast<size_t>(y) * width + x) * channels + c]; }
  const T& at(int x, int y, int c = 0) const {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  bool empty() const { return data.empty(); }
};

using ImageF = Image<float>;
using ImageU8 = Image<uint8_t>;
using ImageI32 = Image<int32_t>;

// Writes an 8-bit grey/RGB/RGBA image as PNG atomically. Throws InputError on failure.
void WritePng(const std::string& path, const ImageU8& img);
// Reads a PNG/PGM/JPG as 8-bit with `channels` channels (0 = as stored). Throws InputError.
ImageU8 ReadImage8(const std::string& path, int channels = 0);

// Maps a scalar image in [lo, hi] to RGB with the turbo colour map; values <= 0 (misses) black.
ImageU8 ColorizeDepth(const ImageF& depth, float lo = 0.0f, float hi = 1.0f);
// Turbo colour map of t in [0, 1].
void TurboColor(float t, uint8_t rgb[3]);
// Distinct colour per integer label (label < 0 black); for semantic images.
ImageU8 ColorizeLabels(const ImageI32& labels);
// Places images side by side (same height); channels must match.
ImageU8 HStack(const std::vector<ImageU8>& images);

}  // namespace safevln
