// Pictures for the waypoint experiments: a line plot with axes, ticks and labels (the delta
// sweep), and the paper-style heatmap illustration H | M | H* with candidates and targets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "safevln/agent/heatmap.h"
#include "safevln/core/image.h"
#include "safevln/nn/waypoint_data.h"

namespace safevln {

// Text with stb_easy_font (about 6 x 12 px per character at scale 1); (x, y) is the top-left.
void DrawText(ImageU8& img, int x, int y, const std::string& text, const uint8_t rgb[3],
              int scale = 1);
int TextWidth(const std::string& text, int scale = 1);

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  uint8_t rgb[3] = {31, 119, 180};
};

struct LinePlotConfig {
  std::string title, x_label, y_label;
  bool log_x = false;
  int width = 720, height = 440;
};

// RGB line plot with markers, axes, ticks (decades on a log axis), tick labels, axis labels,
// a title and a legend.
ImageU8 DrawLinePlot(const LinePlotConfig& config, const std::vector<PlotSeries>& series);

// Three top-down polar panels (agent heading up, clockwise = clockwise on screen, 3 m radius):
// the predicted heatmap H, the occupancy mask M (occupied cells dark) and the fused H*, with
// the NMS candidates (filled discs) and the ground-truth targets (rings) on H and H*.
ImageU8 DrawHeatmapFigure(const Heatmap& h, const PolarGrid& mask, const Heatmap& fused,
                          const std::vector<WaypointCandidate>& candidates,
                          const std::vector<PolarTarget>& targets, int radius_px = 150);

}  // namespace safevln
