// The Safe-VLN occupancy mask M on the waypoint heatmap grid (PolarGrid: row a = heading
// a * 3 deg clockwise, column d = range (d + 1) * 0.25 m):
//   M(a, d) = -1 when the cell lies at or beyond the range measured at that heading, i.e.
//   (d + 1) * 0.25 >= r(a), else 0,
// where r(a) is the nearest hit among the beams of the 3 deg bin a. Scan angles are CCW, bin
// rows are clockwise: a beam at CCW angle phi falls into the row of clockwise angle -phi.
// Bins whose beams are all "no return" are free (r = inf). Bins without any valid beam (e.g.
// behind a 180 deg real scanner) are not masked: no measurement, no evidence of an obstacle.
//
// Deliberate extension (off by default, clearance_m = 0 is the paper's mask): a configuration-
// space mask also marks a cell occupied when its centre lies closer than clearance_m to any hit
// point of the scan (every beam, not only each row's nearest), so a waypoint where the agent's
// body (radius 0.1 m in Habitat) would touch the wall, or that sits in the 0.25 m gap just in
// front of it, counts as occupied too.
#pragma once

#include <array>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/sensors/laser_scan.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

struct MaskConfig {
  // Yaw of the sensor heading relative to the agent heading, CCW positive.
  float sensor_yaw_offset_rad = 0.0f;
  // Cells whose centre is closer than this to a hit point are occupied too (0 = paper).
  float clearance_m = 0.0f;
  // A heading row's range: its nearest hit (the paper), or the median of its valid beams, a
  // beam without a hit counting as beyond the range (the authors' released code:
  // references.md section 12).
  enum class RowRange { kNearest, kMedian };
  RowRange row_range = RowRange::kNearest;
  // Rows without a valid beam: free (the paper) or occupied along their whole length (the
  // released code).
  bool block_unseen_rows = false;
};

struct HeadingRanges {
  // Nearest hit per heading row (+inf when the row's beams saw nothing).
  std::array<float, PolarGrid::kNumHeadings> range;
  // False when no valid beam fell into the row.
  std::array<bool, PolarGrid::kNumHeadings> covered;
  // Every hit of the scan in the agent frame (x forward, y left, metres): what the
  // configuration-space mask keeps its clearance from.
  std::vector<Vec2f> hits;
};

// Centre of heatmap cell (row a, column d) in the agent frame (x forward, y left, metres).
Vec2f CellCentre(int heading_row, int range_column);

// `with_hits` = false leaves HeadingRanges::hits empty: the paper's mask (clearance 0) runs
// every decision step and needs only the per-row ranges.
HeadingRanges BinScanByHeading(const LaserScan& scan, const MaskConfig& config = {},
                               bool with_hits = true);
PolarGrid MaskFromHeadingRanges(const HeadingRanges& ranges, float clearance_m = 0.0f,
                                bool block_unseen_rows = false);
PolarGrid OccupancyMask(const LaserScan& scan, const MaskConfig& config = {});

// M = norm(M_2D + M_3D). Masks are binary occupancy, so norm must keep that meaning:
//   kClamp (default): clamp the sum to [-1, 0] = union of occupied cells; a cell occupied for
//     either sensor is occupied.
//   kMaxAbs: divide by the largest magnitude (cells seen by only one sensor get -0.5 when some
//     cell is seen by both). Offered for experiments; it makes a cell's value depend on other
//     cells, which a binary occupancy mask should not.
enum class MaskNorm { kClamp, kMaxAbs };
PolarGrid FuseMasks(const PolarGrid& a, const PolarGrid& b, MaskNorm norm = MaskNorm::kClamp);

// p_o of one mask: -sum(M) / dim(M), in [0, 1] for masks with values in [-1, 0].
float OccupiedProportion(const PolarGrid& mask);

// Episode p_o = mean over steps of the per-step p_o (0 for an empty episode).
class OccupiedProportionMeter {
 public:
  void Add(const PolarGrid& mask);
  double Mean() const { return steps_ == 0 ? 0.0 : sum_ / steps_; }
  int steps() const { return steps_; }

 private:
  double sum_ = 0.0;
  int steps_ = 0;
};

}  // namespace safevln
