// The panoramic rig of the reference agents: 12 views, 30 deg apart, HFOV 90, camera 1.25 m
// above the agent. View order (ETPNav / CWP): view 0 looks along the agent heading and the
// following views turn clockwise seen from above, i.e. yaw_i = agent_yaw - i * step.
#pragma once

#include <vector>

#include "safevln/core/image.h"
#include "safevln/render/camera.h"
#include "safevln/render/ray_scene.h"
#include "safevln/render/render.h"

namespace safevln {

struct PanoramaConfig {
  int num_views = 12;
  double view_step_deg = 30.0;
  double hfov_deg = 90.0;
  float camera_height_m = 1.25f;
  int depth_resolution = 256;            // square depth views
  int rgb_resolution = 224;              // square RGB and semantic views
  unsigned modalities = kModalityDepth;  // bitwise-or of Modality
  RenderConfig render;
  // Throws ConfigError naming the field.
  void Validate() const;
};

struct Panorama {
  std::vector<ImageF> depth;          // num_views views when kModalityDepth
  std::vector<ImageU8> rgb;           // num_views views when kModalityRgb, else empty
  std::vector<ImageI32> instance_id;  // num_views views when kModalitySemantic, else empty
  std::vector<ImageI32> class_id;     // num_views views when kModalitySemantic, else empty
};

// Yaw of view `view` (0-based): WrapAngle(agent_yaw - view * step).
float PanoramaViewYaw(float agent_yaw_rad, int view, const PanoramaConfig& cfg);
// The num_views cameras at `resolution` for an agent standing at `agent_position` (feet).
std::vector<PinholeCamera> PanoramaCameras(const Vec3f& agent_position, float agent_yaw_rad,
                                           int resolution, const PanoramaConfig& cfg);
// Renders cfg.modalities; depth and RGB/semantic are traced separately when their
// resolutions differ, in one pass otherwise. Throws ConfigError for a bad config and
// InputError (field "agent position"/"agent yaw") for a non-finite pose.
Panorama RenderPanorama(const RayScene& scene, const Vec3f& agent_position, float agent_yaw_rad,
                        const PanoramaConfig& cfg);
// Same, rendering into `pano` and reusing its image buffers (the simulator's per-step call).
void RenderPanorama(const RayScene& scene, const Vec3f& agent_position, float agent_yaw_rad,
                    const PanoramaConfig& cfg, Panorama* pano);

}  // namespace safevln
