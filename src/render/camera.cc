#include "safevln/render/camera.h"

#include <cmath>

#include "safevln/core/check.h"

namespace safevln {

float PinholeCamera::Focal() const {
  return 0.5f * static_cast<float>(width) / std::tan(0.5f * hfov_rad);
}

Eigen::Matrix3f PinholeCamera::WorldFromCamera() const {
  // R_y(yaw) * R_x(pitch): yaw 0 looks along -z; R_y(t) maps -z to ForwardFromYaw(t).
  const float cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const float cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  Eigen::Matrix3f ry, rx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  rx << 1, 0, 0, 0, cp, -sp, 0, sp, cp;
  return ry * rx;
}

Vec3f PinholeCamera::CameraRay(float u, float v) const {
  return PinholeRay(u, v, Cx(), Cy(), Focal());
}

Vec3f PinholeCamera::PixelRay(int x, int y) const {
  return RotateDir(WorldFromCamera(),
                   CameraRay(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f));
}

void PinholeCamera::Check() const {
  SAFEVLN_CHECK(width > 0 && height > 0);
  SAFEVLN_CHECK(hfov_rad > 0.0f && hfov_rad < static_cast<float>(kPi));
}

}  // namespace safevln
