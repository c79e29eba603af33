#include "safevln/render/ray_scene.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "ray_scene_impl.h"
#include "safevln/core/check.h"

namespace safevln {
namespace {

void OnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", static_cast<int>(code), message ? message : "");
  std::abort();
}

// One device per process: Embree shares its worker threads and memory pools across scenes.
RTCDevice SharedDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    SAFEVLN_CHECK(d != nullptr);
    rtcSetDeviceErrorFunction(d, &OnEmbreeError, nullptr);
    return d;
  }();
  return device;
}

// Embree's Ng = (v1 - v0) x (v2 - v0) points to the CCW front side.
bool IsBackFace(float dx, float dy, float dz, float nx, float ny, float nz) {
  return dx * nx + dy * ny + dz * nz > 0.0f;
}

// Debian's Embree is built without back-face culling, so culling is a context filter: a hit
// whose geometric normal (Embree's Ng = (v1 - v0) x (v2 - v0), the CCW front side) points
// along the ray is rejected and traversal continues, exactly as built-in culling would.
void CullBackFaces(const RTCFilterFunctionNArguments* args) {
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    if (IsBackFace(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i),
                   RTCRayN_dir_z(args->ray, n, i), RTCHitN_Ng_x(args->hit, n, i),
                   RTCHitN_Ng_y(args->hit, n, i), RTCHitN_Ng_z(args->hit, n, i))) {
      args->valid[i] = 0;
    }
  }
}

// Embree asserts (and aborts the process) on a NaN or infinite ray.
void CheckRay(const Vec3f& origin, const Vec3f& dir) {
  CheckFinitePosition(origin, "", "ray origin");
  CheckFinitePosition(dir, "", "ray direction");
}

RTCRayHit MakeRayHit(const Vec3f& o, const Vec3f& d, float tnear, float tmax) {
  RTCRayHit rh{};
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = tnear;
  rh.ray.tfar = tmax;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace

// Culling through the filter costs ~60 % of the trace time (the filter runs on every candidate
// hit), while a closest hit on a back face is rare. So trace without the filter, and re-trace
// with it only the lanes whose closest hit is a back face: when the closest hit overall is a
// front face it is also the closest front face, so the result equals full culling.
void Intersect16(const int* valid, RTCScene scene, FaceCulling culling, RTCRayHit16* packet) {
  alignas(64) float tfar[16];
  for (int i = 0; i < 16; ++i) tfar[i] = packet->ray.tfar[i];
  RTCIntersectContext ctx;
  InitContext(FaceCulling::kNone, &ctx);
  rtcIntersect16(valid, scene, &ctx, packet);
  if (culling == FaceCulling::kNone) return;
  alignas(64) int retry[16];
  bool any = false;
  for (int i = 0; i < 16; ++i) {
    const bool back = valid[i] == -1 && packet->hit.geomID[i] != RTC_INVALID_GEOMETRY_ID &&
                      IsBackFace(packet->ray.dir_x[i], packet->ray.dir_y[i], packet->ray.dir_z[i],
                                 packet->hit.Ng_x[i], packet->hit.Ng_y[i], packet->hit.Ng_z[i]);
    retry[i] = back ? -1 : 0;
    if (!back) continue;
    any = true;
    packet->ray.tfar[i] = tfar[i];
    packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  if (!any) return;
  InitContext(FaceCulling::kBack, &ctx);
  rtcIntersect16(retry, scene, &ctx, packet);
}

void Intersect1(RTCScene scene, FaceCulling culling, RTCRayHit* rh) {
  const float tfar = rh->ray.tfar;
  RTCIntersectContext ctx;
  InitContext(FaceCulling::kNone, &ctx);
  rtcIntersect1(scene, &ctx, rh);
  if (culling == FaceCulling::kNone || rh->hit.geomID == RTC_INVALID_GEOMETRY_ID ||
      !IsBackFace(rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z, rh->hit.Ng_x, rh->hit.Ng_y,
                  rh->hit.Ng_z)) {
    return;
  }
  rh->ray.tfar = tfar;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  InitContext(FaceCulling::kBack, &ctx);
  rtcIntersect1(scene, &ctx, rh);
}

void InitContext(FaceCulling culling, RTCIntersectContext* ctx) {
  rtcInitIntersectContext(ctx);
  // The default (incoherent) context makes rtcIntersect16 trace its lanes one by one; our
  // packets are coherent (4x4 pixel tiles, neighbouring LiDAR beams), and packet traversal is
  // 3x faster for them. Results are unchanged.
  ctx->flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  ctx->filter = culling == FaceCulling::kBack ? &CullBackFaces : nullptr;
}

RayScene::Impl::~Impl() {
  for (auto& g : obstacles) {
    if (g) rtcReleaseGeometry(g->geometry);
  }
  if (static_data) rtcReleaseGeometry(static_data->geometry);
  if (scene) rtcReleaseScene(scene);
  if (static_scene) rtcReleaseScene(static_scene);
}

std::unique_ptr<GeometryData> RayScene::Impl::Attach(RTCScene target, const Mesh& mesh,
                                                     int obstacle_id,
                                                     const TriangleLabel* label_override,
                                                     unsigned* geom_id) {
  mesh.CheckConsistent();
  const size_t nt = mesh.NumTriangles();
  auto data = std::make_unique<GeometryData>();
  data->obstacle_id = obstacle_id;
  data->geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* verts = static_cast<float*>(rtcSetNewGeometryBuffer(data->geometry, RTC_BUFFER_TYPE_VERTEX,
                                                            0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                            mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) verts[3 * i + k] = mesh.vertices[i][k];
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      data->geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  data->normals.resize(nt);
  data->albedo.resize(nt);
  data->labels.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = tri[k];
    const Vec3f n = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                        .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const float len = n.norm();
    data->normals[t] = len > 0.0f ? Vec3f(n / len) : Vec3f::Zero();
    const uint32_t m = mesh.triangle_material[t];
    data->albedo[t] = m < mesh.materials.size() ? mesh.materials[m].albedo : Material().albedo;
    data->labels[t] = label_override ? *label_override : mesh.triangle_labels[t];
  }
  rtcCommitGeometry(data->geometry);
  *geom_id = rtcAttachGeometry(target, data->geometry);
  return data;
}

RayScene::RayScene(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.device = SharedDevice();
  im.num_static_triangles = mesh.NumTriangles();
  im.static_scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.static_scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  unsigned unused = 0;
  im.static_data = im.Attach(im.static_scene, mesh, -1, nullptr, &unused);
  rtcCommitScene(im.static_scene);
  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  RTCGeometry instance = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(instance, im.static_scene);
  const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
  rtcCommitGeometry(instance);
  rtcAttachGeometry(im.scene, instance);
  rtcReleaseGeometry(instance);  // the top-level scene holds it
  rtcCommitScene(im.scene);
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

int RayScene::AddObstacle(const Mesh& part, const std::optional<TriangleLabel>& label) {
  const int id = impl_->next_obstacle_id++;
  if (part.NumTriangles() == 0) {
    impl_->obstacle_geometry[id] = RTC_INVALID_GEOMETRY_ID;
    return id;
  }
  unsigned geom = 0;
  auto data = impl_->Attach(impl_->scene, part, id, label ? &*label : nullptr, &geom);
  if (geom >= impl_->obstacles.size()) impl_->obstacles.resize(geom + 1);
  impl_->obstacles[geom] = std::move(data);
  impl_->obstacle_geometry[id] = geom;
  rtcCommitScene(impl_->scene);
  return id;
}

bool RayScene::RemoveObstacle(int obstacle_id) {
  auto it = impl_->obstacle_geometry.find(obstacle_id);
  if (it == impl_->obstacle_geometry.end()) return false;
  const unsigned geom = it->second;
  impl_->obstacle_geometry.erase(it);
  if (geom == RTC_INVALID_GEOMETRY_ID) return true;
  rtcDetachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(impl_->obstacles[geom]->geometry);
  impl_->obstacles[geom].reset();
  rtcCommitScene(impl_->scene);
  return true;
}

int RayScene::NumObstacles() const { return static_cast<int>(impl_->obstacle_geometry.size()); }

size_t RayScene::NumStaticTriangles() const { return impl_->num_static_triangles; }

std::optional<RayHit> RayScene::Cast(const Vec3f& origin, const Vec3f& dir, float tmax,
                                     const CastOptions& opt) const {
  CheckRay(origin, dir);
  RTCRayHit rh = MakeRayHit(origin, dir, opt.tnear, tmax);
  Intersect1(impl_->scene, opt.culling, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const GeometryData& g = impl_->Geometry(rh.hit.instID[0], rh.hit.geomID);
  RayHit hit;
  hit.distance = rh.ray.tfar;
  hit.triangle = rh.hit.primID;
  hit.obstacle_id = g.obstacle_id;
  hit.normal = g.normals[rh.hit.primID];
  hit.front_face = hit.normal.dot(dir) <= 0.0f;
  hit.label = g.labels[rh.hit.primID];
  hit.albedo = g.albedo[rh.hit.primID];
  return hit;
}

bool RayScene::Occluded(const Vec3f& origin, const Vec3f& dir, float tmax,
                        const CastOptions& opt) const {
  CheckRay(origin, dir);
  RTCIntersectContext ctx;
  InitContext(opt.culling, &ctx);
  RTCRay ray = MakeRayHit(origin, dir, opt.tnear, tmax).ray;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
}

void RayScene::CastMany(const std::vector<Vec3f>& origins, const std::vector<Vec3f>& dirs,
                        float tmax, std::vector<float>* distances, std::vector<int>* obstacle_ids,
                        const CastOptions& opt) const {
  SAFEVLN_CHECK(origins.size() == 1 || origins.size() == dirs.size());
  SAFEVLN_CHECK(distances != nullptr);
  for (const Vec3f& o : origins) CheckFinitePosition(o, "", "ray origin");
  for (const Vec3f& d : dirs) CheckFinitePosition(d, "", "ray direction");
  const size_t n = dirs.size();
  distances->assign(n, kInfDistance);
  if (obstacle_ids) obstacle_ids->assign(n, -2);
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (size_t base = 0; base < n; base += 16) {
    for (int i = 0; i < 16; ++i) {
      const size_t r = base + i;
      valid[i] = r < n ? -1 : 0;
      const Vec3f& o = origins[origins.size() == 1 ? 0 : (r < n ? r : 0)];
      const Vec3f d = r < n ? dirs[r] : Vec3f(0, 0, -1);
      packet.ray.org_x[i] = o.x();
      packet.ray.org_y[i] = o.y();
      packet.ray.org_z[i] = o.z();
      packet.ray.dir_x[i] = d.x();
      packet.ray.dir_y[i] = d.y();
      packet.ray.dir_z[i] = d.z();
      packet.ray.tnear[i] = opt.tnear;
      packet.ray.tfar[i] = tmax;
      packet.ray.time[i] = 0.0f;
      packet.ray.mask[i] = 0xFFFFFFFFu;
      packet.ray.id[i] = 0;
      packet.ray.flags[i] = 0;
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    Intersect16(valid, impl_->scene, opt.culling, &packet);
    for (int i = 0; i < 16 && base + i < n; ++i) {
      const unsigned geom = packet.hit.geomID[i];
      if (geom == RTC_INVALID_GEOMETRY_ID) continue;
      (*distances)[base + i] = packet.ray.tfar[i];
      if (obstacle_ids) {
        (*obstacle_ids)[base + i] = impl_->Geometry(packet.hit.instID[0][i], geom).obstacle_id;
      }
    }
  }
}

}  // namespace safevln
