#include "safevln/render/panorama.h"

#include <utility>

#include "safevln/core/error.h"

namespace safevln {
namespace {

// Swaps the images of `modalities` between the panorama and the pass's views, so that a pass
// renders into the panorama's existing buffers.
void SwapImages(unsigned modalities, Panorama* pano, std::vector<RenderedView>* views) {
  for (size_t i = 0; i < views->size(); ++i) {
    RenderedView& v = (*views)[i];
    if (modalities & kModalityDepth) std::swap(pano->depth[i], v.depth);
    if (modalities & kModalityRgb) std::swap(pano->rgb[i], v.rgb);
    if (modalities & kModalitySemantic) {
      std::swap(pano->instance_id[i], v.instance_id);
      std::swap(pano->class_id[i], v.class_id);
    }
  }
}

void RenderPass(const RayScene& scene, const std::vector<PinholeCamera>& cams, unsigned modalities,
                const RenderConfig& cfg, Panorama* pano) {
  std::vector<RenderedView> views(cams.size());
  SwapImages(modalities, pano, &views);
  RenderViews(scene, cams, modalities, cfg, &views);
  SwapImages(modalities, pano, &views);
}

template <typename T>
void Size(bool wanted, size_t n, std::vector<T>* images) {
  if (wanted) {
    images->resize(n);
  } else {
    images->clear();
  }
}

}  // namespace

void PanoramaConfig::Validate() const {
  if (num_views < 1) throw ConfigError("panorama.num_views", "must be >= 1");
  if (!(view_step_deg > 0.0 && view_step_deg <= 360.0)) {
    throw ConfigError("panorama.view_step_deg", "must be in (0, 360]");
  }
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    throw ConfigError("panorama.hfov_deg", "must be in (0, 180)");
  }
  if (depth_resolution < 1) throw ConfigError("panorama.depth_resolution", "must be >= 1");
  if (rgb_resolution < 1) throw ConfigError("panorama.rgb_resolution", "must be >= 1");
  if ((modalities & ~static_cast<unsigned>(kModalityAll)) != 0) {
    throw ConfigError("panorama.modalities", "unknown modality bits");
  }
  render.Validate();
}

float PanoramaViewYaw(float agent_yaw_rad, int view, const PanoramaConfig& cfg) {
  return static_cast<float>(WrapAngle(agent_yaw_rad - view * DegToRad(cfg.view_step_deg)));
}

std::vector<PinholeCamera> PanoramaCameras(const Vec3f& agent_position, float agent_yaw_rad,
                                           int resolution, const PanoramaConfig& cfg) {
  std::vector<PinholeCamera> cams(cfg.num_views);
  for (int i = 0; i < cfg.num_views; ++i) {
    cams[i].width = cams[i].height = resolution;
    cams[i].hfov_rad = static_cast<float>(DegToRad(cfg.hfov_deg));
    cams[i].position = agent_position + Vec3f(0.0f, cfg.camera_height_m, 0.0f);
    cams[i].yaw_rad = PanoramaViewYaw(agent_yaw_rad, i, cfg);
  }
  return cams;
}

void RenderPanorama(const RayScene& scene, const Vec3f& agent_position, float agent_yaw_rad,
                    const PanoramaConfig& cfg, Panorama* pano) {
  cfg.Validate();
  CheckFinitePosition(agent_position, "", "agent position");
  CheckFiniteAngle(agent_yaw_rad, "", "agent yaw");
  const size_t n = static_cast<size_t>(cfg.num_views);
  const unsigned colour = cfg.modalities & (kModalityRgb | kModalitySemantic);
  const bool depth = (cfg.modalities & kModalityDepth) != 0;
  Size(depth, n, &pano->depth);
  Size((cfg.modalities & kModalityRgb) != 0, n, &pano->rgb);
  Size((cfg.modalities & kModalitySemantic) != 0, n, &pano->instance_id);
  Size((cfg.modalities & kModalitySemantic) != 0, n, &pano->class_id);
  if (depth && colour && cfg.depth_resolution == cfg.rgb_resolution) {
    RenderPass(scene, PanoramaCameras(agent_position, agent_yaw_rad, cfg.rgb_resolution, cfg),
               cfg.modalities, cfg.render, pano);
    return;
  }
  if (depth) {
    RenderPass(scene, PanoramaCameras(agent_position, agent_yaw_rad, cfg.depth_resolution, cfg),
               kModalityDepth, cfg.render, pano);
  }
  if (colour) {
    RenderPass(scene, PanoramaCameras(agent_position, agent_yaw_rad, cfg.rgb_resolution, cfg),
               colour, cfg.render, pano);
  }
}

Panorama RenderPanorama(const RayScene& scene, const Vec3f& agent_position, float agent_yaw_rad,
                        const PanoramaConfig& cfg) {
  Panorama pano;
  RenderPanorama(scene, agent_position, agent_yaw_rad, cfg, &pano);
  return pano;
}

}  // namespace safevln
