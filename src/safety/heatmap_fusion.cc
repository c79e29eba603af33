#include <algorithm>

#include "safevln/safety/heatmap.h"

namespace safevln {

Heatmap FuseHeatmap(const Heatmap& h, const PolarGrid& mask, float delta) {
  const bool all_masked =
      std::all_of(mask.data.begin(), mask.data.end(), [](float m) { return m < 0.0f; });
  if (all_masked) return h;
  Heatmap out;
  double sum = 0.0;
  for (int i = 0; i < PolarGrid::kSize; ++i) {
    out.data[i] = std::max(0.0f, h.data[i] + delta * mask.data[i]);
    sum += out.data[i];
  }
  if (!(sum > 0.0)) return h;
  const float inv = static_cast<float>(1.0 / sum);
  for (float& v : out.data) v *= inv;
  return out;
}

}  // namespace safevln
