// Pictures for the waypoint experiments: a line plot with axes, ticks and labels (the delta
// sweep), and the paper-style heatmap illustration H | M | H* with candidates and targets.
// Both are drawn on a Canvas, so they can be written as PNG or SVG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "safevln/core/canvas.h"
#include "safevln/core/ticks.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/safety/heatmap.h"

namespace safevln {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  uint8_t rgb[3] = {31, 119, 180};
};

struct LinePlotConfig {
  std::string title, x_label, y_label;
  bool log_x = false;  // x > 0; ticks at every power of ten from below the data to above it
  int width = 720, height = 440;
};

// A line plot with markers, axes, ticks (decades on a log axis, round values otherwise), every
// tick labelled, axis labels, a title and a legend, in the config.width x config.height
// rectangle at (x0, y0) of `canvas`.
void DrawLinePlot(Canvas& canvas, int x0, int y0, const LinePlotConfig& config,
                  const std::vector<PlotSeries>& series);

struct HeatmapFigureText {
  double delta = 0;       // mask weight of H* = norm(H + delta M)
  std::string mask_name;  // e.g. "2d@1.0" ("" = no mask)
};

// Three top-down polar panels (agent heading up, clockwise = clockwise on screen, 3 m radius):
// the predicted heatmap H, the occupancy mask M (occupied cells, M = -1, dark) and the fused H*,
// with range rings labelled in metres, colour bars with values (H and H*: turbo over
// sqrt(value / max), ticks at the values), the NMS candidates (filled discs) and the
// ground-truth targets (rings) on H and H*, and a legend that names delta.
Canvas DrawHeatmapFigure(const Heatmap& h, const PolarGrid& mask, const Heatmap& fused,
                         const std::vector<WaypointCandidate>& candidates,
                         const std::vector<PolarTarget>& targets, const HeatmapFigureText& text,
                         int radius_px = 150);

}  // namespace safevln
