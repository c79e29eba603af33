#include "safevln/agent/occupancy_sensor.h"

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

PanoramaConfig LidarRig(const PanoramaConfig& rig, const OccupancySensorConfig& c) {
  c.Validate();
  PanoramaConfig out = rig;
  out.camera_height_m = c.lidar_height_m;
  out.depth_resolution = c.resolution;
  out.modalities = kModalityDepth;
  return out;
}

}  // namespace

void OccupancySensorConfig::Validate() const {
  if (!(lidar_height_m > 0.0f)) throw ConfigError("occupancy.lidar_height_m", "must be > 0");
  if (resolution < 8) throw ConfigError("occupancy.resolution", "must be >= 8");
  if (!use_2d && !use_3d) throw ConfigError("occupancy.use_2d", "enable the 2-D or 3-D LiDAR");
  if (!(mask.clearance_m >= 0.0f && mask.clearance_m < 3.0f)) {
    throw ConfigError("occupancy.mask.clearance_m", "must be in [0, 3) m");
  }
  lidar2d.Validate();
  lidar3d.Validate();
}

OccupancySensor::OccupancySensor(const PanoramaConfig& rig, const OccupancySensorConfig& config)
    : config_(config),
      lidar_rig_(LidarRig(rig, config)),
      lidar_(GeometryOfPanorama(lidar_rig_), config.resolution, config.resolution,
             config.lidar2d.num_beams) {
  lidar_rig_.Validate();
  if (config_.use_3d && config_.lidar3d.num_beams != config_.lidar2d.num_beams) {
    throw ConfigError("occupancy.lidar3d.num_beams", "must equal lidar2d.num_beams");
  }
}

PolarGrid OccupancySensor::Sense(const RayScene& scene, const Vec3f& position, float yaw_rad) {
  RenderPanorama(scene, position, yaw_rad, lidar_rig_, &pano_);
  PolarGrid m2, m3;
  if (config_.use_2d) m2 = OccupancyMask(lidar_.Scan2D(pano_.depth, config_.lidar2d), config_.mask);
  if (config_.use_3d) m3 = OccupancyMask(lidar_.Scan3D(pano_.depth, config_.lidar3d), config_.mask);
  if (config_.use_2d && config_.use_3d) return FuseMasks(m2, m3);
  return config_.use_2d ? m2 : m3;
}

}  // namespace safevln
