#include "safevln/core/math.h"

#include <cstdio>

#include "safevln/core/error.h"

namespace safevln {

double WrapAngle(double rad) {
  double a = std::fmod(rad + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double WrapAngle2Pi(double rad) {
  double a = std::fmod(rad, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  if (a >= 2.0 * kPi) a = 0.0;
  return a;
}

Vec3f ForwardFromYaw(float yaw_rad) { return Vec3f(-std::sin(yaw_rad), 0.0f, -std::cos(yaw_rad)); }

Quatf QuatFromYaw(float yaw_rad) {
  return Quatf(std::cos(yaw_rad / 2.0f), 0.0f, std::sin(yaw_rad / 2.0f), 0.0f);
}

float YawFromQuat(const Quatf& q) {
  const Vec3f f = q.normalized() * Vec3f(0.0f, 0.0f, -1.0f);
  return std::atan2(-f.x(), -f.z());
}

void CheckFinitePosition(const Vec3f& position, const std::string& file, const std::string& field) {
  if (AllFinite(position)) return;
  char got[96];
  std::snprintf(got, sizeof(got), "(%g, %g, %g)", position.x(), position.y(), position.z());
  ThrowInput(file, field, std::string("expected 3 finite numbers, got ") + got);
}

void CheckFiniteAngle(double rad, const std::string& file, const std::string& field) {
  if (std::isfinite(rad)) return;
  ThrowInput(file, field,
             std::string("expected a finite angle, got ") + (std::isnan(rad) ? "nan"
                                                             : rad > 0       ? "inf"
                                                                             : "-inf"));
}

float YawTowards(const Vec3f& from, const Vec3f& to) {
  const Vec3f d = to - from;
  return std::atan2(-d.x(), -d.z());
}

}  // namespace safevln
