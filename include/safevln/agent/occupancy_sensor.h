// The Safe-VLN occupancy mask as the simulated agent computes it every decision step: the 12
// depth views are rendered again with the camera at the LiDAR height (a second, depth-only rig
// at low resolution) and handed to the safety module's DepthMask (simulated 2-D and optionally
// 3-D LiDAR scan, binned into M on the heatmap grid). With the 2-D and 3-D LiDAR at different
// heights (the paper's mixed-height fusions) each has its own rig and M = norm(M2D + M3D), as
// DepthMask fuses the two scans of one rig.
#pragma once

#include <memory>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/safety/depth_mask.h"

namespace safevln {

// The LiDAR rig's render settings on top of the mask's (use_2d, use_3d, lidar2d, lidar3d, mask).
struct OccupancySensorConfig : DepthMaskConfig {
  float lidar_height_m = 1.0f;  // 1.0 m or 1.5 m in the paper
  // > 0 with both LiDARs on: the 3-D LiDAR's own height (lidar_height_m is then the 2-D one's);
  // 0: both at lidar_height_m.
  float lidar_3d_height_m = 0.0f;
  int resolution = 128;   // depth views of the LiDAR rig
  void Validate() const;  // throws ConfigError
  float Height3dM() const { return lidar_3d_height_m > 0.0f ? lidar_3d_height_m : lidar_height_m; }
};

class OccupancySensor {
 public:
  // `rig` is the agent's panorama (view count, step, HFOV are reused).
  OccupancySensor(const PanoramaConfig& rig, const OccupancySensorConfig& config = {});

  // The mask at the given agent pose (feet position).
  PolarGrid Sense(const RayScene& scene, const Vec3f& position, float yaw_rad);
  // The first rig (the 2-D LiDAR's when it is on).
  const PanoramaConfig& lidar_rig() const { return rigs_.front().rig; }
  int num_rigs() const { return static_cast<int>(rigs_.size()); }

 private:
  // One LiDAR height: its depth rig and the scans taken from it.
  struct Rig {
    PanoramaConfig rig;
    DepthMask mask;
  };
  OccupancySensorConfig config_;
  std::vector<Rig> rigs_;
  Panorama pano_;
};

}  // namespace safevln
