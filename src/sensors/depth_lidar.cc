#include "safevln/sensors/depth_lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/math.h"

namespace safevln {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kDepthScaleM = 10.0f;  // normalised depth 1.0 = 10 m

// Where a beam enters the panorama: the view whose centre is nearest and the beam's azimuth
// inside it (CCW). Returns false when no view can see that direction.
bool PickView(const PanoramaGeometry& g, double phi, int* view, double* azimuth) {
  constexpr double kTwoPi = 2.0 * kPi;
  double best = kInf;
  for (size_t k = 0; k < g.view_yaw_rad.size(); ++k) {
    double az = phi - g.view_yaw_rad[k];
    az -= kTwoPi * std::nearbyint(az / kTwoPi);  // to [-pi, pi], cheaper than fmod
    if (std::fabs(az) < std::fabs(best)) {
      best = az;
      *view = static_cast<int>(k);
    }
  }
  *azimuth = best;
  return std::fabs(best) < g.hfov_rad / 2.0;
}

float InverseDepth(const ImageF& img, int u, int v) {
  const float d = img.data[static_cast<size_t>(v) * img.width + u];
  return d > 0.0f ? 1.0f / (d * kDepthScaleM) : 0.0f;
}

// z-depth at image point (s, t) in pixel-edge coordinates: bilinear in inverse depth over the
// four surrounding pixel centres, or the nearest of them at an edge (see depth_lidar.h).
// Returns +inf for a miss or a point outside the image.
float SampleZ(const ImageF& img, float s, float t, float discontinuity_rel) {
  if (!(s >= 0.0f && s <= img.width && t >= 0.0f && t <= img.height)) return kInf;
  const float a = s - 0.5f, b = t - 0.5f;
  const int u0 = static_cast<int>(std::floor(a)), v0 = static_cast<int>(std::floor(b));
  const float fu = a - u0, fv = b - v0;
  const int us[2] = {std::max(u0, 0), std::min(u0 + 1, img.width - 1)};
  const int vs[2] = {std::max(v0, 0), std::min(v0 + 1, img.height - 1)};
  const float wu[2] = {1.0f - fu, fu}, wv[2] = {1.0f - fv, fv};
  float weighted = 0.0f, lo = kInf, hi = 0.0f;
  bool all_hit = true;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const float w = wu[i] * wv[j];
      if (w <= 0.0f) continue;
      const float inv = InverseDepth(img, us[i], vs[j]);
      if (inv <= 0.0f) {
        all_hit = false;
        continue;
      }
      weighted += w * inv;
      lo = std::min(lo, inv);
      hi = std::max(hi, inv);
    }
  }
  if (hi <= 0.0f) return kInf;
  if (all_hit && hi - lo <= discontinuity_rel * hi) return 1.0f / weighted;
  return 1.0f / hi;  // nearest valid sample
}

LaserScan EmptyScan(int num_beams, float max_range_m) {
  LaserScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = static_cast<float>(2.0 * kPi / num_beams);
  scan.range_min = 0.0f;
  scan.range_max = max_range_m;
  scan.ranges.assign(num_beams, kInf);
  return scan;
}

}  // namespace

PanoramaGeometry PanoramaGeometry::Standard12(float camera_height_m) {
  PanoramaGeometry g;
  g.hfov_rad = static_cast<float>(DegToRad(90.0));
  for (int i = 0; i < 12; ++i) g.view_yaw_rad.push_back(static_cast<float>(DegToRad(-30.0 * i)));
  g.camera_height_m = camera_height_m;
  return g;
}

void PanoramaGeometry::Validate() const {
  if (!(hfov_rad > 0.0f && hfov_rad < kPi)) throw ConfigError("hfov_rad", "expected (0, pi)");
  if (view_yaw_rad.empty()) throw ConfigError("view_yaw_rad", "expected at least one view");
  for (float y : view_yaw_rad) {
    if (!std::isfinite(y)) throw ConfigError("view_yaw_rad", "expected finite angles");
  }
}

void Lidar2DConfig::Validate() const {
  if (num_beams < 1) throw ConfigError("num_beams", "expected >= 1");
  if (!(max_range_m > 0.0f)) throw ConfigError("max_range_m", "expected > 0");
  if (!(discontinuity_rel >= 0.0f)) throw ConfigError("discontinuity_rel", "expected >= 0");
}

void Lidar3DConfig::Validate() const {
  if (num_beams < 1) throw ConfigError("num_beams", "expected >= 1");
  if (!(max_range_m > 0.0f)) throw ConfigError("max_range_m", "expected > 0");
  if (!(vertical_fov_rad >= 0.0f && vertical_fov_rad < kPi)) {
    throw ConfigError("vertical_fov_rad", "expected [0, pi)");
  }
  if (num_channels < 0) throw ConfigError("num_channels", "expected >= 0 (0 = dense)");
  if (!(discontinuity_rel >= 0.0f)) throw ConfigError("discontinuity_rel", "expected >= 0");
}

DepthLidar::DepthLidar(const PanoramaGeometry& geometry, int width, int height, int num_beams)
    : width_(width), height_(height), num_views_(static_cast<int>(geometry.view_yaw_rad.size())) {
  geometry.Validate();
  SAFEVLN_CHECK(width > 0 && height > 0 && num_beams > 0);
  f_ = (width / 2.0f) / std::tan(geometry.hfov_rad / 2.0f);
  cx_ = width / 2.0f;
  cy_ = height / 2.0f;
  beams_.resize(num_beams);
  for (int i = 0; i < num_beams; ++i) {
    Beam& b = beams_[i];
    double az = 0.0;
    b.visible = PickView(geometry, 2.0 * kPi * i / num_beams, &b.view, &az);
    // Camera x is right, so a CCW (leftward) azimuth has negative x: u = cx - f tan(az).
    b.s = cx_ - f_ * static_cast<float>(std::tan(az));
    b.cos_az = static_cast<float>(std::cos(az));
    b.column = std::clamp(static_cast<int>(std::floor(b.s)), 0, width - 1);
    const float xn = (b.column + 0.5f - cx_) / f_;
    b.stretch = std::sqrt(1.0f + xn * xn);
  }
}

void DepthLidar::CheckViews(const std::vector<ImageF>& views) const {
  SAFEVLN_CHECK(static_cast<int>(views.size()) == num_views_);
  for (const ImageF& v : views) {
    SAFEVLN_CHECK(v.width == width_ && v.height == height_ && v.channels == 1);
  }
}

LaserScan DepthLidar::Scan2D(const std::vector<ImageF>& views, const Lidar2DConfig& config) const {
  config.Validate();
  SAFEVLN_CHECK(config.num_beams == num_beams());
  CheckViews(views);
  LaserScan scan = EmptyScan(num_beams(), config.max_range_m);
  for (int i = 0; i < num_beams(); ++i) {
    const Beam& b = beams_[i];
    if (!b.visible) continue;
    const float r = SampleZ(views[b.view], b.s, cy_, config.discontinuity_rel) / b.cos_az;
    if (r <= config.max_range_m) scan.ranges[i] = r;
  }
  return scan;
}

LaserScan DepthLidar::Scan3D(const std::vector<ImageF>& views, const Lidar3DConfig& config) const {
  config.Validate();
  SAFEVLN_CHECK(config.num_beams == num_beams());
  CheckViews(views);
  LaserScan scan = EmptyScan(num_beams(), config.max_range_m);
  const float half_fov = config.vertical_fov_rad / 2.0f;
  const float tan_half = std::tan(half_fov);
  std::vector<float> tan_elevation;
  for (int c = 0; c < config.num_channels; ++c) {
    const float e = config.num_channels == 1
                        ? 0.0f
                        : -half_fov + config.vertical_fov_rad * c / (config.num_channels - 1);
    tan_elevation.push_back(std::tan(e));
  }
  for (int i = 0; i < num_beams(); ++i) {
    const Beam& b = beams_[i];
    if (!b.visible) continue;
    const ImageF& img = views[b.view];
    float r = kInf;
    if (config.num_channels == 0) {
      // Dense: every pixel of the beam's column whose centre elevation e satisfies
      // |tan e| = |yn| / stretch <= tan(half_fov), yn = (cy - (v + 0.5)) / f.
      const float half_rows = tan_half * b.stretch * f_;
      const int v_lo = std::max(0, static_cast<int>(std::ceil(cy_ - half_rows - 0.5f)));
      const int v_hi = std::min(height_ - 1, static_cast<int>(std::floor(cy_ + half_rows - 0.5f)));
      float nearest = kInf;  // smallest positive normalised depth; one multiply at the end
      const float* column = img.data.data() + b.column;
      for (int v = v_lo; v <= v_hi; ++v) {
        const float d = column[static_cast<size_t>(v) * width_];
        if (d > 0.0f && d < nearest) nearest = d;
      }
      r = nearest * kDepthScaleM * b.stretch;
    } else {
      for (float te : tan_elevation) {
        // Ray (-sin az cos e, sin e, -cos az cos e): yn = y / -z = tan(e) / cos(az).
        const float t = cy_ - f_ * te / b.cos_az;
        r = std::min(r, SampleZ(img, b.s, t, config.discontinuity_rel) / b.cos_az);
      }
    }
    if (r <= config.max_range_m) scan.ranges[i] = r;
  }
  return scan;
}

LaserScan SimulateLidar2D(const std::vector<ImageF>& views, const PanoramaGeometry& geometry,
                          const Lidar2DConfig& config) {
  config.Validate();
  SAFEVLN_CHECK(!views.empty());
  return DepthLidar(geometry, views[0].width, views[0].height, config.num_beams)
      .Scan2D(views, config);
}

LaserScan SimulateLidar3D(const std::vector<ImageF>& views, const PanoramaGeometry& geometry,
                          const Lidar3DConfig& config) {
  config.Validate();
  SAFEVLN_CHECK(!views.empty());
  return DepthLidar(geometry, views[0].width, views[0].height, config.num_beams)
      .Scan3D(views, config);
}

}  // namespace safevln
