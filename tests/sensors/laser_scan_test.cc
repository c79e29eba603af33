#include "safevln/sensors/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "safevln/core/error.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(ClassifyRange, DocumentedHandlingOfSpecialValues) {
  EXPECT_EQ(ClassifyRange(1.0f, 0.1f, 3.0f), BeamKind::kHit);
  EXPECT_EQ(ClassifyRange(3.0f, 0.1f, 3.0f), BeamKind::kHit);
  EXPECT_EQ(ClassifyRange(0.1f, 0.1f, 3.0f), BeamKind::kHit);
  EXPECT_EQ(ClassifyRange(std::nanf(""), 0.1f, 3.0f), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyRange(kInf, 0.1f, 3.0f), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyRange(3.01f, 0.1f, 3.0f), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyRange(-kInf, 0.1f, 3.0f), BeamKind::kInvalid);
  EXPECT_EQ(ClassifyRange(-0.5f, 0.0f, 3.0f), BeamKind::kInvalid);
  EXPECT_EQ(ClassifyRange(0.05f, 0.1f, 3.0f), BeamKind::kInvalid);
}

LaserScan Ramp(int n) {
  LaserScan s;
  s.range_min = 0.1f;
  s.range_max = 100.0f;  // every beam of the ramp is a hit
  for (int i = 0; i < n; ++i) s.ranges.push_back(1.0f + 0.001f * i);
  return s;
}

TEST(ApplyLaserNoise, SameSeedSameScanAndGaussianMoments) {
  LaserNoiseConfig c;
  c.range_sigma_m = 0.02f;
  LaserScan a = Ramp(20000), b = Ramp(20000);
  const LaserScan clean = Ramp(20000);
  Rng ra(5), rb(5);
  ApplyLaserNoise(c, ra, &a);
  ApplyLaserNoise(c, rb, &b);
  EXPECT_EQ(a.ranges, b.ranges);
  double sum = 0.0, sq = 0.0;
  for (size_t i = 0; i < a.ranges.size(); ++i) {
    const double e = a.ranges[i] - clean.ranges[i];
    sum += e;
    sq += e * e;
  }
  const double n = static_cast<double>(a.ranges.size());
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sq / n), 0.02, 0.001);
}

TEST(ApplyLaserNoise, DropoutTurnsHitsIntoNoReturnsOnly) {
  LaserNoiseConfig c;
  c.dropout_prob = 0.3f;
  LaserScan s = Ramp(10000);
  s.ranges[0] = std::nanf("");
  s.ranges[1] = -1.0f;
  Rng rng(9);
  ApplyLaserNoise(c, rng, &s);
  EXPECT_TRUE(std::isnan(s.ranges[0]));
  EXPECT_EQ(s.ranges[1], -1.0f);
  int dropped = 0;
  for (size_t i = 2; i < s.ranges.size(); ++i) {
    if (std::isinf(s.ranges[i])) {
      ++dropped;
    } else {
      EXPECT_FLOAT_EQ(s.ranges[i], 1.0f + 0.001f * i);  // no sigma: untouched
    }
  }
  EXPECT_NEAR(dropped / 9998.0, 0.3, 0.02);
  c.dropout_prob = 1.5f;
  EXPECT_THROW(ApplyLaserNoise(c, rng, &s), ConfigError);
}

TEST(ApplyLaserNoise, NoisyHitsNeverGoBelowRangeMin) {
  LaserNoiseConfig c;
  c.range_sigma_m = 1.0f;
  LaserScan s;
  s.range_min = 0.1f;
  s.range_max = 100.0f;
  s.ranges.assign(1000, 0.2f);
  Rng rng(3);
  ApplyLaserNoise(c, rng, &s);
  for (float r : s.ranges) EXPECT_GE(r, 0.1f);
}

}  // namespace
}  // namespace safevln
