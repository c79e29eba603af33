#include "safevln/scene/recon_noise.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <unordered_map>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "spatial_hash.h"

namespace safevln {
namespace {

using scene_internal::SpatialHash;

double TriangleArea(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3f& a = m.vertices[tri[0]];
  return 0.5 * (m.vertices[tri[1]] - a).cross(m.vertices[tri[2]] - a).norm();
}

Vec3f Centroid(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0f;
}

Aabb TriangleBounds(const Mesh& m, size_t t) {
  Aabb b;
  for (uint32_t i : m.triangles[t]) b.Extend(m.vertices[i]);
  return b;
}

std::vector<uint8_t> FloorTriangles(const Mesh& m, const std::vector<std::string>& floor_classes) {
  std::vector<uint8_t> is_class(m.class_names.size(), 0);
  for (size_t c = 0; c < m.class_names.size(); ++c) {
    is_class[c] = std::find(floor_classes.begin(), floor_classes.end(), m.class_names[c]) !=
                  floor_classes.end();
  }
  std::vector<uint8_t> floor(m.triangles.size(), 0);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const int32_t c = m.triangle_labels[t].class_id;
    floor[t] = c >= 0 && c < static_cast<int32_t>(is_class.size()) && is_class[c];
  }
  return floor;
}

// The kept triangles with only the vertices they use (in their original order).
Mesh Compact(const Mesh& m, const std::vector<uint8_t>& keep) {
  Mesh out;
  out.materials = m.materials;
  out.class_names = m.class_names;
  out.rooms = m.rooms;
  std::vector<uint32_t> remap(m.vertices.size(), UINT32_MAX);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (keep[t]) {
      for (uint32_t i : m.triangles[t]) remap[i] = 0;
    }
  }
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    if (remap[i] == UINT32_MAX) continue;
    remap[i] = static_cast<uint32_t>(out.vertices.size());
    out.vertices.push_back(m.vertices[i]);
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (!keep[t]) continue;
    const auto& tri = m.triangles[t];
    out.triangles.push_back({remap[tri[0]], remap[tri[1]], remap[tri[2]]});
    out.triangle_material.push_back(m.triangle_material[t]);
    out.triangle_labels.push_back(m.triangle_labels[t]);
  }
  return out;
}

uint32_t FindRoot(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Thin connected parts (legs, poles): dropped with thin_drop_probability each, in order of
// their first triangle so that the Rng stream does not depend on hashing.
void RemoveThinParts(const Mesh& m, const ReconNoiseConfig& c, const std::vector<uint8_t>& floor,
                     Rng& rng, std::vector<uint8_t>& keep, ReconNoiseStats& stats) {
  std::vector<uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& tri : m.triangles) {
    const uint32_t r0 = FindRoot(parent, tri[0]);
    for (int k = 1; k < 3; ++k) parent[FindRoot(parent, tri[k])] = r0;
  }
  struct Part {
    Aabb bounds;
    bool has_floor = false;
    std::vector<size_t> triangles;
  };
  std::vector<Part> parts;
  std::unordered_map<uint32_t, size_t> part_of_root;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const uint32_t root = FindRoot(parent, m.triangles[t][0]);
    auto [it, added] = part_of_root.emplace(root, parts.size());
    if (added) parts.emplace_back();
    Part& p = parts[it->second];
    for (uint32_t i : m.triangles[t]) p.bounds.Extend(m.vertices[i]);
    p.has_floor |= floor[t] != 0;
    p.triangles.push_back(t);
  }
  for (const Part& p : parts) {
    Vec3f e = p.bounds.Size();
    std::sort(e.data(), e.data() + 3);
    if (p.has_floor || !(e[1] < c.thin_max_width_m)) continue;
    if (!rng.Bernoulli(c.thin_drop_probability)) continue;
    ++stats.thin_parts_removed;
    stats.thin_triangles_removed += p.triangles.size();
    for (size_t t : p.triangles) keep[t] = 0;
  }
}

using PositionKey = std::array<int64_t, 3>;
struct PositionKeyHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int64_t v : k) h = (h ^ static_cast<uint64_t>(v)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};
// Positions on a 0.1 mm grid: what counts as "the same vertex" for welding and jitter.
PositionKey KeyOf(const Vec3f& v) {
  return {std::llround(v.x() * 1e4), std::llround(v.y() * 1e4), std::llround(v.z() * 1e4)};
}

// Strip tessellation of one triangle: rotated so that a faces its shortest edge bc, it is cut
// by K lines parallel to bc (K = longest of ab, ac / max_edge), row i is divided into
// ceil(|row| / max_edge) pieces, and neighbouring rows are zipped together along the shorter
// diagonal. Fat triangles get about area / max_edge^2 triangles, slivers (wall tops, rods) a
// count linear in their length; edges stay below about sqrt(2) max_edge. Winding is kept.
void TessellateTriangle(Mesh& out, const std::array<uint32_t, 3>& tri, float max_edge,
                        uint32_t material, const TriangleLabel& label) {
  int r = 0;
  float shortest = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const float len = (out.vertices[tri[(k + 1) % 3]] - out.vertices[tri[(k + 2) % 3]]).norm();
    if (len < shortest) shortest = len, r = k;
  }
  const uint32_t ia = tri[r], ib = tri[(r + 1) % 3], ic = tri[(r + 2) % 3];
  const Vec3f a = out.vertices[ia], b = out.vertices[ib], c = out.vertices[ic];
  const float longest = std::max((b - a).norm(), (c - a).norm());
  const int rows = std::max(1, static_cast<int>(std::ceil(longest / max_edge)));
  auto emit = [&](uint32_t i, uint32_t j, uint32_t k) {
    out.triangles.push_back({i, j, k});
    out.triangle_material.push_back(material);
    out.triangle_labels.push_back(label);
  };
  std::vector<uint32_t> upper = {ia}, lower;
  for (int i = 1; i <= rows; ++i) {
    const float t = static_cast<float>(i) / rows;
    const Vec3f left = a + (b - a) * t, right = a + (c - a) * t;
    const int pieces = std::max(1, static_cast<int>(std::ceil((right - left).norm() / max_edge)));
    lower.clear();
    for (int j = 0; j <= pieces; ++j) {
      if (i == rows && j == 0) {
        lower.push_back(ib);
      } else if (i == rows && j == pieces) {
        lower.push_back(ic);
      } else {
        lower.push_back(static_cast<uint32_t>(out.vertices.size()));
        out.vertices.push_back(left + (right - left) * (static_cast<float>(j) / pieces));
      }
    }
    // Zip: upper row (toward a) and lower row, both running from the ab side to the ac side.
    size_t p = 0, q = 0;
    const auto& v = out.vertices;
    while (p + 1 < upper.size() || q + 1 < lower.size()) {
      const bool advance_lower =
          p + 1 == upper.size() ||
          (q + 1 < lower.size() && (v[upper[p]] - v[lower[q + 1]]).squaredNorm() <=
                                       (v[upper[p + 1]] - v[lower[q]]).squaredNorm());
      if (advance_lower) {
        emit(upper[p], lower[q], lower[q + 1]);
        ++q;
      } else {
        emit(upper[p], lower[q], upper[p + 1]);
        ++p;
      }
    }
    upper.swap(lower);
  }
}

// Splits every triangle with an edge longer than max_edge (see TessellateTriangle). Split
// triangles get their own edge points, so neighbours split differently meet in T-junctions,
// which jitter opens into cracks of about jitter_sigma_m, far below the navmesh voxel (scans
// have such cracks too).
Mesh Tessellate(const Mesh& m, float max_edge) {
  Mesh out = m;
  out.triangles.clear();
  out.triangle_material.clear();
  out.triangle_labels.clear();
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    float longest = 0;
    for (int k = 0; k < 3; ++k) {
      longest = std::max(longest, (m.vertices[tri[k]] - m.vertices[tri[(k + 1) % 3]]).norm());
    }
    if (longest <= max_edge) {
      out.triangles.push_back(tri);
      out.triangle_material.push_back(m.triangle_material[t]);
      out.triangle_labels.push_back(m.triangle_labels[t]);
    } else {
      TessellateTriangle(out, tri, max_edge, m.triangle_material[t], m.triangle_labels[t]);
    }
  }
  return out;
}

Vec3f RandomPointIn(const Mesh& m, size_t t, Rng& rng) {
  const auto& tri = m.triangles[t];
  const float s = static_cast<float>(std::sqrt(rng.Uniform()));
  const float u = static_cast<float>(rng.Uniform());
  return m.vertices[tri[0]] * (1 - s) + m.vertices[tri[1]] * (s * (1 - u)) +
         m.vertices[tri[2]] * (s * u);
}

// Area-weighted triangle sampler over a subset.
class AreaSampler {
 public:
  AreaSampler(const Mesh& m, const std::vector<size_t>& triangles) : triangles_(triangles) {
    double sum = 0;
    for (size_t t : triangles) cumulative_.push_back(sum += TriangleArea(m, t));
  }
  double total() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  size_t Sample(Rng& rng) const {
    const double x = rng.Uniform() * total();
    const size_t k =
        std::upper_bound(cumulative_.begin(), cumulative_.end(), x) - cumulative_.begin();
    return triangles_[std::min(k, triangles_.size() - 1)];
  }

 private:
  std::vector<size_t> triangles_;
  std::vector<double> cumulative_;
};

struct HoleParams {
  bool floor;  // punch floor triangles (true) or all the others (false)
  float fraction, radius_min, radius_max;
};

// Removes spherical patches until `fraction` of the eligible area is gone. Returns
// {removed area, eligible area, patches}.
struct HoleResult {
  double removed = 0, eligible = 0;
  size_t patches = 0;
};
HoleResult PunchHoles(const Mesh& m, const std::vector<uint8_t>& floor, const HoleParams& h,
                      Rng& rng, std::vector<uint8_t>& keep) {
  HoleResult r;
  std::vector<size_t> eligible;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (keep[t] && (floor[t] != 0) == h.floor) eligible.push_back(t);
  }
  const AreaSampler sampler(m, eligible);
  r.eligible = sampler.total();
  if (eligible.empty() || h.fraction <= 0 || r.eligible <= 0) return r;
  SpatialHash centroids(h.radius_max);
  for (size_t t : eligible) centroids.InsertPoint(static_cast<uint32_t>(t), Centroid(m, t));
  const double target = h.fraction * r.eligible;
  // Coarse meshes can make patches miss every centroid; bound the attempts.
  const size_t max_attempts = 1000 + 20 * eligible.size();
  for (size_t attempt = 0; attempt < max_attempts && r.removed < target; ++attempt) {
    const Vec3f p = RandomPointIn(m, sampler.Sample(rng), rng);
    const float radius = static_cast<float>(rng.Uniform(h.radius_min, h.radius_max));
    centroids.QuerySphere(p, radius, [&](uint32_t t) {
      if (!keep[t] || (Centroid(m, t) - p).norm() > radius) return;
      keep[t] = 0;
      r.removed += TriangleArea(m, t);
    });
    ++r.patches;
  }
  return r;
}

// Displaces every distinct position (0.1 mm grid: coincident vertices of separate primitives
// count as one) by N(0, sigma^2) per axis, drawn in order of first appearance.
void Jitter(Mesh& m, float sigma, Rng& rng) {
  std::unordered_map<PositionKey, Vec3f, PositionKeyHash> offsets;
  for (Vec3f& v : m.vertices) {
    auto [it, added] = offsets.emplace(KeyOf(v), Vec3f::Zero());
    if (added) {
      for (int k = 0; k < 3; ++k) it->second[k] = static_cast<float>(sigma * rng.Normal());
    }
    v += it->second;
  }
}

// Geometry of one fragment: a small box or a single triangle around `centre` with size ~s.
Mesh MakeFragment(const Vec3f& centre, float s, Rng& rng) {
  Mesh f;
  if (rng.Bernoulli(0.5)) {
    Vec3f half;
    for (int k = 0; k < 3; ++k) half[k] = 0.5f * s * static_cast<float>(rng.Uniform(0.3, 1.0));
    Aabb box;
    box.Extend(centre - half);
    box.Extend(centre + half);
    f.AddBox(box, 0, TriangleLabel());
    return f;
  }
  for (;;) {  // a well-shaped triangle within the s-cube
    f.vertices.clear();
    for (int i = 0; i < 3; ++i) {
      Vec3f d;
      for (int k = 0; k < 3; ++k) d[k] = static_cast<float>(rng.Uniform(-0.5, 0.5)) * s;
      f.vertices.push_back(centre + d);
    }
    const Vec3f n = (f.vertices[1] - f.vertices[0]).cross(f.vertices[2] - f.vertices[0]);
    if (n.norm() > 0.05f * s * s) break;
  }
  f.triangles.push_back({0, 1, 2});
  f.triangle_material.push_back(0);
  f.triangle_labels.push_back(TriangleLabel());
  return f;
}

bool Overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

// Up-facing floor-class triangles: where fragments may hover above.
std::vector<size_t> UpFacingFloor(const Mesh& m, const std::vector<uint8_t>& floor) {
  std::vector<size_t> out;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (!floor[t]) continue;
    const auto& tri = m.triangles[t];
    const Vec3f n = (m.vertices[tri[1]] - m.vertices[tri[0]])
                        .cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
    if (n.y() > 0.7f * n.norm()) out.push_back(t);
  }
  return out;
}

// Adds fragments above random up-facing floor points where their (padded) bounds touch no
// triangle's bounds, including earlier fragments. Returns the number added.
size_t AddFragments(Mesh& m, const ReconNoiseConfig& c, const std::vector<uint8_t>& floor,
                    Rng& rng) {
  const AreaSampler sampler(m, UpFacingFloor(m, floor));
  if (sampler.total() <= 0) return 0;
  const double expected = sampler.total() / 100.0 * c.fragments_per_100m2;
  const size_t count = static_cast<size_t>(std::floor(expected + rng.Uniform()));
  if (count == 0) return 0;
  SpatialHash occupied(0.5f);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    occupied.InsertBox(static_cast<uint32_t>(t), TriangleBounds(m, t));
  }
  int32_t instance = 0;
  for (const TriangleLabel& l : m.triangle_labels) {
    instance = std::max(instance, l.instance_id + 1);
  }
  const uint32_t material = m.AddMaterial("fragment", Vec3f(0.5f, 0.5f, 0.5f));
  const int32_t fragment_class = m.ClassId("fragment");
  constexpr int kAttempts = 30;
  constexpr float kClearance = 0.02f;
  size_t added = 0;
  for (size_t i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const float s =
          static_cast<float>(rng.Uniform(c.fragment_size_min_m, c.fragment_size_max_m));
      const float lift =
          static_cast<float>(rng.Uniform(c.fragment_height_min_m, c.fragment_height_max_m));
      const Vec3f base = RandomPointIn(m, sampler.Sample(rng), rng);
      const Mesh f = MakeFragment(base + Vec3f(0, lift + s / 2, 0), s, rng);
      Aabb padded = f.Bounds();
      padded.min -= Vec3f::Constant(kClearance);
      padded.max += Vec3f::Constant(kClearance);
      bool touches = false;
      occupied.QueryBox(padded, [&](uint32_t t) {
        touches = touches || Overlap(TriangleBounds(m, t), padded);
      });
      if (touches) continue;
      const uint32_t v0 = static_cast<uint32_t>(m.vertices.size());
      m.vertices.insert(m.vertices.end(), f.vertices.begin(), f.vertices.end());
      for (const auto& tri : f.triangles) {
        occupied.InsertBox(static_cast<uint32_t>(m.triangles.size()), f.Bounds());
        m.triangles.push_back({tri[0] + v0, tri[1] + v0, tri[2] + v0});
        m.triangle_material.push_back(material);
        m.triangle_labels.push_back({instance, fragment_class, -1});
      }
      ++instance;
      ++added;
      break;
    }
  }
  return added;
}

void RequireRange(const char* field, float v, float lo, float hi) {
  if (!(v >= lo && v <= hi)) {
    throw ConfigError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}
void RequirePositive(const char* field, float v) {
  if (!(std::isfinite(v) && v > 0)) throw ConfigError(field, "must be a finite number > 0");
}
void RequireOrdered(const char* field, float lo, float hi) {
  if (!(lo <= hi)) throw ConfigError(field, "minimum must not exceed maximum");
}

}  // namespace

ReconNoiseLevel ParseReconNoiseLevel(const std::string& name) {
  for (ReconNoiseLevel l : {ReconNoiseLevel::kNone, ReconNoiseLevel::kLow,
                            ReconNoiseLevel::kMedium, ReconNoiseLevel::kHigh}) {
    if (name == ReconNoiseLevelName(l)) return l;
  }
  throw ConfigError("recon_noise.level", "expected none, low, medium or high, got '" + name + "'");
}

const char* ReconNoiseLevelName(ReconNoiseLevel level) {
  switch (level) {
    case ReconNoiseLevel::kNone: return "none";
    case ReconNoiseLevel::kLow: return "low";
    case ReconNoiseLevel::kMedium: return "medium";
    case ReconNoiseLevel::kHigh: return "high";
  }
  return "none";
}

ReconNoiseConfig ReconNoiseConfig::ForLevel(ReconNoiseLevel level) {
  ReconNoiseConfig c;
  // Sigma of 0.5-2 cm and a few per cent of missing surface bracket what Matterport meshes show;
  // thin legs are the parts scans lose first.
  switch (level) {
    case ReconNoiseLevel::kNone:
      break;
    case ReconNoiseLevel::kLow:
      c.max_edge_m = 0.3f, c.jitter_sigma_m = 0.005f, c.hole_fraction = 0.02f;
      c.thin_drop_probability = 0.25f, c.fragments_per_100m2 = 1.0f;
      break;
    case ReconNoiseLevel::kMedium:
      c.max_edge_m = 0.2f, c.jitter_sigma_m = 0.01f, c.hole_fraction = 0.05f;
      c.floor_hole_fraction = 0.002f, c.thin_drop_probability = 0.5f;
      c.fragments_per_100m2 = 3.0f;
      break;
    case ReconNoiseLevel::kHigh:
      c.max_edge_m = 0.2f, c.jitter_sigma_m = 0.02f, c.hole_fraction = 0.10f;
      c.floor_hole_fraction = 0.005f, c.thin_drop_probability = 0.9f;
      c.fragments_per_100m2 = 8.0f;
      break;
  }
  return c;
}

bool ReconNoiseConfig::IsIdentity() const {
  return max_edge_m == 0 && hole_fraction == 0 && floor_hole_fraction == 0 &&
         jitter_sigma_m == 0 && thin_drop_probability == 0 && fragments_per_100m2 == 0;
}

void ReconNoiseConfig::Validate() const {
  if (max_edge_m != 0) RequirePositive("recon_noise.max_edge_m", max_edge_m);
  RequireRange("recon_noise.hole_fraction", hole_fraction, 0.0f, 0.95f);
  RequirePositive("recon_noise.hole_radius_min_m", hole_radius_min_m);
  RequirePositive("recon_noise.hole_radius_max_m", hole_radius_max_m);
  RequireOrdered("recon_noise.hole_radius_min_m", hole_radius_min_m, hole_radius_max_m);
  RequireRange("recon_noise.floor_hole_fraction", floor_hole_fraction, 0.0f, 0.95f);
  RequirePositive("recon_noise.floor_hole_radius_max_m", floor_hole_radius_max_m);
  RequireRange("recon_noise.jitter_sigma_m", jitter_sigma_m, 0.0f, 1.0f);
  RequireRange("recon_noise.thin_drop_probability", thin_drop_probability, 0.0f, 1.0f);
  RequirePositive("recon_noise.thin_max_width_m", thin_max_width_m);
  RequireRange("recon_noise.fragments_per_100m2", fragments_per_100m2, 0.0f, 1000.0f);
  RequirePositive("recon_noise.fragment_size_min_m", fragment_size_min_m);
  RequirePositive("recon_noise.fragment_size_max_m", fragment_size_max_m);
  RequireOrdered("recon_noise.fragment_size_min_m", fragment_size_min_m, fragment_size_max_m);
  RequireRange("recon_noise.fragment_height_min_m", fragment_height_min_m, 0.0f, 100.0f);
  RequireRange("recon_noise.fragment_height_max_m", fragment_height_max_m, 0.0f, 100.0f);
  RequireOrdered("recon_noise.fragment_height_min_m", fragment_height_min_m,
                 fragment_height_max_m);
}

Mesh ApplyReconstructionNoise(const Mesh& mesh, const ReconNoiseConfig& config, Rng& rng,
                              ReconNoiseStats* stats) {
  config.Validate();
  mesh.CheckConsistent();
  ReconNoiseStats s;
  s.triangles_in = mesh.NumTriangles();
  if (config.IsIdentity()) {
    s.triangles_tessellated = s.triangles_out = s.triangles_in;
    if (stats) *stats = s;
    return mesh;
  }
  Rng thin_rng(rng.NextU64()), hole_rng(rng.NextU64()), jitter_rng(rng.NextU64());
  Rng fragment_rng(rng.NextU64());

  std::vector<uint8_t> keep(mesh.NumTriangles(), 1);
  if (config.thin_drop_probability > 0) {
    RemoveThinParts(mesh, config, FloorTriangles(mesh, config.floor_classes), thin_rng, keep, s);
  }
  Mesh m = Compact(mesh, keep);
  if (config.max_edge_m > 0) m = Tessellate(m, config.max_edge_m);
  s.triangles_tessellated = m.NumTriangles();

  const std::vector<uint8_t> floor = FloorTriangles(m, config.floor_classes);
  keep.assign(m.NumTriangles(), 1);
  const HoleResult walls = PunchHoles(
      m, floor, {false, config.hole_fraction, config.hole_radius_min_m, config.hole_radius_max_m},
      hole_rng, keep);
  const HoleResult floors = PunchHoles(m, floor,
                                       {true, config.floor_hole_fraction,
                                        0.5f * config.floor_hole_radius_max_m,
                                        config.floor_hole_radius_max_m},
                                       hole_rng, keep);
  s.hole_area_m2 = walls.removed, s.hole_eligible_area_m2 = walls.eligible;
  s.floor_hole_area_m2 = floors.removed, s.floor_area_m2 = floors.eligible;
  s.hole_patches = walls.patches + floors.patches;
  m = Compact(m, keep);

  if (config.jitter_sigma_m > 0) Jitter(m, config.jitter_sigma_m, jitter_rng);
  if (config.fragments_per_100m2 > 0) {
    s.fragments = AddFragments(m, config, FloorTriangles(m, config.floor_classes), fragment_rng);
  }
  s.triangles_out = m.NumTriangles();
  if (stats) *stats = s;
  return m;
}

}  // namespace safevln
