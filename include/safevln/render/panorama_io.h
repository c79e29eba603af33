// PNG output of panoramas: one strip per modality with the views side by side (view 0 left).
#pragma once

#include <string>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/render/panorama.h"

namespace safevln {

// Colourised depth strip (turbo over [0, 1] for normalised depth, [0, max_depth_m] otherwise).
ImageU8 DepthStrip(const Panorama& pano, const RenderConfig& cfg);
ImageU8 RgbStrip(const Panorama& pano);
// Instance-id strip (ColorizeLabels); class ids when `use_class`.
ImageU8 SemanticStrip(const Panorama& pano, bool use_class = false);
// Writes <prefix>_depth.png, <prefix>_rgb.png and <prefix>_semantic.png for the modalities
// present; returns the paths written. Throws InputError when a file cannot be written.
std::vector<std::string> WritePanoramaPngs(const std::string& prefix, const Panorama& pano,
                                           const RenderConfig& cfg);

}  // namespace safevln
