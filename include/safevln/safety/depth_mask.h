// The Safe-VLN occupancy mask from depth views: the views (a LiDAR-height depth rig, or any
// depth panorama) are turned into a 2-D and/or 3-D LiDAR scan (sensors/depth_lidar.h) and
// binned into the mask M on the heatmap grid; M = norm(M_2D + M_3D) when both are on.
#pragma once

#include <vector>

#include "safevln/core/image.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/sensors/depth_lidar.h"
#include "safevln/sensors/polar_grid.h"

namespace safevln {

struct DepthMaskConfig {
  bool use_2d = true;
  bool use_3d = false;
  Lidar2DConfig lidar2d;
  Lidar3DConfig lidar3d;
  MaskConfig mask;        // clearance_m > 0: configuration-space mask (occupancy_mask.h)
  void Validate() const;  // throws ConfigError (fields named occupancy.*)
};

class DepthMask {
 public:
  // Views passed to Mask() are `width` x `height`, one per view of `geometry`.
  DepthMask(const PanoramaGeometry& geometry, int width, int height,
            const DepthMaskConfig& config = {});
  PolarGrid Mask(const std::vector<ImageF>& depth_views) const;

 private:
  DepthMaskConfig config_;
  DepthLidar lidar_;
};

}  // namespace safevln
