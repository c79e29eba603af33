#include "safevln/render/panorama_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace safevln {
namespace {

constexpr int kMinTilePx = 96;  // room for the view labels
const Rgb kBlack{0, 0, 0}, kWhite{255, 255, 255};

float DepthHi(const RenderConfig& cfg) { return cfg.normalize_depth ? 1.0f : cfg.max_depth_m; }

std::vector<ImageU8> DepthTiles(const Panorama& pano, const RenderConfig& cfg) {
  std::vector<ImageU8> tiles;
  for (const auto& d : pano.depth) tiles.push_back(ColorizeDepth(d, 0.0f, DepthHi(cfg)));
  return tiles;
}

std::vector<ImageU8> LabelTiles(const Panorama& pano, bool use_class) {
  std::vector<ImageU8> tiles;
  for (const auto& s : use_class ? pano.class_id : pano.instance_id) {
    tiles.push_back(ColorizeLabels(s));
  }
  return tiles;
}

ImageU8 ResizeNearest(const ImageU8& img, int size) {
  ImageU8 out(size, size, img.channels);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const int sx = x * img.width / size, sy = y * img.height / size;
      for (int c = 0; c < img.channels; ++c) out.at(x, y, c) = img.at(sx, sy, c);
    }
  }
  return out;
}

// Depth in metres shown by colour position t in [0, 1] of the strip's colour map.
double DepthMetresAt(double t, const RenderConfig& cfg) {
  if (!cfg.normalize_depth) return t * cfg.max_depth_m;
  return cfg.min_depth_m + t * (cfg.max_depth_m - cfg.min_depth_m);
}

void DepthColourBar(Canvas& c, const RenderConfig& cfg, int x, int y, int w) {
  ImageU8 bar(w, 10, 3);
  for (int i = 0; i < w; ++i) {
    uint8_t rgb[3];
    TurboColor((i + 0.5f) / w, rgb);
    for (int k = 0; k < 10; ++k) std::copy(rgb, rgb + 3, &bar.at(i, k));
  }
  c.Image(x, y, bar);
  c.Rect(x, y, w, 10, {{}, kBlack, 1});
  const double lo = DepthMetresAt(0, cfg), hi = DepthMetresAt(1, cfg);
  const double step = hi - lo > 6 ? 2.0 : (hi - lo > 2 ? 1.0 : 0.5);
  for (double m = std::ceil(lo / step) * step; m <= hi + 1e-9; m += step) {
    const double px = x + (m - lo) / (hi - lo) * w;
    c.Line({px, y + 10.0}, {px, y + 14.0}, kBlack);
    char label[16];
    std::snprintf(label, sizeof(label), "%g", m);
    c.Text(px, y + 17, label, kBlack, 1, TextAnchor::kMiddle);
  }
  c.Text(x + w + 8, y + 1, "depth (m); black = no hit", kBlack);
}

}  // namespace

ImageU8 DepthStrip(const Panorama& pano, const RenderConfig& cfg) {
  return HStack(DepthTiles(pano, cfg));
}

ImageU8 RgbStrip(const Panorama& pano) { return HStack(pano.rgb); }

ImageU8 SemanticStrip(const Panorama& pano, bool use_class) {
  return HStack(LabelTiles(pano, use_class));
}

PanoramaFigureLayout PanoramaLayout(const Panorama& pano) {
  PanoramaFigureLayout l;
  for (const auto& d : pano.depth) l.tile_px = std::max(l.tile_px, d.width);
  for (const auto& r : pano.rgb) l.tile_px = std::max(l.tile_px, r.width);
  for (const auto& s : pano.instance_id) l.tile_px = std::max(l.tile_px, s.width);
  l.tile_px = std::max(l.tile_px, kMinTilePx);
  return l;
}

Canvas PanoramaFigure(const std::vector<ImageU8>& views, const PanoramaConfig& cfg,
                      const PanoramaFigureLayout& l, const std::string& caption, bool depth_bar) {
  const int n = static_cast<int>(views.size());
  Canvas c(l.Width(n), l.Height());
  for (int i = 0; i < n; ++i) {
    const int x = i * l.tile_px;
    c.Image(x, l.label_h, ResizeNearest(views[i], l.tile_px));
    char heading[32];
    std::snprintf(heading, sizeof(heading), "%g deg cw", i * cfg.view_step_deg);
    c.Text(x + l.tile_px / 2.0, 4, "view " + std::to_string(i), kBlack, 1, TextAnchor::kMiddle);
    c.Text(x + l.tile_px / 2.0, 18, heading, kBlack, 1, TextAnchor::kMiddle);
    if (i > 0) {
      c.Line({static_cast<double>(x), 0.0}, {static_cast<double>(x), l.label_h + l.tile_px + 0.0},
             kWhite, 2);
      c.Line({static_cast<double>(x), 0.0}, {static_cast<double>(x), l.label_h - 2.0}, kBlack, 1);
    }
  }
  const int fy = l.label_h + l.tile_px + 8;
  c.Text(6, fy + 1, caption, kBlack);
  if (depth_bar) {
    const int x = 12 + Canvas::TextWidth(caption);
    DepthColourBar(c, cfg.render, x, fy, std::min(400, std::max(100, c.width() - x - 200)));
  }
  return c;
}

std::vector<std::string> WritePanoramaPngs(const std::string& prefix, const Panorama& pano,
                                           const PanoramaConfig& cfg) {
  std::vector<std::string> written;
  const PanoramaFigureLayout layout = PanoramaLayout(pano);
  auto write = [&](const std::string& suffix, const Canvas& figure) {
    const std::string path = prefix + suffix;
    WriteFigure(path, figure, FigureFormat::kPng);
    written.push_back(path);
  };
  char heading[96];
  std::snprintf(heading, sizeof(heading), "%d views, %g deg hfov;", cfg.num_views, cfg.hfov_deg);
  if (!pano.depth.empty()) {
    write("_depth.png", PanoramaFigure(DepthTiles(pano, cfg.render), cfg, layout,
                                       std::string("depth: ") + heading, true));
  }
  if (!pano.rgb.empty()) {
    write("_rgb.png", PanoramaFigure(pano.rgb, cfg, layout, std::string("RGB: ") + heading, false));
  }
  if (!pano.instance_id.empty()) {
    write("_semantic.png", PanoramaFigure(LabelTiles(pano, false), cfg, layout,
                                          std::string("instance ids: ") + heading, false));
  }
  return written;
}

}  // namespace safevln
