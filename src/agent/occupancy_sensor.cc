#include "safevln/agent/occupancy_sensor.h"

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/error.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln {
namespace {

PanoramaConfig LidarRig(const PanoramaConfig& rig, float height_m, int resolution) {
  PanoramaConfig out = rig;
  out.camera_height_m = height_m;
  out.depth_resolution = resolution;
  out.modalities = kModalityDepth;
  out.Validate();
  return out;
}

}  // namespace

void OccupancySensorConfig::Validate() const {
  if (!(lidar_height_m > 0.0f)) throw ConfigError("occupancy.lidar_height_m", "must be > 0");
  if (!(lidar_3d_height_m >= 0.0f)) {
    throw ConfigError("occupancy.lidar_3d_height_m", "must be >= 0 (0 = lidar_height_m)");
  }
  if (resolution < 8) throw ConfigError("occupancy.resolution", "must be >= 8");
  DepthMaskConfig::Validate();
}

OccupancySensor::OccupancySensor(const PanoramaConfig& rig, const OccupancySensorConfig& config)
    : config_(config) {
  config_.Validate();
  const int res = config.resolution;
  auto add = [&](float height_m, bool use_2d, bool use_3d) {
    DepthMaskConfig scans = config;
    scans.use_2d = use_2d;
    scans.use_3d = use_3d;
    const PanoramaConfig r = LidarRig(rig, height_m, res);
    rigs_.push_back({r, DepthMask(GeometryOfPanorama(r), res, res, scans)});
  };
  if (config.use_2d && config.use_3d && config.Height3dM() != config.lidar_height_m) {
    add(config.lidar_height_m, true, false);
    add(config.Height3dM(), false, true);
  } else {
    add(config.use_2d ? config.lidar_height_m : config.Height3dM(), config.use_2d, config.use_3d);
  }
}

PolarGrid OccupancySensor::Sense(const RayScene& scene, const Vec3f& position, float yaw_rad) {
  PolarGrid fused;
  for (size_t i = 0; i < rigs_.size(); ++i) {
    RenderPanorama(scene, position, yaw_rad, rigs_[i].rig, &pano_);
    PolarGrid m = rigs_[i].mask.Mask(pano_.depth);
    fused = i == 0 ? std::move(m) : FuseMasks(fused, m);
  }
  return fused;
}

}  // namespace safevln
