#include "safevln/safety/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safevln/core/error.h"
#include "safevln/core/math.h"
#include "safevln/core/rng.h"
#include "safevln/safety/safe_waypoints.h"

namespace safevln {
namespace {

Heatmap RandomSoftmaxLike(uint64_t seed) {
  Rng rng(seed);
  Heatmap h;
  double sum = 0.0;
  for (float& v : h.data) {
    v = static_cast<float>(std::exp(3.0 * rng.Uniform()));
    sum += v;
  }
  for (float& v : h.data) v = static_cast<float>(v / sum);
  return h;
}

TEST(FuseHeatmap, SumsToOneMaskedCellsShrinkOthersGrow) {
  const Heatmap h = RandomSoftmaxLike(1);
  PolarGrid m;
  Rng rng(2);
  for (float& v : m.data) v = rng.Bernoulli(0.3) ? -1.0f : 0.0f;
  const float delta = 1e-4f;
  const Heatmap f = FuseHeatmap(h, m, delta);
  EXPECT_NEAR(f.Sum(), 1.0f, 1e-5f);
  double norm = 0.0;
  for (int i = 0; i < PolarGrid::kSize; ++i) norm += std::max(0.0f, h.data[i] + delta * m.data[i]);
  for (int i = 0; i < PolarGrid::kSize; ++i) {
    const double expected = std::max(0.0f, h.data[i] + delta * m.data[i]) / norm;
    EXPECT_NEAR(f.data[i], expected, 1e-6 * expected + 1e-12) << i;
    if (m.data[i] < 0.0f) {
      EXPECT_LT(f.data[i], h.data[i]) << i;
    } else {
      EXPECT_GT(f.data[i], h.data[i]) << i;
    }
  }
}

TEST(FuseHeatmap, NegativesClampToZero) {
  Heatmap h;
  h.data.fill(0.5f / (PolarGrid::kSize - 1));
  h.at(7, 3) = 0.5e-4f;  // below delta
  h.at(8, 3) = 0.5f;
  PolarGrid m;
  m.at(7, 3) = -1.0f;
  const Heatmap f = FuseHeatmap(h, m);
  EXPECT_EQ(f.at(7, 3), 0.0f);
  EXPECT_NEAR(f.Sum(), 1.0f, 1e-5f);
  EXPECT_GT(f.at(8, 3), 0.5f);
}

TEST(FuseHeatmap, FallsBackToHWhenEverythingIsMaskedOrNothingRemains) {
  const Heatmap h = RandomSoftmaxLike(3);
  PolarGrid all;
  all.data.fill(-1.0f);
  EXPECT_EQ(FuseHeatmap(h, all).data, h.data);
  // Not all masked, but the only mass sits in masked cells below delta: the sum would be 0.
  Heatmap tiny;
  tiny.at(4, 4) = 5e-5f;
  PolarGrid one;
  one.at(4, 4) = -1.0f;
  EXPECT_EQ(FuseHeatmap(tiny, one).data, tiny.data);
}

Heatmap Peaks(std::initializer_list<std::tuple<int, int, float>> peaks, float base) {
  Heatmap h;
  h.data.fill(base);
  for (const auto& [a, d, v] : peaks) h.at(a, d) = v;
  return h;
}

std::vector<std::pair<int, int>> Bins(const std::vector<HeatmapPeak>& peaks) {
  std::vector<std::pair<int, int>> out;
  for (const HeatmapPeak& p : peaks) out.emplace_back(p.heading_bin, p.range_bin);
  return out;
}

using BinList = std::vector<std::pair<int, int>>;

TEST(HeatmapNms, NeighbourSuppressedAlsoAcrossTheWrapThroughThePaddedCopy) {
  // B is 4 rows from A: suppressed. C is 6 rows away: kept. Row 0 is picked through padded
  // row 1; its copy in padded row 121 survives that pick (the window is not circular), is
  // picked next, dropped as a wrap row, and suppresses rows 116..119 on the far side: the
  // row-118 peak 2 bins across the wrap is lost and the iteration is used up, so with K = 5
  // only four candidates come out and the (100, 4) peak is never reached.
  const Heatmap h = Peaks({{40, 6, 0.20f},
                           {44, 2, 0.15f},
                           {46, 9, 0.14f},
                           {0, 3, 0.12f},
                           {118, 5, 0.08f},
                           {80, 0, 0.07f},
                           {100, 4, 0.06f}},
                          1e-6f);
  const std::vector<HeatmapPeak> p = HeatmapNms(h);
  EXPECT_EQ(Bins(p), (BinList{{0, 3}, {40, 6}, {46, 9}, {80, 0}}));
  EXPECT_FLOAT_EQ(p[1].score, 0.20f);
  EXPECT_FLOAT_EQ(p[0].score, 0.12f);
  // Six predictions reach the next peak.
  NmsConfig six;
  six.max_predictions = 6;
  EXPECT_EQ(Bins(HeatmapNms(h, six)), (BinList{{0, 3}, {40, 6}, {46, 9}, {80, 0}, {100, 4}}));
}

TEST(HeatmapNms, PickInWrapRowIsDroppedAndCostsAnIteration) {
  // The maximum sits at row 119, whose copy in padded row 0 comes first: that pick is dropped
  // but suppresses rows 0..4 (killing the row-2 peak); the next iteration takes row 119 itself.
  const Heatmap h = Peaks({{119, 5, 0.3f}, {2, 4, 0.2f}, {60, 1, 0.1f}}, 1e-6f);
  NmsConfig c;
  c.max_predictions = 3;
  EXPECT_EQ(Bins(HeatmapNms(h, c)), (BinList{{60, 1}, {119, 5}}));
}

TEST(HeatmapNms, FractionalRowCentreOfTheReference) {
  // ix / 12 with true division puts the window centre at 40 + 6/12: rows 36..45 are
  // suppressed, so row 35 survives; with the symmetric window (35..45) it does not.
  const Heatmap h = Peaks({{40, 6, 0.2f}, {35, 6, 0.1f}, {45, 6, 0.05f}}, 0.0f);
  EXPECT_EQ(Bins(HeatmapNms(h)), (BinList{{35, 6}, {40, 6}}));
  NmsConfig sym;
  sym.reference_fractional_row = false;
  EXPECT_EQ(Bins(HeatmapNms(h, sym)), (BinList{{40, 6}}));
  // At range column 0 the centre is integral: rows 35..45 either way.
  const Heatmap h0 = Peaks({{40, 0, 0.2f}, {35, 0, 0.1f}}, 0.0f);
  EXPECT_EQ(Bins(HeatmapNms(h0)), (BinList{{40, 0}}));
}

TEST(HeatmapNms, CircularRangeWindowOfTheReference) {
  // min(|dx|, |dx + 12|) <= 7: a pick at column 11 suppresses every column of its rows, a pick
  // at column 0 only columns 0..7.
  EXPECT_EQ(Bins(HeatmapNms(Peaks({{60, 11, 0.2f}, {62, 0, 0.1f}}, 0.0f))), (BinList{{60, 11}}));
  EXPECT_EQ(Bins(HeatmapNms(Peaks({{80, 0, 0.2f}, {82, 10, 0.1f}, {81, 7, 0.05f}}, 0.0f))),
            (BinList{{80, 0}, {82, 10}}));
}

TEST(HeatmapNms, EmptyMapGivesNoCandidates) {
  EXPECT_TRUE(HeatmapNms(Heatmap{}).empty());
  NmsConfig c;
  c.max_predictions = -1;
  EXPECT_THROW(c.Validate(), ConfigError);
}

TEST(BinToPosition, ConventionAndRoundTrip) {
  EXPECT_FLOAT_EQ(HeadingBinToRelativeYaw(0), static_cast<float>(2 * kPi));
  EXPECT_FLOAT_EQ(HeadingBinToRelativeYaw(30), static_cast<float>(1.5 * kPi));  // right
  EXPECT_FLOAT_EQ(RangeBinToDistance(0), 0.25f);
  EXPECT_FLOAT_EQ(RangeBinToDistance(11), 3.0f);
  const Vec3f p0(1.0f, 0.2f, -3.0f);
  // Yaw 0 faces -z: row 0 is ahead, row 30 (90 deg clockwise) is +x.
  EXPECT_TRUE(CandidatePosition(p0, 0.0f, HeadingBinToRelativeYaw(0), 1.0f)
                  .isApprox(Vec3f(1.0f, 0.2f, -4.0f), 1e-5f));
  EXPECT_TRUE(CandidatePosition(p0, 0.0f, HeadingBinToRelativeYaw(30), 1.0f)
                  .isApprox(Vec3f(2.0f, 0.2f, -3.0f), 1e-5f));
  for (float yaw : {0.0f, 0.7f, -2.0f, 3.1f}) {
    for (int a : {0, 1, 30, 59, 90, 119}) {
      for (int d : {0, 5, 11}) {
        const Vec3f c =
            CandidatePosition(p0, yaw, HeadingBinToRelativeYaw(a), RangeBinToDistance(d));
        EXPECT_FLOAT_EQ(c.y(), p0.y());
        const float dist = std::hypot(c.x() - p0.x(), c.z() - p0.z());
        EXPECT_EQ(static_cast<int>(std::lround(dist / 0.25f)) - 1, d);
        // The candidate lies in world direction yaw + rel; back to a clockwise row.
        const double rel = WrapAngle2Pi(YawTowards(p0, c) - yaw);
        const int row = static_cast<int>(std::lround((2 * kPi - rel) / (2 * kPi / 120))) % 120;
        EXPECT_EQ(row, a) << "yaw " << yaw << " a " << a << " d " << d;
      }
    }
  }
}

TEST(ExtractCandidates, PeaksBecomeWorldWaypoints) {
  const Heatmap h = Peaks({{0, 7, 0.3f}, {30, 3, 0.2f}}, 0.0f);
  const Vec3f p0(0.0f, 0.0f, 0.0f);
  const auto cands = ExtractCandidates(h, p0, static_cast<float>(kPi / 2), NmsConfig{});
  ASSERT_EQ(cands.size(), 2u);
  // Facing -x: ahead (row 0, 2 m) is -x, right (row 30, 1 m) is -z.
  EXPECT_TRUE(cands[0].position.isApprox(Vec3f(-2.0f, 0.0f, 0.0f), 1e-5f));
  EXPECT_NEAR(cands[1].position.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(cands[1].position.z(), -1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(cands[0].distance_m, 2.0f);
  EXPECT_FLOAT_EQ(cands[1].score, 0.2f);
  EXPECT_EQ(cands[1].heading_bin, 30);
}

}  // namespace
}  // namespace safevln
