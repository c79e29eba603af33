#include "safevln/eval/waypoint_figures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safevln {
namespace {

int NonWhite(const ImageU8& img) {
  int n = 0;
  for (size_t i = 0; i < img.data.size(); i += 3) {
    if (img.data[i] != 255 || img.data[i + 1] != 255 || img.data[i + 2] != 255) ++n;
  }
  return n;
}

TEST(Ticks, DecadesCoverTheDataEvenWhenFloatsMissThePower) {
  const std::vector<double> t = DecadeTicks(1e-6f, 1e-2f);  // float deltas: not exact powers
  ASSERT_EQ(t.size(), 5u);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(std::log10(t[i]), -6.0 + static_cast<double>(i), 1e-12);
  }
  EXPECT_EQ(TickLabel(t.front(), true), "1e-6");
  EXPECT_EQ(TickLabel(t.back(), true), "1e-2");
  EXPECT_EQ(DecadeTicks(2e-5, 3e-3).front(), 1e-5);
  EXPECT_NEAR(DecadeTicks(2e-5, 3e-3).back(), 1e-2, 1e-15);
}

TEST(Ticks, NiceTicksAreRoundStepsCoveringTheRange) {
  const std::vector<double> t = NiceTicks(3.32, 6.35);
  ASSERT_GE(t.size(), 3u);
  const double step = t[1] - t[0];
  EXPECT_TRUE(std::abs(step - 1.0) < 1e-9 || std::abs(step - 0.5) < 1e-9) << step;
  EXPECT_GE(t.front(), 3.32);
  EXPECT_LE(t.back(), 6.35);
  EXPECT_LE(t.front() - 3.32, step);
  EXPECT_LE(6.35 - t.back(), step);
  for (double v : t) EXPECT_NEAR(std::remainder(v, step), 0.0, 1e-9);
}

TEST(LinePlot, LogAxisLabelsEveryDecadeAndTheLegend) {
  PlotSeries s;
  s.label = "2d@1.0";
  s.x = {1e-6, 1e-4, 1e-2};
  s.y = {10, 5, 4};
  LinePlotConfig pc;
  pc.log_x = true;
  pc.title = "t";
  Canvas c(pc.width, pc.height);
  DrawLinePlot(c, 0, 0, pc, {s});
  EXPECT_GT(NonWhite(c.raster()), 1000);
  const std::string svg = c.Svg();
  for (const char* label : {">1e-6<", ">1e-5<", ">1e-4<", ">1e-3<", ">1e-2<", ">2d@1.0<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
}

TEST(HeatmapFigure, RingsColourBarsLegendAndDelta) {
  Heatmap h;
  h.at(0, 5) = 1.0f;
  const Canvas fig = DrawHeatmapFigure(h, PolarGrid{}, h, {}, {{0.0f, 1.5f}}, {1e-4, "2d@1.0"}, 50);
  EXPECT_EQ(fig.width(), 3 * (100 + 40 + 90));
  // The hot cell straight ahead of the agent (up in the panel) is coloured, not background.
  EXPECT_NE(fig.raster().at(70, 34 + 70 - 50 * 1.375 / 3.0, 0), 255);
  const std::string svg = fig.Svg();
  for (const char* s : {">1 m<", ">2 m<", ">3 m<", ">NMS pick (candidate waypoint)<",
                        ">target (ground-truth neighbour)<", ">M = -1<", ">occupied<",
                        "delta = 0.0001, mask 2d@1.0", ">1<", ">0<"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace safevln
