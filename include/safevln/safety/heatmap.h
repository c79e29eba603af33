// Waypoint heatmap operations of Safe-VLN on the CWP / ETPNav grid (PolarGrid: 120 headings of
// 3 deg clockwise x 12 ranges of 0.25 m): occupancy-mask fusion, NMS, and bin -> metric pose.
#pragma once

#include <vector>

#include "safevln/core/math.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

// A probability map over the grid (the predictor's softmax output; sums to 1).
using Heatmap = PolarGrid;

// H* = norm(H + delta * M): negatives are clamped to 0, then the map is divided by its sum.
// Falls back to H unchanged when every cell is masked (the mask expresses no preference) or
// when nothing positive is left to normalise.
Heatmap FuseHeatmap(const Heatmap& h, const PolarGrid& mask, float delta = 1e-4f);

struct NmsConfig {
  int max_predictions = 5;
  // Window of ETPNav's nms(..., sigma=(7.0, 5.0)): sigma[0] = 7 is on the RANGE axis, with
  // the reference's circular distance min(|dx|, |dx + 12|) (so a pick at range column 11
  // suppresses every column, one at column 0 only columns 0..7); sigma[1] = 5 on the heading
  // axis, not circular beyond the one padded wrap row at each end.
  float range_window = 7.0f;
  float heading_window = 5.0f;
  // ETPNav computes the pick's row as ix / 12 with true division (PyTorch >= 1.7), so the
  // window centre lies col / 12 rows below the picked row: rows a-4 .. a+5 are suppressed
  // for picks at range column > 0 (a-5 .. a+5 at column 0). False = integer row, symmetric
  // a-5 .. a+5.
  bool reference_fractional_row = true;
  void Validate() const;  // throws ConfigError
};

struct HeatmapPeak {
  int heading_bin = 0;
  int range_bin = 0;
  float score = 0.0f;  // the heatmap value at the pick
};

// Greedy NMS as in CWP / ETPNav: pad one wrap row at each end of the heading axis (row 119
// before row 0, row 0 after row 119), then max_predictions times take the maximum of the
// not-yet-suppressed map (first index on ties) and zero its window; picks in a wrap row are
// dropped, so at most max_predictions peaks are returned. Unlike the reference, the loop stops
// when no positive value remains (the reference would then return arbitrary zero cells; this
// cannot happen on a softmax output). Peaks come in the reference's output order (ascending
// heading bin, then range bin), not by score.
std::vector<HeatmapPeak> HeatmapNms(const Heatmap& h, const NmsConfig& config = {});

// Relative heading (CCW) of heading row a, as the reference computes it: 2 pi - a 2 pi / 120
// (so row 0 gives 2 pi, the agent heading).
float HeadingBinToRelativeYaw(int heading_bin);
// Distance of range column d: (d + 1) * 0.25 m.
float RangeBinToDistance(int range_bin);
// World position of a candidate at relative heading `rel_yaw_rad` (CCW) and distance from an
// agent at `agent_pos` with yaw `agent_yaw_rad`: x = x0 - d sin(yaw + th),
// z = z0 - d cos(yaw + th), y unchanged.
Vec3f CandidatePosition(const Vec3f& agent_pos, float agent_yaw_rad, float rel_yaw_rad,
                        float distance_m);

struct WaypointCandidate {
  int heading_bin = 0;
  int range_bin = 0;
  float rel_heading_rad = 0.0f;  // CCW, (0, 2 pi]
  float distance_m = 0.0f;
  Vec3f position = Vec3f::Zero();  // world frame
  float score = 0.0f;
};

}  // namespace safevln
