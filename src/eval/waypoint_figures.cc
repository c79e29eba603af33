// Line plots and heatmap figures drawn directly into RGB images.
#include "safevln/eval/waypoint_figures.h"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace safevln {
namespace {

const uint8_t kBlack[3] = {0, 0, 0};
const uint8_t kGrey[3] = {200, 200, 200};
const uint8_t kWhite[3] = {255, 255, 255};

void Put(ImageU8& img, int x, int y, const uint8_t rgb[3]) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  for (int c = 0; c < 3; ++c) img.at(x, y, c) = rgb[c];
}

void FillRect(ImageU8& img, int x0, int y0, int x1, int y1, const uint8_t rgb[3]) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) Put(img, x, y, rgb);
  }
}

void Line(ImageU8& img, double x0, double y0, double x1, double y1, const uint8_t rgb[3],
          int thick = 1) {
  const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
    const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    FillRect(img, x - thick / 2, y - thick / 2, x - thick / 2 + thick, y - thick / 2 + thick, rgb);
  }
}

void Disc(ImageU8& img, double cx, double cy, double r, const uint8_t rgb[3], bool ring = false) {
  for (int y = static_cast<int>(cy - r - 1); y <= static_cast<int>(cy + r + 1); ++y) {
    for (int x = static_cast<int>(cx - r - 1); x <= static_cast<int>(cx + r + 1); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d <= r && (!ring || d >= r - 2.0)) Put(img, x, y, rgb);
    }
  }
}

std::string FormatTick(double v, bool log) {
  char buf[32];
  if (log) {
    std::snprintf(buf, sizeof(buf), "1e%d", static_cast<int>(std::lround(std::log10(v))));
  } else {
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  }
  return buf;
}

}  // namespace

void DrawText(ImageU8& img, int x, int y, const std::string& text, const uint8_t rgb[3],
              int scale) {
  static char buffer[99999];
  std::string copy = text;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof(buffer));
  const float* v = reinterpret_cast<const float*>(buffer);
  for (int q = 0; q < quads; ++q) {
    const float* a = v + q * 16;  // 4 vertices x (x, y, z, colour)
    const float qx0 = a[0], qy0 = a[1], qx1 = a[8], qy1 = a[9];
    FillRect(img, x + static_cast<int>(qx0 * scale), y + static_cast<int>(qy0 * scale),
             x + static_cast<int>(qx1 * scale), y + static_cast<int>(qy1 * scale), rgb);
  }
}

int TextWidth(const std::string& text, int scale) {
  std::string copy = text;
  return stb_easy_font_width(copy.data()) * scale;
}

ImageU8 DrawLinePlot(const LinePlotConfig& config, const std::vector<PlotSeries>& series) {
  ImageU8 img(config.width, config.height, 3, 255);
  const int left = 80, right = 170, top = 40, bottom = 60;
  const int pw = config.width - left - right, ph = config.height - top - bottom;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  auto tx = [&](double x) { return config.log_x ? std::log10(x) : x; };
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      xmin = std::min(xmin, tx(s.x[i]));
      xmax = std::max(xmax, tx(s.x[i]));
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  }
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!(ymax > ymin)) ymax = ymin + 1;
  const double pad = 0.08 * (ymax - ymin);
  ymin -= pad;
  ymax += pad;
  auto px = [&](double x) { return left + (tx(x) - xmin) / (xmax - xmin) * pw; };
  auto py = [&](double y) { return top + ph - (y - ymin) / (ymax - ymin) * ph; };
  // Ticks and grid.
  const int ny = 5;
  for (int i = 0; i <= ny; ++i) {
    const double y = ymin + (ymax - ymin) * i / ny;
    Line(img, left, py(y), left + pw, py(y), kGrey);
    const std::string t = FormatTick(y, false);
    DrawText(img, left - 8 - TextWidth(t), static_cast<int>(py(y)) - 4, t, kBlack);
  }
  if (config.log_x) {
    for (int e = static_cast<int>(std::ceil(xmin - 1e-9)); e <= std::floor(xmax + 1e-9); ++e) {
      const double x = std::pow(10.0, e);
      Line(img, px(x), top, px(x), top + ph, kGrey);
      const std::string t = FormatTick(x, true);
      DrawText(img, static_cast<int>(px(x)) - TextWidth(t) / 2, top + ph + 8, t, kBlack);
    }
  } else {
    for (int i = 0; i <= 5; ++i) {
      const double x = xmin + (xmax - xmin) * i / 5;
      Line(img, px(x), top, px(x), top + ph, kGrey);
      const std::string t = FormatTick(x, false);
      DrawText(img, static_cast<int>(px(x)) - TextWidth(t) / 2, top + ph + 8, t, kBlack);
    }
  }
  Line(img, left, top, left, top + ph, kBlack, 2);
  Line(img, left, top + ph, left + pw, top + ph, kBlack, 2);
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (i > 0) Line(img, px(s.x[i - 1]), py(s.y[i - 1]), px(s.x[i]), py(s.y[i]), s.rgb, 2);
      Disc(img, px(s.x[i]), py(s.y[i]), 4, s.rgb);
    }
    const int ly = top + 10 + 22 * static_cast<int>(k);
    FillRect(img, left + pw + 15, ly, left + pw + 35, ly + 4, s.rgb);
    DrawText(img, left + pw + 42, ly - 4, s.label, kBlack);
  }
  DrawText(img, left + pw / 2 - TextWidth(config.title, 2) / 2, 8, config.title, kBlack, 2);
  DrawText(img, left + pw / 2 - TextWidth(config.x_label) / 2, config.height - 24,
           config.x_label, kBlack);
  DrawText(img, 6, top - 22, config.y_label, kBlack);
  return img;
}

ImageU8 DrawHeatmapFigure(const Heatmap& h, const PolarGrid& mask, const Heatmap& fused,
                          const std::vector<WaypointCandidate>& candidates,
                          const std::vector<PolarTarget>& targets, int radius_px) {
  const int margin = 20, title = 30, size = 2 * radius_px + 2 * margin;
  const float range_m = PolarGrid::RangeOfColumn(PolarGrid::kNumRanges - 1);
  auto panel = [&](const PolarGrid& g, bool is_mask, const std::string& name, bool marks) {
    ImageU8 img(size, size + title, 3, 255);
    float mx = 0;
    for (float v : g.data) mx = std::max(mx, v);
    const double c = margin + radius_px;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const double dx = x + 0.5 - c, dy = y + 0.5 - c;
        const double r = std::hypot(dx, dy) / radius_px * range_m;
        if (r > range_m) continue;
        const int d = std::clamp(static_cast<int>(std::ceil(r / 0.25)) - 1, 0, 11);
        const int a = HeadingRowOfClockwiseAngle(std::atan2(dx, -dy));
        uint8_t rgb[3];
        if (is_mask) {
          const uint8_t v = g.at(a, d) < 0 ? 40 : 235;
          rgb[0] = rgb[1] = rgb[2] = v;
        } else {
          TurboColor(mx > 0 ? std::sqrt(g.at(a, d) / mx) : 0.0f, rgb);
        }
        Put(img, x, y + title, rgb);
      }
    }
    auto at = [&](float cw, float dist, double* ox, double* oy) {
      const double rp = dist / range_m * radius_px;
      *ox = c + rp * std::sin(cw);
      *oy = c - rp * std::cos(cw) + title;
    };
    Line(img, c, c + title, c, c + title - radius_px * 0.15, kWhite, 2);  // heading
    if (marks) {
      double ox, oy;
      for (const auto& t : targets) {
        at(t.cw_rad, t.distance_m, &ox, &oy);
        Disc(img, ox, oy, 9, kWhite, true);
      }
      const uint8_t red[3] = {255, 0, 160};
      for (const auto& k : candidates) {
        at(static_cast<float>(k.heading_bin * PolarGrid::kHeadingBinRad), k.distance_m, &ox, &oy);
        Disc(img, ox, oy, 5, red);
      }
    }
    DrawText(img, size / 2 - TextWidth(name, 2) / 2, 6, name, kBlack, 2);
    return img;
  };
  return HStack({panel(h, false, "H (predicted)", true), panel(mask, true, "M (occupancy)", false),
                 panel(fused, false, "H* = norm(H + dM)", true)});
}

}  // namespace safevln
