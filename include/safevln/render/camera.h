// Pinhole camera in the Habitat frame: camera x right, y up, looking along -z; yaw CCW about
// +y (yaw 0 looks along world -z), pitch positive looks up. Row 0 is the top of the image.
#pragma once

#include <Eigen/Core>

#include "safevln/core/math.h"

namespace safevln {

struct PinholeCamera {
  int width = 256;
  int height = 256;
  float hfov_rad = static_cast<float>(kPi / 2);
  Vec3f position = Vec3f::Zero();
  float yaw_rad = 0.0f;
  float pitch_rad = 0.0f;

  // fx = fy = (W/2)/tan(hfov/2); principal point at the image centre.
  float Focal() const;
  float Cx() const { return 0.5f * static_cast<float>(width); }
  float Cy() const { return 0.5f * static_cast<float>(height); }
  // Columns are the camera axes x, y, z expressed in the world frame.
  Eigen::Matrix3f WorldFromCamera() const;
  // Camera-frame direction (x_n, y_n, -1) through continuous pixel coordinate (u, v), u in
  // [0, W] from the left edge, v in [0, H] from the top; pixel (x, y)'s centre is
  // (x + 0.5, y + 0.5). The ray parameter of a hit along it equals the z-depth.
  Vec3f CameraRay(float u, float v) const;
  // World-frame unnormalised direction of pixel (x, y)'s centre: WorldFromCamera * CameraRay.
  Vec3f PixelRay(int x, int y) const;
  // Aborts on non-positive size or hfov outside (0, pi).
  void Check() const;
};

// CameraRay with the intrinsics passed in (the renderer hoists Focal() out of its pixel loop);
// the same arithmetic, so results are bit-identical.
inline Vec3f PinholeRay(float u, float v, float cx, float cy, float focal) {
  return Vec3f((u - cx) / focal, (cy - v) / focal, -1.0f);
}

// rot * d written out in scalar operations, so the renderer and PixelRay agree bit for bit.
inline Vec3f RotateDir(const Eigen::Matrix3f& rot, const Vec3f& d) {
  return Vec3f(rot(0, 0) * d.x() + rot(0, 1) * d.y() + rot(0, 2) * d.z(),
               rot(1, 0) * d.x() + rot(1, 1) * d.y() + rot(1, 2) * d.z(),
               rot(2, 0) * d.x() + rot(2, 1) * d.y() + rot(2, 2) * d.z());
}

}  // namespace safevln
