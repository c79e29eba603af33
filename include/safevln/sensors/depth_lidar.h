// Simulated LiDAR from a depth panorama, as in Safe-VLN: the caller renders the 12 depth views
// with the camera at the LiDAR height (1.0 m or 1.5 m) and this turns them into a 360 deg scan.
//
// Depth views: safevln::ImageF, single channel, row 0 top, camera-space z depth normalised as
// min(z, 10) / 10, 0 = no hit. Pinhole camera, fx = fy = (W/2) / tan(hfov/2), principal point
// (W/2, H/2) in pixel-edge coordinates (pixel (u, v) has its centre at (u + 0.5, v + 0.5)); the
// camera looks along its -z with x right and y up, level (no pitch or roll).
//
// Sampling: beam directions are fixed (beam i at i * 360 deg / num_beams CCW from the agent
// heading), each beam is read from the view whose centre is angularly nearest. A sample at
// image point (s, t) (pixel-edge coordinates) interpolates INVERSE depth bilinearly between the
// four surrounding pixel centres: 1/z is affine in image coordinates on a plane, so planar
// surfaces are reproduced exactly (for even H the horizontal plane through the optical centre
// lies between rows H/2 - 1 and H/2 and both rows are used). Where the four samples disagree by
// more than `discontinuity_rel` (an occluding edge) or some of them are misses, the nearest
// valid sample is used instead, so no phantom points appear between a foreground and a
// background surface and thin foreground objects are kept (nearest return wins).
// The horizontal range of a sample is z / cos(azimuth within the view), the distance in the
// horizontal plane, sqrt(x^2 + z^2) in camera frame.
//
// Output: a LaserScan with angle_min = 0, angle_increment = 2 pi / num_beams, range_min = 0,
// range_max = max_range_m. Beams with no return within max_range_m have range +inf
// (LaserScan kNoReturn: free up to range_max).
#pragma once

#include <vector>

#include "safevln/core/image.h"
#include "safevln/sensors/laser_scan.h"

namespace safevln {

// How the depth views of a panorama are arranged around the agent.
struct PanoramaGeometry {
  float hfov_rad = 0.0f;
  // Yaw of view i relative to the agent heading, CCW positive (habitat convention).
  std::vector<float> view_yaw_rad;
  // Height above the floor of the camera the views were rendered with (informational: the
  // LiDAR plane is the camera's horizontal plane).
  float camera_height_m = 1.0f;

  // The standard rig: 12 views, view i at -i * 30 deg (i.e. i * 30 deg clockwise), HFOV 90.
  static PanoramaGeometry Standard12(float camera_height_m = 1.0f);
  void Validate() const;  // throws ConfigError
};

struct Lidar2DConfig {
  int num_beams = 1440;  // 0.25 deg resolution over 360 deg
  float max_range_m = 3.0f;
  float discontinuity_rel = 0.1f;  // relative inverse-depth spread treated as an edge
  void Validate() const;           // throws ConfigError
};

struct Lidar3DConfig {
  int num_beams = 1440;
  float max_range_m = 3.0f;
  float vertical_fov_rad = 0.39269908f;  // 22.5 deg, symmetric about the horizontal plane
  // 0 = dense: every pixel whose elevation lies within the vertical FOV contributes (no thin
  // obstacle between channels can be missed). > 0 = that many channels evenly spread over the
  // FOV, edges included (16 -> 1.5 deg apart), sampled like the 2-D LiDAR.
  int num_channels = 0;
  float discontinuity_rel = 0.1f;
  void Validate() const;  // throws ConfigError
};

// A LiDAR bound to one panorama layout: precomputes where every beam reads the views (view,
// image column, azimuth), so repeated scans only sample depth. Views passed to Scan2D/Scan3D
// must be `width` x `height`, one per geometry view; config.num_beams must equal num_beams.
class DepthLidar {
 public:
  DepthLidar(const PanoramaGeometry& geometry, int width, int height, int num_beams = 1440);

  // 2-D LiDAR in the horizontal plane of the cameras.
  LaserScan Scan2D(const std::vector<ImageF>& views, const Lidar2DConfig& config = {}) const;
  // 3-D LiDAR: per beam heading, the minimum horizontal range over the vertical angles within
  // the vertical FOV, i.e. a 2-D scan of the nearest obstacle in a vertical fan.
  LaserScan Scan3D(const std::vector<ImageF>& views, const Lidar3DConfig& config = {}) const;

  int num_beams() const { return static_cast<int>(beams_.size()); }

 private:
  struct Beam {
    bool visible = false;  // some view sees this direction
    int view = 0;
    float s = 0.0f;        // image x of the beam, pixel-edge coordinates
    float cos_az = 1.0f;   // cos of the azimuth inside the view
    int column = 0;        // pixel column containing s
    float stretch = 1.0f;  // horizontal range / z-depth at that column's centre
  };
  void CheckViews(const std::vector<ImageF>& views) const;

  int width_, height_, num_views_;
  float f_, cx_, cy_;
  std::vector<Beam> beams_;
};

// One-shot conveniences (build a DepthLidar per call).
LaserScan SimulateLidar2D(const std::vector<ImageF>& views, const PanoramaGeometry& geometry,
                          const Lidar2DConfig& config = {});
LaserScan SimulateLidar3D(const std::vector<ImageF>& views, const PanoramaGeometry& geometry,
                          const Lidar3DConfig& config = {});

}  // namespace safevln
