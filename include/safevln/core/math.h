// Math types and the Habitat frame: right-handed, y up, -z forward, yaw CCW about +y, metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace safevln {

using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Quatf = Eigen::Quaternionf;

constexpr double kPi = 3.14159265358979323846;

inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// Wraps to (-pi, pi].
double WrapAngle(double rad);
// Wraps to [0, 2 pi).
double WrapAngle2Pi(double rad);

// Unit forward direction of an agent with yaw `yaw_rad`: (-sin t, 0, -cos t).
Vec3f ForwardFromYaw(float yaw_rad);
// Yaw-only quaternion q = (0, sin(t/2), 0, cos(t/2)).
Quatf QuatFromYaw(float yaw_rad);
// Yaw of a (possibly not yaw-only) rotation: heading of its forward vector.
float YawFromQuat(const Quatf& q);
// Yaw that points from `from` toward `to` in the horizontal plane.
float YawTowards(const Vec3f& from, const Vec3f& to);

// Matterport (z-up) -> Habitat (y-up): habitat (x, y, z) = matterport (x, z, -y).
inline Vec3f MatterportToHabitat(const Vec3f& m) { return Vec3f(m.x(), m.z(), -m.y()); }

inline bool AllFinite(const Vec3f& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Pose checks of the public entry points (simulator, renderer, ray casts): a NaN or infinite
// coordinate must fail with InputError(file, field, "expected ..., got (nan, 0, 1)") instead
// of reaching Embree or Detour. `file` may be "" (the error then names "<input>").
void CheckFinitePosition(const Vec3f& position, const std::string& file, const std::string& field);
void CheckFiniteAngle(double rad, const std::string& file, const std::string& field);

// Axis-aligned bounding box.
struct Aabb {
  Vec3f min = Vec3f::Constant(INFINITY);
  Vec3f max = Vec3f::Constant(-INFINITY);
  void Extend(const Vec3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  // The box spanned by two opposite corners (in any order).
  static Aabb Of(float x0, float y0, float z0, float x1, float y1, float z1) {
    Aabb b;
    b.Extend(Vec3f(x0, y0, z0));
    b.Extend(Vec3f(x1, y1, z1));
    return b;
  }
  bool Empty() const { return !(min.x() <= max.x()); }
  Vec3f Size() const { return Empty() ? Vec3f::Zero() : Vec3f(max - min); }
};

}  // namespace safevln
