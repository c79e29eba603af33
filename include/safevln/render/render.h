// Depth, RGB and semantic images of a RayScene through pinhole cameras, traced in 4x4 packets
// (rtcIntersect16) with the work spread over a configurable number of threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "safevln/core/image.h"
#include "safevln/render/camera.h"
#include "safevln/render/ray_scene.h"

namespace safevln {

enum Modality : unsigned {
  kModalityDepth = 1u,
  kModalityRgb = 2u,
  kModalitySemantic = 4u,
  kModalityAll = 7u,
};

struct RenderConfig {
  // Depth = camera-space z clipped to [min_depth_m, max_depth_m]; when normalize_depth it is
  // mapped to (z - min) / (max - min). Misses are 0 either way.
  float min_depth_m = 0.0f;
  float max_depth_m = 10.0f;
  bool normalize_depth = true;
  float near_m = 0.01f;  // hits closer than this z are ignored (the near plane)
  // RGB: albedo * (ambient + (1 - ambient) * cos(angle to a headlight at the camera)),
  // then sRGB-like gamma 1/2.2. Misses black.
  float ambient = 0.3f;
  int num_threads = 2;
  // Throws ConfigError naming the field.
  void Validate() const;
};

struct RenderedView {
  ImageF depth;          // 1 channel, kModalityDepth
  ImageU8 rgb;           // 3 channels, kModalityRgb
  ImageI32 instance_id;  // kModalitySemantic; -1 miss or unlabelled
  ImageI32 class_id;     // kModalitySemantic; -1 miss or unlabelled
};

// Depth value stored for a hit at camera-space z (cfg.near_m <= z), per the config.
inline float DepthValue(float z, const RenderConfig& cfg) {
  const float clipped = std::clamp(z, cfg.min_depth_m, cfg.max_depth_m);
  if (!cfg.normalize_depth) return clipped;
  return (clipped - cfg.min_depth_m) / (cfg.max_depth_m - cfg.min_depth_m);
}

// Renders `modalities` (bitwise-or of Modality) for every camera; the images of cameras[i]
// are in result[i]. All tiles of all cameras share the thread pool of cfg.num_threads.
// Deterministic: the output does not depend on the thread count. Throws InputError when a
// camera's position, yaw or pitch is not finite.
std::vector<RenderedView> RenderViews(const RayScene& scene,
                                      const std::vector<PinholeCamera>& cameras,
                                      unsigned modalities, const RenderConfig& cfg);
// Same, rendering into `views` and reusing its image buffers when the shapes match (every
// pixel of a requested modality is written; images of other modalities are cleared).
void RenderViews(const RayScene& scene, const std::vector<PinholeCamera>& cameras,
                 unsigned modalities, const RenderConfig& cfg, std::vector<RenderedView>* views);
RenderedView RenderView(const RayScene& scene, const PinholeCamera& camera, unsigned modalities,
                        const RenderConfig& cfg);

}  // namespace safevln
