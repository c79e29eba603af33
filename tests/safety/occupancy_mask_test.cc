#include "safevln/safety/occupancy_mask.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "safevln/core/math.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kDeg = kPi / 180.0;

LaserScan FullScan(float fill) {
  LaserScan s;
  s.angle_min = 0.0f;
  s.angle_increment = static_cast<float>(0.25 * kDeg);
  s.ranges.assign(1440, fill);
  s.range_min = 0.0f;
  s.range_max = 3.0f;
  return s;
}

int FirstOccupied(const PolarGrid& m, int row) {
  for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
    if (m.at(row, d) != 0.0f) return d;
  }
  return PolarGrid::kNumRanges;
}

TEST(OccupancyMask, CellOccupiedExactlyWhenAtOrBeyondRange) {
  // Row 0 only: cell d is occupied iff (d + 1) * 0.25 >= r.
  for (float r : {0.1f, 0.25f, 0.26f, 1.0f, 1.6f, 2.99f, 3.0f}) {
    LaserScan s = FullScan(kInf);
    s.ranges[0] = r;
    const PolarGrid m = OccupancyMask(s);
    for (int d = 0; d < 12; ++d) {
      EXPECT_EQ(m.at(0, d), (d + 1) * 0.25f >= r ? -1.0f : 0.0f) << "r " << r << " d " << d;
    }
    for (int a = 1; a < 120; ++a) EXPECT_EQ(FirstOccupied(m, a), 12) << a;
  }
}

// Distance from the centre of cell (a, d) to the hit of row 0 at range r (law of cosines).
double CellToHit(int a, int d, double r) {
  const double rho = PolarGrid::RangeOfColumn(d), t = a * PolarGrid::kHeadingBinRad;
  return std::sqrt(rho * rho + r * r - 2.0 * rho * r * std::cos(t));
}

TEST(OccupancyMask, ClearanceMarksExactlyTheCellsNearAHit) {
  // One pole 2.0 m straight ahead (row 0). With clearance c the cells whose centre is within c
  // of the hit are occupied as well, on row 0 and on the neighbouring rows, and nothing else.
  LaserScan s = FullScan(kInf);
  s.ranges[0] = 2.0f;
  for (float c : {0.05f, 0.1f, 0.3f, 0.6f}) {
    MaskConfig mc;
    mc.clearance_m = c;
    const PolarGrid m = OccupancyMask(s, mc);
    int extra = 0;
    for (int a = 0; a < 120; ++a) {
      for (int d = 0; d < 12; ++d) {
        const bool beyond = a == 0 && PolarGrid::RangeOfColumn(d) >= 2.0f;
        const bool near = CellToHit(a, d, 2.0) < c;
        EXPECT_EQ(m.at(a, d), beyond || near ? -1.0f : 0.0f)
            << "c " << c << " a " << a << " d " << d;
        extra += !beyond && near;
      }
    }
    // 0.05 m reaches no other cell centre (the nearest is 0.25 m away on row 0).
    if (c == 0.05f) {
      EXPECT_EQ(extra, 0);
    }
    if (c == 0.3f) {
      EXPECT_GT(extra, 2);
    }  // 1.75 m on row 0 and 2.0 m on rows 1, 2, 118, 119
  }
}

// A row's far hit matters too: row 0 sees a post at 1.0 m and, in another of its 12 beams, a
// wall at 3.0 m. The 3.0 m cells of the neighbouring rows lie 0.14-0.17 m from that wall and 2 m
// from row 0's nearest hit, so only a mask that keeps clear of every hit marks them.
TEST(OccupancyMask, ClearanceKeepsClearOfEveryHitNotOnlyTheNearestPerRow) {
  LaserScan s = FullScan(kInf);
  s.range_max = 10.0f;
  s.ranges[0] = 1.0f;
  s.ranges[1] = 3.0f;  // 0.25 deg further CCW, still row 0
  MaskConfig mc;
  mc.clearance_m = 0.25f;
  const PolarGrid m = OccupancyMask(s, mc);
  const Vec2f far_hit(3.0f * std::cos(0.25 * kDeg), 3.0f * std::sin(0.25 * kDeg));
  const Vec2f near_hit(1.0f, 0.0f);
  constexpr int kCol3m = 11;  // (11 + 1) * 0.25 m
  for (int row = 1; row < PolarGrid::kNumHeadings; ++row) {
    const Vec2f cell = CellCentre(row, kCol3m);
    const bool near_far_hit = (cell - far_hit).norm() < 0.25f;
    EXPECT_EQ(m.at(row, kCol3m), near_far_hit ? -1.0f : 0.0f) << row;
    if (row == 1 || row == 119) {
      EXPECT_TRUE(near_far_hit) << row;
      EXPECT_GT((cell - near_hit).norm(), 1.9f) << row;
    }
  }
  EXPECT_EQ(OccupancyMask(s).at(1, kCol3m), 0.0f);  // clearance 0: the paper's mask
}

TEST(OccupancyMask, ZeroClearanceIsThePapersMask) {
  LaserScan s = FullScan(1.3f);
  s.ranges[500] = 0.7f;
  // Clearance 0: exactly the paper's at-or-beyond rule on the binned ranges.
  const HeadingRanges hr = BinScanByHeading(s);
  const PolarGrid paper = OccupancyMask(s);
  for (int a = 0; a < 120; ++a) {
    for (int d = 0; d < 12; ++d) {
      EXPECT_EQ(paper.at(a, d), (d + 1) * 0.25f >= hr.range[a] ? -1.0f : 0.0f) << a << " " << d;
    }
  }
  MaskConfig mc;
  mc.clearance_m = 0.2f;
  const PolarGrid inflated = OccupancyMask(s, mc);
  const PolarGrid plain = OccupancyMask(s);
  for (int i = 0; i < PolarGrid::kSize; ++i) {
    if (plain.data[i] < 0.0f) {
      EXPECT_EQ(inflated.data[i], -1.0f) << i;  // a superset
    }
  }
  EXPECT_GT(OccupiedProportion(inflated), OccupiedProportion(plain));
}

TEST(OccupancyMask, CounterClockwiseBeamsLandInClockwiseRows) {
  // An obstacle 1.0 m to the LEFT (CCW +90 deg, beam 360) and 2.0 m at CCW +30 deg (beam 120):
  // clockwise rows 90 and 110. The mirrored rows (30, 10) stay free.
  LaserScan s = FullScan(kInf);
  s.ranges[360] = 1.0f;
  s.ranges[120] = 2.0f;
  const PolarGrid m = OccupancyMask(s);
  EXPECT_EQ(FirstOccupied(m, 90), 3);
  EXPECT_EQ(FirstOccupied(m, 110), 7);
  EXPECT_EQ(FirstOccupied(m, 30), 12);
  EXPECT_EQ(FirstOccupied(m, 10), 12);
  EXPECT_FLOAT_EQ(OccupiedProportion(m), (9.0f + 5.0f) / 1440.0f);
}

TEST(OccupancyMask, BinTakesNearestOfItsTwelveBeams) {
  // Row a covers clockwise [3a - 1.5, 3a + 1.5) deg = CCW beams -12a - 5 .. -12a + 6.
  LaserScan s = FullScan(2.9f);
  const HeadingRanges far = BinScanByHeading(s);
  for (int a = 0; a < 120; ++a) EXPECT_FLOAT_EQ(far.range[a], 2.9f);
  s.ranges[1440 - 12 * 7 + 5] = 0.6f;  // CCW beam -79 -> clockwise 19.75 deg: row 7
  s.ranges[1440 - 12 * 9 - 6] = 0.9f;  // CCW beam -114 -> clockwise 28.5 deg: row 10 (boundary)
  const HeadingRanges hr = BinScanByHeading(s);
  EXPECT_FLOAT_EQ(hr.range[7], 0.6f);
  EXPECT_FLOAT_EQ(hr.range[10], 0.9f);
  EXPECT_FLOAT_EQ(hr.range[9], 2.9f);
}

// The authors' released binning (references.md section 12): the median of a row's 12 beams,
// a beam without a return counting as beyond the range, and rows without a valid beam blocked.
TEST(OccupancyMask, ReleasedBinningTakesTheMedianAndBlocksUnseenRows) {
  MaskConfig released;
  released.row_range = MaskConfig::RowRange::kMedian;
  released.block_unseen_rows = true;
  LaserScan s = FullScan(kInf);  // no returns: every row free in both binnings
  EXPECT_FLOAT_EQ(OccupiedProportion(OccupancyMask(s, released)), 0.0f);
  // Row 0 holds CCW beams -5 .. +6: one stray return at 0.4 m masks it from 0.4 m with the
  // nearest-hit binning, not with the median of 12 (11 beams see nothing).
  s.ranges[0] = 0.4f;
  EXPECT_EQ(FirstOccupied(OccupancyMask(s), 0), 1);
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, released), 0), 12);
  // Row 30 (clockwise 90 deg = CCW beams -365 .. -354): 7 beams at 1.0 m, 5 without return;
  // the median of 12 is the mean of the 6th and 7th: 1.0 m.
  for (int k = 0; k < 7; ++k) s.ranges[1440 - 365 + k] = 1.0f;
  EXPECT_FLOAT_EQ(BinScanByHeading(s, released).range[30], 1.0f);
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, released), 30), 3);  // column 3 ends at 1.0 m
  // 6 of 12 at 1.0 m: the median's upper middle is "no return", so the row stays free.
  s.ranges[1440 - 365] = kInf;
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, released), 30), 12);
  // A row whose beams are all invalid is blocked from the agent outwards.
  for (int k = 0; k < 12; ++k) s.ranges[1440 - 125 + k] = -1.0f;  // invalid beams
  EXPECT_FALSE(BinScanByHeading(s, released).covered[10]);
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, released), 10), 0);
  EXPECT_EQ(FirstOccupied(OccupancyMask(s), 10), 12);  // the paper leaves it free
}

TEST(OccupancyMask, SensorYawOffsetRotatesRows) {
  LaserScan s = FullScan(kInf);
  s.ranges[0] = 1.0f;
  MaskConfig c;
  c.sensor_yaw_offset_rad = static_cast<float>(-30.0 * kDeg);  // sensor faces 30 deg right
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, c), 10), 3);
  EXPECT_EQ(FirstOccupied(OccupancyMask(s, c), 0), 12);
}

TEST(OccupancyMask, PartialScanLeavesUnseenHeadingsUnmasked) {
  // A 180 deg scanner (-90 .. +89 deg CCW, 1 deg) with every beam hitting at 0.2 m: the
  // front half is fully occupied, the back half (no beams) is not masked.
  LaserScan s;
  s.angle_min = static_cast<float>(-90.0 * kDeg);
  s.angle_increment = static_cast<float>(kDeg);
  s.ranges.assign(180, 0.2f);
  s.range_max = 80.0f;
  const HeadingRanges hr = BinScanByHeading(s);
  const PolarGrid m = MaskFromHeadingRanges(hr);
  for (int a = 0; a < 120; ++a) {
    const bool front = a <= 30 || a >= 90;
    EXPECT_EQ(hr.covered[a], front) << a;
    EXPECT_EQ(FirstOccupied(m, a), front ? 0 : 12) << a;
  }
  EXPECT_FLOAT_EQ(OccupiedProportion(m), 61.0f * 12.0f / 1440.0f);
}

TEST(OccupancyMask, NoReturnIsFreeAndInvalidIsIgnored) {
  LaserScan s = FullScan(std::numeric_limits<float>::quiet_NaN());
  s.range_min = 0.05f;
  s.ranges[0] = -1.0f;   // invalid: dropped
  s.ranges[1] = 0.01f;   // below range_min: dropped
  s.ranges[360] = 7.0f;  // beyond range_max: no return
  s.ranges[720] = kInf;
  const HeadingRanges hr = BinScanByHeading(s);
  EXPECT_TRUE(hr.covered[0]);  // the other beams of row 0 are NaN = no return
  for (int a = 0; a < 120; ++a) EXPECT_TRUE(std::isinf(hr.range[a])) << a;
  EXPECT_FLOAT_EQ(OccupiedProportion(MaskFromHeadingRanges(hr)), 0.0f);
  LaserScan only_invalid = FullScan(-1.0f);
  const HeadingRanges none = BinScanByHeading(only_invalid);
  for (bool c : none.covered) EXPECT_FALSE(c);
}

TEST(FuseMasks, ClampIsUnionAndMaxAbsHalvesSingles) {
  PolarGrid a, b;
  a.at(0, 11) = -1.0f;
  a.at(5, 3) = -1.0f;
  b.at(5, 3) = -1.0f;
  b.at(7, 0) = -1.0f;
  const PolarGrid u = FuseMasks(a, b);
  EXPECT_EQ(u.at(0, 11), -1.0f);
  EXPECT_EQ(u.at(5, 3), -1.0f);
  EXPECT_EQ(u.at(7, 0), -1.0f);
  EXPECT_FLOAT_EQ(u.Sum(), -3.0f);
  const PolarGrid n = FuseMasks(a, b, MaskNorm::kMaxAbs);
  EXPECT_FLOAT_EQ(n.at(5, 3), -1.0f);
  EXPECT_FLOAT_EQ(n.at(0, 11), -0.5f);
  for (float v : n.data) EXPECT_TRUE(v >= -1.0f && v <= 0.0f);
  EXPECT_FLOAT_EQ(FuseMasks(PolarGrid{}, PolarGrid{}, MaskNorm::kMaxAbs).Sum(), 0.0f);
}

TEST(OccupiedProportion, EpisodeMeanOfStepProportions) {
  PolarGrid full, half, none;
  full.data.fill(-1.0f);
  for (int a = 0; a < 60; ++a) {
    for (int d = 0; d < 12; ++d) half.at(a, d) = -1.0f;
  }
  EXPECT_FLOAT_EQ(OccupiedProportion(full), 1.0f);
  EXPECT_FLOAT_EQ(OccupiedProportion(half), 0.5f);
  OccupiedProportionMeter meter;
  EXPECT_EQ(meter.Mean(), 0.0);
  meter.Add(full);
  meter.Add(half);
  meter.Add(none);
  meter.Add(half);
  EXPECT_EQ(meter.steps(), 4);
  EXPECT_DOUBLE_EQ(meter.Mean(), 0.5);
}

}  // namespace
}  // namespace safevln
