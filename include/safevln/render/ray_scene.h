// Ray-casting view of a Mesh (Embree behind a pimpl): static scene geometry plus dynamic
// obstacles that can be attached and detached at run time. Cameras and LiDAR sweeps cast here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/scene/mesh.h"

namespace safevln {

constexpr float kInfDistance = std::numeric_limits<float>::infinity();

// Back faces (seen from behind a counter-clockwise triangle) are invisible to cameras, like in
// the reference renderer; geometric queries may want to see them.
enum class FaceCulling { kBack, kNone };

struct CastOptions {
  float tnear = 0.0f;  // hits with t < tnear are ignored (ray parameter units)
  FaceCulling culling = FaceCulling::kBack;
};

struct RayHit {
  float distance = 0.0f;         // ray parameter t of the hit (metres when the direction is unit)
  uint32_t triangle = 0;         // index into the static mesh, or into the obstacle's part mesh
  int obstacle_id = -1;          // -1 for the static scene, else the id from AddObstacle
  Vec3f normal = Vec3f::Zero();  // unit front-face (CCW) normal of the triangle, world frame
  bool front_face = true;        // the ray arrived from the front side
  TriangleLabel label;
  Vec3f albedo = Vec3f::Zero();
};

// Not copyable; movable. Every cast throws InputError (field "ray origin"/"ray direction") on a
// non-finite ray, which Embree would abort on. Casting is thread-safe; AddObstacle/RemoveObstacle
// must not run concurrently with casts or renders on the same scene.
class RayScene {
 public:
  explicit RayScene(const Mesh& mesh);
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Attaches `part` (its own triangles, labels and materials) as a dynamic obstacle and
  // re-commits the scene. Returns an id >= 0 (never reused). `label`, when given, replaces the
  // labels of all triangles of the part.
  int AddObstacle(const Mesh& part, const std::optional<TriangleLabel>& label = std::nullopt);
  // Detaches the obstacle; false when the id is unknown.
  bool RemoveObstacle(int obstacle_id);
  int NumObstacles() const;
  size_t NumStaticTriangles() const;

  // Closest hit along origin + t dir with opt.tnear <= t <= tmax; nullopt on a miss.
  std::optional<RayHit> Cast(const Vec3f& origin, const Vec3f& dir, float tmax = kInfDistance,
                             const CastOptions& opt = {}) const;
  // True when anything lies on the segment (tnear, tmax) (back faces count when culling=kNone).
  bool Occluded(const Vec3f& origin, const Vec3f& dir, float tmax,
                const CastOptions& opt = {}) const;
  // Casts dirs.size() rays in 16-wide packets. origins has size 1 (shared origin) or
  // dirs.size(). distances[i] = hit t or kInfDistance on a miss. When obstacle_ids is given it
  // receives -1 (static scene), the obstacle id, or -2 (miss) per ray. Same results as Cast.
  void CastMany(const std::vector<Vec3f>& origins, const std::vector<Vec3f>& dirs, float tmax,
                std::vector<float>* distances, std::vector<int>* obstacle_ids = nullptr,
                const CastOptions& opt = {}) const;

  struct Impl;
  // For the renderer in this module only (the type is defined in src/render).
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace safevln
