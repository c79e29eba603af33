#include "safevln/render/render.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "parallel.h"
#include "ray_scene_impl.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

// 4x4 pixels = one 16-ray packet; one task = one row of tiles of one camera.
constexpr int kTile = 4;
constexpr int kGammaLevels = 4096;

// Resizes an image only when its shape changes, so repeated renders reuse their buffers.
template <typename T>
void Shape(const PinholeCamera& cam, int channels, bool wanted, Image<T>* img) {
  if (!wanted) {
    *img = Image<T>();
    return;
  }
  if (img->width != cam.width || img->height != cam.height || img->channels != channels) {
    *img = Image<T>(cam.width, cam.height, channels);
  }
}

void ShapeView(const PinholeCamera& cam, unsigned modalities, RenderedView* view) {
  Shape(cam, 1, (modalities & kModalityDepth) != 0, &view->depth);
  Shape(cam, 3, (modalities & kModalityRgb) != 0, &view->rgb);
  Shape(cam, 1, (modalities & kModalitySemantic) != 0, &view->instance_id);
  Shape(cam, 1, (modalities & kModalitySemantic) != 0, &view->class_id);
}

// Linear [0, 1] -> 8-bit with gamma 1/2.2, tabulated (pow per channel dominated RGB renders).
const std::array<uint8_t, kGammaLevels + 1>& GammaTable() {
  static const auto table = [] {
    std::array<uint8_t, kGammaLevels + 1> t{};
    for (int i = 0; i <= kGammaLevels; ++i) {
      const double s = std::pow(static_cast<double>(i) / kGammaLevels, 1.0 / 2.2);
      t[i] = static_cast<uint8_t>(s * 255.0 + 0.5);
    }
    return t;
  }();
  return table;
}

uint8_t EncodeColour(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return GammaTable()[static_cast<int>(c * kGammaLevels + 0.5f)];
}

struct TileContext {
  const RayScene::Impl* scene;
  const PinholeCamera* cam;
  Eigen::Matrix3f rot;
  std::vector<float> xn;  // (x + 0.5 - cx) / f per column, as in PinholeRay
  std::vector<float> yn;  // (cy - y - 0.5) / f per row
  unsigned modalities;
  const RenderConfig* cfg;
  RenderedView* view;
};

void WriteMiss(const TileContext& tc, int x, int y) {
  if (tc.modalities & kModalityDepth) tc.view->depth.at(x, y) = 0.0f;
  if (tc.modalities & kModalityRgb) {
    for (int c = 0; c < 3; ++c) tc.view->rgb.at(x, y, c) = 0;
  }
  if (tc.modalities & kModalitySemantic) {
    tc.view->instance_id.at(x, y) = -1;
    tc.view->class_id.at(x, y) = -1;
  }
}

void WriteHit(const TileContext& tc, int x, int y, const GeometryData& g, unsigned prim, float t,
              const Vec3f& dir) {
  if (tc.modalities & kModalityDepth) tc.view->depth.at(x, y) = DepthValue(t, *tc.cfg);
  if (tc.modalities & kModalityRgb) {
    const float cosine = std::max(0.0f, -g.normals[prim].dot(dir.normalized()));
    const float ambient = tc.cfg->ambient;
    const float light = cosine > 0.0f ? ambient + (1.0f - ambient) * cosine : 0.0f;
    for (int c = 0; c < 3; ++c) tc.view->rgb.at(x, y, c) = EncodeColour(g.albedo[prim][c] * light);
  }
  if (tc.modalities & kModalitySemantic) {
    tc.view->instance_id.at(x, y) = g.labels[prim].instance_id;
    tc.view->class_id.at(x, y) = g.labels[prim].class_id;
  }
}

// The fields Embree never writes, set once per task.
void InitPacket(const TileContext& tc, RTCRayHit16* packet) {
  const Vec3f& o = tc.cam->position;
  for (int i = 0; i < 16; ++i) {
    packet->ray.org_x[i] = o.x();
    packet->ray.org_y[i] = o.y();
    packet->ray.org_z[i] = o.z();
    packet->ray.tnear[i] = tc.cfg->near_m;
    packet->ray.time[i] = 0.0f;
    packet->ray.mask[i] = 0xFFFFFFFFu;
    packet->ray.id[i] = 0;
    packet->ray.flags[i] = 0;
  }
}

void TraceTile(const TileContext& tc, int x0, int y0, RTCRayHit16* packet) {
  alignas(64) int valid[16];
  alignas(64) float xs[16], ys[16];
  const int w = tc.cam->width, h = tc.cam->height;
  for (int i = 0; i < 16; ++i) {
    const int x = x0 + i % kTile, y = y0 + i / kTile;
    valid[i] = x < w && y < h ? -1 : 0;
    xs[i] = tc.xn[std::min(x, w - 1)];
    ys[i] = tc.yn[std::min(y, h - 1)];
  }
  // RotateDir(rot, (x, y, -1)) lane by lane, in the same operation order (bit-identical).
  const Eigen::Matrix3f& r = tc.rot;
  for (int i = 0; i < 16; ++i) {
    packet->ray.dir_x[i] = r(0, 0) * xs[i] + r(0, 1) * ys[i] + r(0, 2) * -1.0f;
    packet->ray.dir_y[i] = r(1, 0) * xs[i] + r(1, 1) * ys[i] + r(1, 2) * -1.0f;
    packet->ray.dir_z[i] = r(2, 0) * xs[i] + r(2, 1) * ys[i] + r(2, 2) * -1.0f;
    packet->ray.tfar[i] = kInfDistance;
    packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  Intersect16(valid, tc.scene->scene, FaceCulling::kBack, packet);
  for (int i = 0; i < 16; ++i) {
    if (!valid[i]) continue;
    const int x = x0 + i % kTile, y = y0 + i / kTile;
    if (packet->hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      WriteMiss(tc, x, y);
      continue;
    }
    const Vec3f d(packet->ray.dir_x[i], packet->ray.dir_y[i], packet->ray.dir_z[i]);
    const GeometryData& g = tc.scene->Geometry(packet->hit.instID[0][i], packet->hit.geomID[i]);
    WriteHit(tc, x, y, g, packet->hit.primID[i], packet->ray.tfar[i], d);
  }
}

TileContext MakeContext(const RayScene& scene, const PinholeCamera& cam, unsigned modalities,
                        const RenderConfig& cfg, RenderedView* view) {
  TileContext tc{&scene.impl(), &cam, cam.WorldFromCamera(), {}, {}, modalities, &cfg, view};
  const float f = cam.Focal(), cx = cam.Cx(), cy = cam.Cy();
  for (int x = 0; x < cam.width; ++x) {
    tc.xn.push_back(PinholeRay(static_cast<float>(x) + 0.5f, 0.0f, cx, cy, f).x());
  }
  for (int y = 0; y < cam.height; ++y) {
    tc.yn.push_back(PinholeRay(0.0f, static_cast<float>(y) + 0.5f, cx, cy, f).y());
  }
  return tc;
}

}  // namespace

void RenderConfig::Validate() const {
  if (!(min_depth_m >= 0.0f)) throw ConfigError("render.min_depth_m", "must be >= 0");
  if (!(max_depth_m > min_depth_m)) {
    throw ConfigError("render.max_depth_m", "must be greater than min_depth_m");
  }
  if (!(near_m > 0.0f)) throw ConfigError("render.near_m", "must be > 0");
  if (!(ambient >= 0.0f && ambient <= 1.0f)) {
    throw ConfigError("render.ambient", "must be in [0, 1]");
  }
  if (num_threads < 1) throw ConfigError("render.num_threads", "must be >= 1");
}

void RenderViews(const RayScene& scene, const std::vector<PinholeCamera>& cameras,
                 unsigned modalities, const RenderConfig& cfg, std::vector<RenderedView>* views) {
  cfg.Validate();
  for (const PinholeCamera& cam : cameras) {  // Embree aborts on NaN rays
    CheckFinitePosition(cam.position, "", "camera position");
    CheckFiniteAngle(cam.yaw_rad, "", "camera yaw");
    CheckFiniteAngle(cam.pitch_rad, "", "camera pitch");
  }
  views->resize(cameras.size());
  std::vector<TileContext> contexts;
  std::vector<int> first_task;  // prefix sums of tasks per camera
  int num_tasks = 0;
  for (size_t c = 0; c < cameras.size(); ++c) {
    cameras[c].Check();
    ShapeView(cameras[c], modalities, &(*views)[c]);
    contexts.push_back(MakeContext(scene, cameras[c], modalities, cfg, &(*views)[c]));
    first_task.push_back(num_tasks);
    num_tasks += (cameras[c].height + kTile - 1) / kTile;
  }
  ParallelFor(num_tasks, cfg.num_threads, [&](int task) {
    const size_t c =
        std::upper_bound(first_task.begin(), first_task.end(), task) - first_task.begin() - 1;
    const TileContext& tc = contexts[c];
    const int y0 = (task - first_task[c]) * kTile;
    alignas(64) RTCRayHit16 packet;
    InitPacket(tc, &packet);
    for (int x0 = 0; x0 < tc.cam->width; x0 += kTile) TraceTile(tc, x0, y0, &packet);
  });
}

std::vector<RenderedView> RenderViews(const RayScene& scene,
                                      const std::vector<PinholeCamera>& cameras,
                                      unsigned modalities, const RenderConfig& cfg) {
  std::vector<RenderedView> views;
  RenderViews(scene, cameras, modalities, cfg, &views);
  return views;
}

RenderedView RenderView(const RayScene& scene, const PinholeCamera& camera, unsigned modalities,
                        const RenderConfig& cfg) {
  return std::move(RenderViews(scene, {camera}, modalities, cfg).front());
}

}  // namespace safevln
