// PNG output of panoramas: one figure per modality with the views side by side (view 0 left,
// then clockwise), each view labelled with its index and heading, separators between views,
// and a footer (depth: a colour bar in metres). All figures of one panorama have the same
// height, whatever the modalities' resolutions.
#pragma once

#include <string>
#include <vector>

#include "safevln/core/canvas.h"
#include "safevln/core/image.h"
#include "safevln/render/panorama.h"

namespace safevln {

// Colourised depth strip (turbo over [0, 1] for normalised depth, [0, max_depth_m] otherwise).
ImageU8 DepthStrip(const Panorama& pano, const RenderConfig& cfg);
ImageU8 RgbStrip(const Panorama& pano);
// Instance-id strip (ColorizeLabels); class ids when `use_class`.
ImageU8 SemanticStrip(const Panorama& pano, bool use_class = false);

// Layout of the panorama figures: every view shown tile_px x tile_px (nearest-neighbour
// scaled), a label band above and a footer band below.
struct PanoramaFigureLayout {
  int tile_px = 0;
  int label_h = 34, footer_h = 46;
  int Width(int num_views) const { return num_views * tile_px; }
  int Height() const { return label_h + tile_px + footer_h; }
};
PanoramaFigureLayout PanoramaLayout(const Panorama& pano);

// The figure of one strip; `depth_bar` adds the depth colour bar (metres) of `cfg.render`.
Canvas PanoramaFigure(const std::vector<ImageU8>& views, const PanoramaConfig& cfg,
                      const PanoramaFigureLayout& layout, const std::string& caption,
                      bool depth_bar);

// Writes <prefix>_depth.png, <prefix>_rgb.png and <prefix>_semantic.png for the modalities
// present; returns the paths written. Throws InputError when a file cannot be written.
std::vector<std::string> WritePanoramaPngs(const std::string& prefix, const Panorama& pano,
                                           const PanoramaConfig& cfg);

}  // namespace safevln
