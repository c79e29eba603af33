// Samples, targets and the binary cache of the waypoint predictor's data.
#include "safevln/nn/waypoint_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "safevln/core/byte_io.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/render/panorama.h"

namespace safevln {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr float kMaxObstacleRange = 3.25f;
constexpr char kCacheMagic[8] = {'S', 'V', 'W', 'P', 'D', 'A', 'T', 'A'};

double WrapTwoPi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

// Clockwise angle of direction (dx, dz) relative to heading yaw (habitat: forward = -z at 0).
double ClockwiseAngle(float dx, float dz, float yaw_rad) {
  const double ccw_world = std::atan2(-dx, -dz);  // yaw pointing at the direction
  return WrapTwoPi(-(ccw_world - yaw_rad));
}

Vec3f DirectionOfRow(int row, float yaw_rad) {
  const double yaw = yaw_rad - row * PolarGrid::kHeadingBinRad;
  return Vec3f(static_cast<float>(-std::sin(yaw)), 0.0f, static_cast<float>(-std::cos(yaw)));
}

}  // namespace

void WaypointSampleConfig::Validate() const {
  if (resolution < 16 || resolution > 512) throw ConfigError("data.resolution", "16..512");
  if (!(camera_height_m > 0.1f)) throw ConfigError("data.camera_height_m", "must be > 0.1");
  if (yaws_per_viewpoint < 1) throw ConfigError("data.yaws_per_viewpoint", "must be >= 1");
  if (!(jitter_m >= 0.0f)) throw ConfigError("data.jitter_m", "must be >= 0");
  if (!(min_target_m >= 0.0f && max_target_m > min_target_m)) {
    throw ConfigError("data.max_target_m", "need 0 <= min_target_m < max_target_m");
  }
  if (max_viewpoints_per_house < 0) throw ConfigError("data.max_viewpoints_per_house", ">= 0");
}

nlohmann::json WaypointSampleConfig::ToJson() const {
  return {{"resolution", resolution},
          {"camera_height_m", camera_height_m},
          {"yaws_per_viewpoint", yaws_per_viewpoint},
          {"jitter_m", jitter_m},
          {"min_target_m", min_target_m},
          {"max_target_m", max_target_m},
          {"seed", seed},
          {"max_viewpoints_per_house", max_viewpoints_per_house}};
}

std::vector<PolarTarget> NeighbourTargets(const WaypointHouse& house, int viewpoint,
                                          const Vec3f& floor, float yaw_rad,
                                          const WaypointSampleConfig& config) {
  std::vector<PolarTarget> out;
  for (int n : house.neighbours[static_cast<size_t>(viewpoint)]) {
    const Vec3f d = house.floor[static_cast<size_t>(n)] - floor;
    const float dist = std::hypot(d.x(), d.z());
    if (dist < config.min_target_m || dist > config.max_target_m) continue;
    out.push_back({static_cast<float>(ClockwiseAngle(d.x(), d.z(), yaw_rad)), dist});
  }
  return out;
}

std::array<float, PolarGrid::kNumHeadings> HeadingObstacleRanges(const NavMesh& navmesh,
                                                                 const Vec3f& floor,
                                                                 float yaw_rad) {
  std::array<float, PolarGrid::kNumHeadings> out{};
  const int steps = static_cast<int>(std::lround(kMaxObstacleRange / PolarGrid::kRangeStepM));
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    const Vec3f dir = DirectionOfRow(a, yaw_rad);
    Vec3f at = floor;
    int k = 0;
    for (; k < steps; ++k) {
      const Vec3f target = floor + dir * (PolarGrid::kRangeStepM * static_cast<float>(k + 1));
      const Vec3f reached = navmesh.TryStep(at, target, /*allow_sliding=*/false);
      if (std::hypot(reached.x() - target.x(), reached.z() - target.z()) > 0.01f) break;
      at = target;
    }
    out[static_cast<size_t>(a)] = PolarGrid::kRangeStepM * static_cast<float>(k);
  }
  return out;
}

PolarGrid TargetHeatmap(const std::vector<PolarTarget>& targets,
                        const std::array<float, PolarGrid::kNumHeadings>& obstacle_range,
                        const TargetHeatmapConfig& config) {
  PolarGrid g;
  const int na = PolarGrid::kNumHeadings, nr = PolarGrid::kNumRanges;
  for (const PolarTarget& t : targets) {
    const int a0 = HeadingRowOfClockwiseAngle(t.cw_rad);
    const int d0 = std::clamp(static_cast<int>(std::lround(t.distance_m / 0.25f)) - 1, 0, nr - 1);
    for (int a = 0; a < na; ++a) {
      int da = std::abs(a - a0);
      da = std::min(da, na - da);
      for (int d = 0; d < nr; ++d) {
        const float ea = static_cast<float>(da) / config.sigma_heading_bins;
        const float ed = static_cast<float>(d - d0) / config.sigma_range_bins;
        const float v = config.peak * std::exp(-0.5f * (ea * ea + ed * ed));
        g.at(a, d) = std::max(g.at(a, d), v);
      }
    }
  }
  for (int a = 0; a < na; ++a) {
    for (int d = 0; d < nr; ++d) {
      if (BeyondFreeRange(d, obstacle_range[static_cast<size_t>(a)])) {
        g.at(a, d) = 0.0f;
      }
    }
  }
  return g;
}

WaypointDataset BuildWaypointDataset(const std::vector<WaypointHouse>& houses,
                                     const WaypointSampleConfig& config, int render_threads,
                                     bool progress) {
  config.Validate();
  WaypointDataset data;
  data.resolution = config.resolution;
  PanoramaConfig pano;
  pano.depth_resolution = config.resolution;
  pano.camera_height_m = config.camera_height_m;
  pano.modalities = kModalityDepth;
  pano.render.num_threads = render_threads;
  size_t total = 0;
  for (const auto& h : houses) total += h.floor.size();
  ProgressBar bar("waypoint data", total, progress);
  for (size_t hi = 0; hi < houses.size(); ++hi) {
    const WaypointHouse& h = houses[hi];
    data.house_names.push_back(h.name);
    const RayScene scene(h.mesh);
    const int nv = static_cast<int>(h.floor.size());
    const int limit =
        config.max_viewpoints_per_house > 0 ? std::min(nv, config.max_viewpoints_per_house) : nv;
    for (int v = 0; v < nv; ++v) {
      bar.Advance();
      if (v >= limit) continue;
      Rng rng(DeriveSeed(DeriveSeed(config.seed, hi), static_cast<uint64_t>(v)));
      for (int k = 0; k < config.yaws_per_viewpoint; ++k) {
        WaypointSample s;
        s.house = static_cast<int>(hi);
        s.viewpoint = v;
        s.yaw_rad = static_cast<float>(rng.Uniform(-kPi, kPi));
        s.floor = h.floor[static_cast<size_t>(v)];
        if (config.jitter_m > 0 && k > 0) {
          const Vec3f j(static_cast<float>(rng.Uniform(-1, 1) * config.jitter_m), 0,
                        static_cast<float>(rng.Uniform(-1, 1) * config.jitter_m));
          const Vec3f moved = h.navmesh->TryStep(s.floor, s.floor + j, false);
          if (h.navmesh->IsNavigable(moved)) s.floor = moved;
        }
        const Panorama p = RenderPanorama(scene, s.floor, s.yaw_rad, pano);
        s.depth.reserve(p.depth.size() * p.depth[0].data.size());
        for (const ImageF& img : p.depth) {
          for (float x : img.data) {
            s.depth.push_back(static_cast<uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255)));
          }
        }
        s.targets = NeighbourTargets(h, v, s.floor, s.yaw_rad, config);
        s.obstacle_range = HeadingObstacleRanges(*h.navmesh, s.floor, s.yaw_rad);
        data.samples.push_back(std::move(s));
      }
    }
  }
  bar.Finish();
  return data;
}

std::vector<ImageF> SampleDepthViews(const WaypointDataset& data, const WaypointSample& s) {
  const int r = data.resolution;
  const size_t per = static_cast<size_t>(r) * r;
  std::vector<ImageF> views;
  for (size_t v = 0; v * per < s.depth.size(); ++v) {
    ImageF img(r, r);
    for (size_t i = 0; i < per; ++i) img.data[i] = s.depth[v * per + i] / 255.0f;
    views.push_back(std::move(img));
  }
  return views;
}

void SaveWaypointCache(const std::string& path, const WaypointDataset& data) {
  ByteWriter w;
  w.Raw(kCacheMagic, sizeof(kCacheMagic));
  w.Put(WaypointDataset::kCacheVersion);
  w.Str(data.source.dump());
  w.Put(static_cast<int32_t>(data.resolution));
  w.Put(static_cast<uint32_t>(data.house_names.size()));
  for (const auto& n : data.house_names) w.Str(n);
  w.Put(static_cast<uint64_t>(data.samples.size()));
  for (const WaypointSample& s : data.samples) {
    w.Put(static_cast<int32_t>(s.house));
    w.Put(static_cast<int32_t>(s.viewpoint));
    for (int i = 0; i < 3; ++i) w.Put(s.floor[i]);
    w.Put(s.yaw_rad);
    w.Put(static_cast<uint32_t>(s.targets.size()));
    for (const auto& t : s.targets) {
      w.Put(t.cw_rad);
      w.Put(t.distance_m);
    }
    w.Raw(s.obstacle_range.data(), sizeof(float) * s.obstacle_range.size());
    w.Put(static_cast<uint64_t>(s.depth.size()));
    w.Raw(s.depth.data(), s.depth.size());
  }
  WriteFileAtomic(path, w.bytes());
}

WaypointDataset LoadWaypointCache(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  ByteReader r(bytes, path, "cache");
  char magic[8];
  r.Raw(magic, sizeof(magic));
  if (std::memcmp(magic, kCacheMagic, sizeof(magic)) != 0) {
    ThrowInput(path, "magic", "not a safevln waypoint cache");
  }
  const auto version = r.Get<uint32_t>();
  if (version != WaypointDataset::kCacheVersion) {
    ThrowInput(path, "version",
               "expected " + std::to_string(WaypointDataset::kCacheVersion) + ", found " +
                   std::to_string(version));
  }
  WaypointDataset d;
  d.source = nlohmann::json::parse(r.Str(), nullptr, false);
  if (d.source.is_discarded()) ThrowInput(path, "source", "invalid JSON");
  d.resolution = r.Get<int32_t>();
  const auto nh = r.Get<uint32_t>();
  for (uint32_t i = 0; i < nh; ++i) d.house_names.push_back(r.Str());
  const auto ns = r.Get<uint64_t>();
  const size_t expect =
      static_cast<size_t>(WaypointDataset::kNumViews) * d.resolution * d.resolution;
  for (uint64_t i = 0; i < ns; ++i) {
    WaypointSample s;
    s.house = r.Get<int32_t>();
    s.viewpoint = r.Get<int32_t>();
    for (int k = 0; k < 3; ++k) s.floor[k] = r.Get<float>();
    s.yaw_rad = r.Get<float>();
    const auto nt = r.Get<uint32_t>();
    if (nt > 1000) ThrowInput(path, "targets", "implausible count");
    for (uint32_t t = 0; t < nt; ++t) {
      PolarTarget pt;
      pt.cw_rad = r.Get<float>();
      pt.distance_m = r.Get<float>();
      s.targets.push_back(pt);
    }
    r.Raw(s.obstacle_range.data(), sizeof(float) * s.obstacle_range.size());
    const auto nd = r.Get<uint64_t>();
    if (nd != expect) ThrowInput(path, "depth", "size does not match the resolution");
    s.depth.resize(nd);
    r.Raw(s.depth.data(), nd);
    if (s.house < 0 || s.house >= static_cast<int>(nh)) ThrowInput(path, "house", "out of range");
    d.samples.push_back(std::move(s));
  }
  if (!r.AtEnd()) ThrowInput(path, "cache", "trailing bytes");
  return d;
}

WaypointDataset LoadOrBuildWaypointCache(const std::string& path,
                                         const std::function<std::vector<WaypointHouse>()>& houses,
                                         const WaypointSampleConfig& config,
                                         const nlohmann::json& source, int render_threads,
                                         bool progress) {
  if (!path.empty() && FileExists(path)) {
    try {
      WaypointDataset d = LoadWaypointCache(path);
      if (d.source == source) return d;
    } catch (const InputError&) {
      // A stale or foreign cache is rebuilt below.
    }
  }
  WaypointDataset d = BuildWaypointDataset(houses(), config, render_threads, progress);
  d.source = source;
  if (!path.empty()) SaveWaypointCache(path, d);
  return d;
}

}  // namespace safevln
