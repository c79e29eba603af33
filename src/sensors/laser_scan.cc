#include "safevln/sensors/laser_scan.h"

#include <cmath>
#include <limits>

#include "safevln/core/error.h"

namespace safevln {

BeamKind ClassifyRange(float range, float range_min, float range_max) {
  if (std::isnan(range)) return BeamKind::kNoReturn;
  if (range < 0.0f || range < range_min) return BeamKind::kInvalid;  // also -inf
  if (range > range_max) return BeamKind::kNoReturn;                 // also +inf
  return BeamKind::kHit;
}

void LaserNoiseConfig::Validate() const {
  if (!(range_sigma_m >= 0.0f) || !std::isfinite(range_sigma_m)) {
    throw ConfigError("range_sigma_m", "expected a finite value >= 0");
  }
  if (!(dropout_prob >= 0.0f && dropout_prob <= 1.0f)) {
    throw ConfigError("dropout_prob", "expected a probability in [0, 1]");
  }
}

void ApplyLaserNoise(const LaserNoiseConfig& config, Rng& rng, LaserScan* scan) {
  config.Validate();
  for (size_t i = 0; i < scan->ranges.size(); ++i) {
    const bool drop = rng.Bernoulli(config.dropout_prob);
    const double noise = rng.Normal() * config.range_sigma_m;
    if (ClassifyBeam(*scan, i) != BeamKind::kHit) continue;
    float& r = scan->ranges[i];
    if (drop) {
      r = std::numeric_limits<float>::infinity();
    } else {
      r = std::fmax(scan->range_min, static_cast<float>(r + noise));
    }
  }
}

}  // namespace safevln
