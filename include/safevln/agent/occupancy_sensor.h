// The Safe-VLN occupancy mask as the simulated agent computes it every decision step: the 12
// depth views are rendered again with the camera at the LiDAR height (a second, depth-only rig
// at low resolution) and handed to the safety module's DepthMask (simulated 2-D and optionally
// 3-D LiDAR scan, binned into M on the heatmap grid).
#pragma once

#include <memory>

#include "safevln/core/math.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/safety/depth_mask.h"

namespace safevln {

// The LiDAR rig's render settings on top of the mask's (use_2d, use_3d, lidar2d, lidar3d, mask).
struct OccupancySensorConfig : DepthMaskConfig {
  float lidar_height_m = 1.0f;  // 1.0 m or 1.5 m in the paper
  int resolution = 128;         // depth views of the LiDAR rig
  void Validate() const;        // throws ConfigError
};

class OccupancySensor {
 public:
  // `rig` is the agent's panorama (view count, step, HFOV are reused).
  OccupancySensor(const PanoramaConfig& rig, const OccupancySensorConfig& config = {});

  // The mask at the given agent pose (feet position).
  PolarGrid Sense(const RayScene& scene, const Vec3f& position, float yaw_rad);
  const PanoramaConfig& lidar_rig() const { return lidar_rig_; }

 private:
  OccupancySensorConfig config_;
  PanoramaConfig lidar_rig_;
  DepthMask mask_;
  Panorama pano_;
};

}  // namespace safevln
