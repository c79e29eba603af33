#include "safevln/safety/depth_mask.h"

#include "safevln/core/error.h"

namespace safevln {
namespace {

const DepthMaskConfig& Validated(const DepthMaskConfig& c) {
  c.Validate();
  return c;
}

}  // namespace

void DepthMaskConfig::Validate() const {
  if (!use_2d && !use_3d) throw ConfigError("occupancy.use_2d", "enable the 2-D or 3-D LiDAR");
  if (!(mask.clearance_m >= 0.0f && mask.clearance_m < 3.0f)) {
    throw ConfigError("occupancy.mask.clearance_m", "must be in [0, 3) m");
  }
  lidar2d.Validate();
  lidar3d.Validate();
  if (use_3d && lidar3d.num_beams != lidar2d.num_beams) {
    throw ConfigError("occupancy.lidar3d.num_beams", "must equal lidar2d.num_beams");
  }
}

DepthMask::DepthMask(const PanoramaGeometry& geometry, int width, int height,
                     const DepthMaskConfig& config)
    : config_(Validated(config)), lidar_(geometry, width, height, config.lidar2d.num_beams) {}

PolarGrid DepthMask::Mask(const std::vector<ImageF>& views) const {
  PolarGrid m2, m3;
  if (config_.use_2d) m2 = OccupancyMask(lidar_.Scan2D(views, config_.lidar2d), config_.mask);
  if (config_.use_3d) m3 = OccupancyMask(lidar_.Scan3D(views, config_.lidar3d), config_.mask);
  if (config_.use_2d && config_.use_3d) return FuseMasks(m2, m3);
  return config_.use_2d ? m2 : m3;
}

}  // namespace safevln
