// Mean texture colours for material albedos. stb_image is linked from Debian's compiled libstb,
// so no STB_IMAGE_IMPLEMENTATION here.
#include <stb/stb_image.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "loader_internal.h"

namespace safevln::scene_internal {

float SrgbToLinear(uint8_t v) {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table[v];
}

bool MeanTexelColor(const uint8_t* pixels, int width, int height, int channels, Vec3f* mean) {
  if (pixels == nullptr || width <= 0 || height <= 0 || channels < 1 || channels > 4) return false;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  const size_t step = n > 65536 ? n / 65536 : 1;
  double sum[3] = {0, 0, 0};
  size_t count = 0;
  for (size_t i = 0; i < n; i += step, ++count) {
    const uint8_t* p = pixels + i * channels;
    for (int c = 0; c < 3; ++c) sum[c] += SrgbToLinear(p[channels >= 3 ? c : 0]);
  }
  *mean = Vec3f(static_cast<float>(sum[0] / count), static_cast<float>(sum[1] / count),
                static_cast<float>(sum[2] / count));
  return true;
}

bool MeanColorOfEncodedImage(const uint8_t* bytes, size_t size, Vec3f* mean) {
  if (size == 0 || size > static_cast<size_t>(INT32_MAX)) return false;
  int w = 0, h = 0, comp = 0;
  uint8_t* pixels = stbi_load_from_memory(bytes, static_cast<int>(size), &w, &h, &comp, 3);
  if (pixels == nullptr) return false;
  const bool ok = MeanTexelColor(pixels, w, h, 3, mean);
  stbi_image_free(pixels);
  return ok;
}

bool MeanColorOfImageFile(const std::string& path, Vec3f* mean) {
  int w = 0, h = 0, comp = 0;
  uint8_t* pixels = stbi_load(path.c_str(), &w, &h, &comp, 3);
  if (pixels == nullptr) return false;
  const bool ok = MeanTexelColor(pixels, w, h, 3, mean);
  stbi_image_free(pixels);
  return ok;
}

}  // namespace safevln::scene_internal
