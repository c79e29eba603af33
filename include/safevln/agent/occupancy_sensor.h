// The Safe-VLN occupancy mask as the agent computes it every decision step: the 12 depth views
// are rendered again with the camera at the LiDAR height (a second, depth-only rig at low
// resolution), turned into a simulated 2-D (and optionally 3-D) LiDAR scan, and binned into
// the mask M on the heatmap grid (M = norm(M_2D + M_3D) when both are on).
#pragma once

#include <memory>

#include "safevln/core/math.h"
#include "safevln/render/panorama.h"
#include "safevln/render/ray_scene.h"
#include "safevln/sensors/depth_lidar.h"
#include "safevln/sensors/occupancy_mask.h"

namespace safevln {

struct OccupancySensorConfig {
  float lidar_height_m = 1.0f;  // 1.0 m or 1.5 m in the paper
  int resolution = 128;         // depth views of the LiDAR rig
  bool use_2d = true;
  bool use_3d = false;
  Lidar2DConfig lidar2d;
  Lidar3DConfig lidar3d;
  MaskConfig mask;        // clearance_m > 0: configuration-space mask (occupancy_mask.h)
  void Validate() const;  // throws ConfigError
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
  DepthLidar lidar_;
  Panorama pano_;
};

}  // namespace safevln
