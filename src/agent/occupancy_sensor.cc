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
  DepthMaskConfig::Validate();
}

OccupancySensor::OccupancySensor(const PanoramaConfig& rig, const OccupancySensorConfig& config)
    : config_(config),
      lidar_rig_(LidarRig(rig, config)),
      mask_(GeometryOfPanorama(lidar_rig_), config.resolution, config.resolution, config) {
  lidar_rig_.Validate();
}

PolarGrid OccupancySensor::Sense(const RayScene& scene, const Vec3f& position, float yaw_rad) {
  RenderPanorama(scene, position, yaw_rad, lidar_rig_, &pano_);
  return mask_.Mask(pano_.depth);
}

}  // namespace safevln
