#include "safevln/eval/waypoint_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "safevln/core/ticks.h"

namespace safevln {
namespace {

const Rgb kBlack{0, 0, 0}, kGrey{200, 200, 200}, kWhite{255, 255, 255};
const Rgb kPick{255, 0, 160}, kOccupied{40, 40, 40}, kFree{235, 235, 235};

Rgb ToRgb(const uint8_t c[3]) { return {c[0], c[1], c[2]}; }

Rgb Turbo(float t) {
  uint8_t c[3];
  TurboColor(t, c);
  return ToRgb(c);
}

}  // namespace

void DrawLinePlot(Canvas& c, int x0, int y0, const LinePlotConfig& config,
                  const std::vector<PlotSeries>& series) {
  int legend_w = 0;
  for (const PlotSeries& s : series) legend_w = std::max(legend_w, Canvas::TextWidth(s.label));
  const int left = x0 + 70, top = y0 + 40, bottom = 60, right = legend_w + 50;
  const int pw = config.width - 70 - right, ph = config.height - 40 - bottom;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
    }
  }
  if (!(xmax >= xmin)) xmin = config.log_x ? 1 : 0, xmax = xmin;  // no data
  if (!(ymax >= ymin)) ymin = 0, ymax = 1;
  if (ymax == ymin) ymin -= 0.5, ymax += 0.5;
  const double pad = 0.05 * (ymax - ymin);  // the extreme points stay off the axes
  ymin -= pad, ymax += pad;
  const std::vector<double> yt = NiceTicks(ymin, ymax, 8);
  std::vector<double> xt;
  if (config.log_x) {
    xt = DecadeTicks(xmin, xmax);
    xmin = xt.front(), xmax = xt.back() > xt.front() ? xt.back() : xt.front() * 10;
  } else {
    if (xmax == xmin) xmin -= 0.5, xmax += 0.5;
    xt = NiceTicks(xmin, xmax);
    xmin = std::min(xmin, xt.front()), xmax = std::max(xmax, xt.back());
  }
  auto tx = [&](double x) { return config.log_x ? std::log10(x) : x; };
  auto px = [&](double x) { return left + (tx(x) - tx(xmin)) / (tx(xmax) - tx(xmin)) * pw; };
  auto py = [&](double y) { return top + ph - (y - ymin) / (ymax - ymin) * ph; };
  for (double y : yt) {
    c.Line({static_cast<double>(left), py(y)}, {static_cast<double>(left + pw), py(y)}, kGrey);
    c.Text(left - 8, py(y) - 4, TickLabel(y, false), kBlack, 1, TextAnchor::kEnd);
  }
  for (double x : xt) {
    c.Line({px(x), static_cast<double>(top)}, {px(x), static_cast<double>(top + ph)}, kGrey);
    c.Line({px(x), static_cast<double>(top + ph)}, {px(x), top + ph + 5.0}, kBlack);
    c.Text(px(x), top + ph + 9, TickLabel(x, config.log_x), kBlack, 1, TextAnchor::kMiddle);
  }
  c.Line({static_cast<double>(left), static_cast<double>(top)},
         {static_cast<double>(left), static_cast<double>(top + ph)}, kBlack, 2);
  c.Line({static_cast<double>(left), static_cast<double>(top + ph)},
         {static_cast<double>(left + pw), static_cast<double>(top + ph)}, kBlack, 2);
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    std::vector<Point2> pts;
    for (size_t i = 0; i < s.x.size(); ++i) pts.push_back({px(s.x[i]), py(s.y[i])});
    c.Polyline(pts, ToRgb(s.rgb), 2);
    for (const Point2& p : pts) c.Circle(p, 4, {ToRgb(s.rgb), {}, 1});
    const int ly = top + 10 + 22 * static_cast<int>(k);
    c.Rect(left + pw + 15, ly, 20, 4, {ToRgb(s.rgb), {}, 1});
    c.Text(left + pw + 42, ly - 3, s.label, kBlack);
  }
  c.Text(left + pw / 2.0, y0 + 8, config.title, kBlack, 2, TextAnchor::kMiddle);
  c.Text(left + pw / 2.0, top + ph + 30, config.x_label, kBlack, 1, TextAnchor::kMiddle);
  c.Text(x0 + 6, top - 22, config.y_label, kBlack);
}

Canvas DrawHeatmapFigure(const Heatmap& h, const PolarGrid& mask, const Heatmap& fused,
                         const std::vector<WaypointCandidate>& candidates,
                         const std::vector<PolarTarget>& targets, const HeatmapFigureText& text,
                         int radius_px) {
  const int margin = 20, title = 34, bar_w = 90, legend_h = 70;
  const int disc = 2 * radius_px + 2 * margin, panel_w = disc + bar_w;
  const float range_m = PolarGrid::RangeOfColumn(PolarGrid::kNumRanges - 1);
  Canvas c(3 * panel_w, title + disc + legend_h);
  auto panel = [&](int index, const PolarGrid& g, bool is_mask, const std::string& name,
                   bool marks) {
    const int x0 = index * panel_w;
    float mx = 0;
    for (float v : g.data) mx = std::max(mx, v);
    const double cx = margin + radius_px, cy = margin + radius_px;
    ImageU8 img(disc, disc, 3, 255);
    for (int y = 0; y < disc; ++y) {
      for (int x = 0; x < disc; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        const double r = std::hypot(dx, dy) / radius_px * range_m;
        if (r > range_m) continue;
        const int d = std::clamp(static_cast<int>(std::ceil(r / PolarGrid::kRangeStepM)) - 1, 0,
                                 PolarGrid::kNumRanges - 1);
        const int a = HeadingRowOfClockwiseAngle(std::atan2(dx, -dy));
        const Rgb col = is_mask ? (g.at(a, d) < 0 ? kOccupied : kFree)
                                : Turbo(mx > 0 ? std::sqrt(g.at(a, d) / mx) : 0.0f);
        img.at(x, y, 0) = col.r, img.at(x, y, 1) = col.g, img.at(x, y, 2) = col.b;
      }
    }
    c.Image(x0, title, img);
    const Point2 centre{x0 + cx, title + cy};
    const Rgb ring = is_mask ? Rgb{120, 120, 120} : kWhite;
    for (int m = 1; m <= static_cast<int>(range_m); ++m) {
      const double rp = m / range_m * radius_px;
      c.Circle(centre, rp, {{}, ring, 1});
      // Just inside the ring, straight behind the agent (inside the disc, readable).
      c.Text(centre.x + 3, centre.y + rp - 10, std::to_string(m) + " m", is_mask ? kBlack : kWhite);
    }
    c.Line(centre, {centre.x, centre.y - radius_px * 0.15}, is_mask ? kBlack : kWhite, 2);
    auto at = [&](float cw, float dist) {
      const double rp = dist / range_m * radius_px;
      return Point2{centre.x + rp * std::sin(cw), centre.y - rp * std::cos(cw)};
    };
    if (marks) {
      for (const auto& t : targets) {
        c.Circle(at(t.cw_rad, t.distance_m), 10, {{}, kBlack, 1});
        c.Circle(at(t.cw_rad, t.distance_m), 9, {{}, kWhite, 2});
      }
      for (const auto& k : candidates) {
        c.Circle(at(static_cast<float>(k.heading_bin * PolarGrid::kHeadingBinRad), k.distance_m), 5,
                 {kPick, kBlack, 1});
      }
    }
    c.Text(x0 + disc / 2.0, 8, name, kBlack, 2, TextAnchor::kMiddle);
    // Colour bar (H, H*) or the two mask values (M).
    const int bx = x0 + disc, by = title + margin, bh = 2 * radius_px;
    if (is_mask) {
      c.Rect(bx, by, 14, 14, {kOccupied, kBlack, 1});
      c.Text(bx + 20, by + 3, "M = -1", kBlack);
      c.Text(bx + 20, by + 15, "occupied", kBlack);
      c.Rect(bx, by + 40, 14, 14, {kFree, kBlack, 1});
      c.Text(bx + 20, by + 43, "M = 0", kBlack);
      c.Text(bx + 20, by + 55, "free", kBlack);
      return;
    }
    ImageU8 bar(14, bh, 3);
    for (int y = 0; y < bh; ++y) {
      const Rgb col = Turbo(1.0f - (y + 0.5f) / bh);
      for (int x = 0; x < 14; ++x)
        bar.at(x, y, 0) = col.r, bar.at(x, y, 1) = col.g, bar.at(x, y, 2) = col.b;
    }
    c.Image(bx, by, bar);
    c.Rect(bx, by, 14, bh, {{}, kBlack, 1});
    for (int i = 0; i <= 4; ++i) {  // colour position t shows the value max * t^2
      const double t = i / 4.0, y = by + (1.0 - t) * bh;
      char label[32];
      std::snprintf(label, sizeof(label), "%.3g", mx * t * t);
      c.Line({bx + 14.0, y}, {bx + 18.0, y}, kBlack);
      c.Text(bx + 21, y - 3, label, kBlack);
    }
    c.Text(bx, by + bh + 6, "sqrt scale", kBlack);
  };
  panel(0, h, false, "H (predicted)", true);
  panel(1, mask, true, "M (occupancy)", false);
  panel(2, fused, false, "H* = norm(H + dM)", true);
  const int ly = title + disc + 14;
  c.Circle({30, ly + 6.0}, 5, {kPick, kBlack, 1});
  c.Text(42, ly + 2, "NMS pick (candidate waypoint)", kBlack);
  c.Circle({30, ly + 30.0}, 9, {{}, kBlack, 3});
  c.Text(42, ly + 26, "target (ground-truth neighbour)", kBlack);
  c.Line({320, ly + 12.0}, {320, ly + 0.0}, kBlack, 2);
  c.Text(330, ly + 2, "agent heading (up); rings every 1 m", kBlack);
  char delta[160];
  std::snprintf(delta, sizeof(delta), "H* = norm(H + delta M), delta = %g, mask %s", text.delta,
                text.mask_name.empty() ? "none (H* = H)" : text.mask_name.c_str());
  c.Text(320, ly + 26, delta, kBlack);
  return c;
}

}  // namespace safevln
