#include <algorithm>
#include <array>
#include <cmath>

#include "safevln/core/error.h"
#include "safevln/safety/heatmap.h"

namespace safevln {
namespace {

constexpr int kRows = PolarGrid::kNumHeadings;
constexpr int kCols = PolarGrid::kNumRanges;
constexpr int kPaddedRows = kRows + 2;

using PaddedMap = std::array<float, kPaddedRows * kCols>;

PaddedMap PadWrapRows(const Heatmap& h) {
  PaddedMap p;
  std::copy_n(&h.data[(kRows - 1) * kCols], kCols, p.begin());
  std::copy(h.data.begin(), h.data.end(), p.begin() + kCols);
  std::copy_n(h.data.begin(), kCols, p.begin() + (kRows + 1) * kCols);
  return p;
}

// Zeroes the reference's rectangular window around padded cell (row, col).
void Suppress(const NmsConfig& c, int row, int col, PaddedMap* map) {
  const double centre = c.reference_fractional_row ? row + static_cast<double>(col) / kCols : row;
  for (int y = 0; y < kPaddedRows; ++y) {
    if (std::fabs(y - centre) > c.heading_window) continue;
    for (int x = 0; x < kCols; ++x) {
      const int dx = x - col;
      const int circular = std::min(std::abs(dx), std::abs(dx + kCols));
      if (circular <= c.range_window) (*map)[y * kCols + x] = 0.0f;
    }
  }
}

}  // namespace

void NmsConfig::Validate() const {
  if (max_predictions < 0) throw ConfigError("max_predictions", "expected >= 0");
  if (!(range_window >= 0.0f)) throw ConfigError("range_window", "expected >= 0");
  if (!(heading_window >= 0.0f)) throw ConfigError("heading_window", "expected >= 0");
}

std::vector<HeatmapPeak> HeatmapNms(const Heatmap& h, const NmsConfig& config) {
  config.Validate();
  PaddedMap supp = PadWrapRows(h);
  std::vector<HeatmapPeak> peaks;
  for (int k = 0; k < config.max_predictions; ++k) {
    const auto it = std::max_element(supp.begin(), supp.end());  // first maximum on ties
    if (!(*it > 0.0f)) break;
    const int ix = static_cast<int>(it - supp.begin());
    const int row = ix / kCols, col = ix % kCols;
    const float score = *it;
    Suppress(config, row, col, &supp);
    if (row == 0 || row == kPaddedRows - 1) continue;  // a wrap row: dropped
    peaks.push_back({row - 1, col, score});
  }
  std::sort(peaks.begin(), peaks.end(), [](const HeatmapPeak& a, const HeatmapPeak& b) {
    return a.heading_bin != b.heading_bin ? a.heading_bin < b.heading_bin
                                          : a.range_bin < b.range_bin;
  });
  return peaks;
}

float HeadingBinToRelativeYaw(int heading_bin) {
  return static_cast<float>(2.0 * kPi - heading_bin * 2.0 * kPi / kRows);
}

float RangeBinToDistance(int range_bin) { return PolarGrid::RangeOfColumn(range_bin); }

Vec3f CandidatePosition(const Vec3f& agent_pos, float agent_yaw_rad, float rel_yaw_rad,
                        float distance_m) {
  const float t = agent_yaw_rad + rel_yaw_rad;
  return Vec3f(agent_pos.x() - distance_m * std::sin(t), agent_pos.y(),
               agent_pos.z() - distance_m * std::cos(t));
}

}  // namespace safevln
