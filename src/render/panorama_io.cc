#include "safevln/render/panorama_io.h"

namespace safevln {

ImageU8 DepthStrip(const Panorama& pano, const RenderConfig& cfg) {
  std::vector<ImageU8> tiles;
  const float hi = cfg.normalize_depth ? 1.0f : cfg.max_depth_m;
  for (const auto& d : pano.depth) tiles.push_back(ColorizeDepth(d, 0.0f, hi));
  return HStack(tiles);
}

ImageU8 RgbStrip(const Panorama& pano) { return HStack(pano.rgb); }

ImageU8 SemanticStrip(const Panorama& pano, bool use_class) {
  std::vector<ImageU8> tiles;
  for (const auto& s : use_class ? pano.class_id : pano.instance_id) {
    tiles.push_back(ColorizeLabels(s));
  }
  return HStack(tiles);
}

std::vector<std::string> WritePanoramaPngs(const std::string& prefix, const Panorama& pano,
                                           const RenderConfig& cfg) {
  std::vector<std::string> written;
  auto write = [&](const std::string& suffix, const ImageU8& img) {
    const std::string path = prefix + suffix;
    WritePng(path, img);
    written.push_back(path);
  };
  if (!pano.depth.empty()) write("_depth.png", DepthStrip(pano, cfg));
  if (!pano.rgb.empty()) write("_rgb.png", RgbStrip(pano));
  if (!pano.instance_id.empty()) write("_semantic.png", SemanticStrip(pano));
  return written;
}

}  // namespace safevln
