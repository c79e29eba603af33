// A planar range scan, shaped like ROS sensor_msgs/LaserScan, used for both the simulated LiDAR
// (from depth) and real logs (CARMEN).
//
// Beam i points at angle_min + i * angle_increment, counter-clockwise from the sensor heading
// (radians). How a range value is read (ClassifyBeam):
//   - NaN, +inf or > range_max: no return -> free space up to range_max (kNoReturn);
//   - negative, -inf or < range_min: invalid -> the beam is ignored (kInvalid); file readers
//     reject negative ranges with an InputError instead;
//   - otherwise a hit at that range (kHit).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "safevln/core/rng.h"

namespace safevln {

struct LaserScan {
  float angle_min = 0.0f;        // rad, CCW from the sensor heading
  float angle_increment = 0.0f;  // rad between consecutive beams
  std::vector<float> ranges;     // metres
  float range_min = 0.0f;
  float range_max = 0.0f;
  std::optional<double> time;  // seconds, when known

  double AngleOf(size_t i) const {
    return static_cast<double>(angle_min) + static_cast<double>(i) * angle_increment;
  }
};

enum class BeamKind { kHit, kNoReturn, kInvalid };

BeamKind ClassifyRange(float range, float range_min, float range_max);
inline BeamKind ClassifyBeam(const LaserScan& scan, size_t i) {
  return ClassifyRange(scan.ranges[i], scan.range_min, scan.range_max);
}

// Range noise of a real LiDAR, for robustness experiments.
struct LaserNoiseConfig {
  float range_sigma_m = 0.0f;  // Gaussian noise added to every hit
  float dropout_prob = 0.0f;   // probability that a hit becomes "no return"
  void Validate() const;       // throws ConfigError
};

// Perturbs the hits of `scan` in place. One Bernoulli and one Normal draw are made for every
// beam whatever its content, so the random stream does not depend on what the scan saw. Noisy hits are clamped to range_min;
// dropped beams become +inf (no return). Non-hits are left unchanged.
void ApplyLaserNoise(const LaserNoiseConfig& config, Rng& rng, LaserScan* scan);

}  // namespace safevln
