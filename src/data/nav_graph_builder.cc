#include "safevln/data/nav_graph_builder.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <tuple>

#include "safevln/core/error.h"

namespace safevln {
namespace {

float HorizontalDistance(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

std::string RandomImageId(Rng& rng) {
  static const char kHex[] = "0123456789abcdef";
  std::string id;
  for (int k = 0; k < 2; ++k) {
    uint64_t v = rng.NextU64();
    for (int i = 0; i < 16; ++i, v >>= 4) id += kHex[v & 15];
  }
  return id;
}

class ViewpointSampler {
 public:
  ViewpointSampler(const NavMesh& nav, const SceneSemantics& sem, const NavGraphBuildConfig& cfg)
      : nav_(nav), sem_(sem), cfg_(cfg) {}

  // A doorway viewpoint at the middle of every navigable run along each wall two rooms share.
  void AddDoorways() {
    for (size_t i = 0; i < sem_.rooms.size(); ++i) {
      for (size_t j = 0; j < sem_.rooms.size(); ++j) {
        if (i != j) AddDoorwaysBetween(sem_.rooms[i].bounds, sem_.rooms[j].bounds);
      }
    }
  }

  // Makes sure every room reachable on island 0 has a viewpoint inside it.
  void AddRoomViewpoints(Rng& rng) {
    for (size_t r = 0; r < sem_.rooms.size(); ++r) {
      const int room = static_cast<int>(r);
      const bool covered = std::any_of(points_.begin(), points_.end(), [&](const Vec3f& p) {
        return sem_.RoomAt(p, 0.05f) == room;
      });
      if (covered) continue;
      const Aabb& b = sem_.rooms[r].bounds;
      std::optional<Vec3f> best;
      float best_score = -INFINITY;
      for (int attempt = 0; attempt < 60; ++attempt) {
        const Vec3f guess = attempt == 0
                                ? Vec3f((b.min + b.max) / 2)
                                : Vec3f(static_cast<float>(rng.Uniform(b.min.x(), b.max.x())), 0.0f,
                                        static_cast<float>(rng.Uniform(b.min.z(), b.max.z())));
        const std::optional<Vec3f> p = nav_.Snap(Vec3f(guess.x(), b.min.y(), guess.z()));
        if (!p || !Usable(*p) || sem_.RoomAt(*p, 0.05f) != room) continue;
        const float score =
            std::min(Clearance(*p), 0.5f) + std::min(NearestDistance(*p), cfg_.min_spacing_m);
        if (score > best_score) best = p, best_score = score;
      }
      if (best && NearestDistance(*best) > 0.5f) Add(*best, false);
    }
  }

  // Dart throwing: random island points kept when no viewpoint is within min_spacing.
  void PoissonFill(Rng& rng) {
    const int n = static_cast<int>(std::ceil(nav_.IslandArea(0) * cfg_.candidates_per_m2));
    for (int k = 0; k < n; ++k) {
      const Vec3f p = nav_.RandomNavigablePoint(rng, 0);
      const float nearest = NearestDistance(p);
      if (nearest < cfg_.connector_spacing_m || Clearance(p) < cfg_.min_clearance_m) continue;
      if (nearest < cfg_.min_spacing_m) {
        spare_.push_back(p);
      } else {
        Add(p, false);
      }
    }
  }

  const std::vector<Vec3f>& points() const { return points_; }
  const std::vector<bool>& doorway() const { return doorway_; }
  // Candidates rejected for spacing only: connector viewpoints to pick from.
  const std::vector<Vec3f>& spare() const { return spare_; }

 private:
  void AddDoorwaysBetween(const Aabb& a, const Aabb& b) {
    constexpr float kTol = 1e-3f, kStep = 0.05f;
    // Shared wall at x = a.max.x (a west of b) or z = a.max.z (a north of b).
    for (int axis : {0, 2}) {
      const int other = 2 - axis;
      if (std::abs(a.max[axis] - b.min[axis]) > kTol) continue;
      const float lo = std::max(a.min[other], b.min[other]);
      const float hi = std::min(a.max[other], b.max[other]);
      float run_start = NAN;
      for (float s = lo; s <= hi + kStep / 2; s += kStep) {
        Vec3f p(0, a.min.y(), 0);
        p[axis] = a.max[axis];
        p[other] = s;
        const bool open = s <= hi && nav_.IsNavigable(p) && nav_.IslandOf(p) == 0;
        if (open && std::isnan(run_start)) run_start = s;
        if (!open && !std::isnan(run_start)) {
          if (s - run_start >= 0.2f) {
            p[other] = (run_start + s - kStep) / 2;
            if (const std::optional<Vec3f> q = nav_.Snap(p); q && NearestDistance(*q) > 0.5f) {
              Add(*q, true);
            }
          }
          run_start = NAN;
        }
      }
    }
  }

  bool Usable(const Vec3f& p) const { return nav_.IslandOf(p) == 0 && nav_.IsNavigable(p); }
  float Clearance(const Vec3f& p) const {
    return nav_.DistanceToClosestObstacle(p, cfg_.min_clearance_m + 0.5f);
  }
  float NearestDistance(const Vec3f& p) const {
    float d = INFINITY;
    for (const Vec3f& q : points_) d = std::min(d, HorizontalDistance(p, q));
    return d;
  }
  void Add(const Vec3f& p, bool door) {
    points_.push_back(p);
    doorway_.push_back(door);
  }

  const NavMesh& nav_;
  const SceneSemantics& sem_;
  const NavGraphBuildConfig& cfg_;
  std::vector<Vec3f> points_;
  std::vector<bool> doorway_;
  std::vector<Vec3f> spare_;
};

// Viewpoints with their edges while the graph grows.
class GraphGrower {
 public:
  GraphGrower(const NavMesh& nav, const RayScene& scene, const NavGraphBuildConfig& cfg)
      : nav_(nav), scene_(scene), cfg_(cfg) {}

  void Add(const Vec3f& floor, bool door) {
    const int i = static_cast<int>(floor_.size());
    floor_.push_back(floor);
    doorway_.push_back(door);
    visible_.emplace_back();
    edges_.emplace_back();
    for (int j = 0; j < i; ++j) {
      const Link l = Test(floor, j);
      if (l.visible)
        visible_[static_cast<size_t>(i)].push_back(j),
            visible_[static_cast<size_t>(j)].push_back(i);
      if (l.edge)
        edges_[static_cast<size_t>(i)].push_back(j), edges_[static_cast<size_t>(j)].push_back(i);
    }
  }

  // Adds spare candidates that join two or more components (nearest to the graph first),
  // until no candidate merges anything.
  void Connect(const std::vector<Vec3f>& spare) {
    std::vector<bool> used(spare.size(), false);
    for (bool merged = true; merged;) {
      merged = false;
      const std::vector<int> comp = ComponentsOf(edges_);
      for (size_t c = 0; c < spare.size(); ++c) {
        if (used[c] || Nearest(spare[c]) < cfg_.connector_spacing_m) continue;
        std::vector<int> joined;
        for (int j = 0; j < static_cast<int>(floor_.size()); ++j) {
          const int cj = comp[static_cast<size_t>(j)];
          if (std::find(joined.begin(), joined.end(), cj) != joined.end()) continue;
          if (HorizontalDistance(spare[c], floor_[static_cast<size_t>(j)]) > cfg_.max_edge_m)
            continue;
          if (Test(spare[c], j).edge) joined.push_back(cj);
        }
        if (joined.size() < 2) continue;
        used[c] = true;
        Add(spare[c], false);
        merged = true;
        break;  // components changed
      }
    }
  }

  // Joins components along the navmesh shortest path between their closest viewpoints: the
  // path's corners (which touch obstacles) pushed away from the obstacle become viewpoints,
  // long legs are split, and the chain is kept only when every leg is an edge.
  void Bridge() {
    for (int round = 0; round < 64; ++round) {
      const std::vector<int> comp = ComponentsOf(edges_);
      bool bridged = false;
      const int num = *std::max_element(comp.begin(), comp.end()) + 1;
      for (int c = 0; c < num && !bridged; ++c) {
        bridged = BridgeComponent(comp, c);
      }
      if (!bridged) return;
    }
  }

  static std::vector<int> ComponentsOf(const std::vector<std::vector<int>>& edges) {
    std::vector<int> comp(edges.size(), -1);
    int next = 0;
    for (size_t s = 0; s < edges.size(); ++s) {
      if (comp[s] >= 0) continue;
      std::vector<int> stack = {static_cast<int>(s)};
      comp[s] = next;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (int w : edges[static_cast<size_t>(v)]) {
          if (comp[static_cast<size_t>(w)] < 0)
            comp[static_cast<size_t>(w)] = next, stack.push_back(w);
        }
      }
      ++next;
    }
    return comp;
  }

  const std::vector<Vec3f>& floor() const { return floor_; }
  const std::vector<bool>& doorway() const { return doorway_; }
  const std::vector<std::vector<int>>& visible() const { return visible_; }
  const std::vector<std::vector<int>>& edges() const { return edges_; }

 private:
  struct Link {
    bool visible = false;
    bool edge = false;
  };
  Link Test(const Vec3f& floor, int j) const {
    const Vec3f& other = floor_[static_cast<size_t>(j)];
    const float h = HorizontalDistance(floor, other);
    const Vec3f up(0, cfg_.camera_height_m, 0);
    Link l;
    if (h > cfg_.max_visible_m || !CamerasSeeEachOther(scene_, floor + up, other + up)) return l;
    l.visible = true;
    l.edge = h <= cfg_.max_edge_m && StraightlyConnected(nav_, floor, other, cfg_);
    return l;
  }
  bool BridgeComponent(const std::vector<int>& comp, int c) {
    // Closest pairs (by geodesic) from component c to any other, best first.
    std::vector<std::tuple<float, int, int>> pairs;
    for (size_t a = 0; a < floor_.size(); ++a) {
      if (comp[a] != c) continue;
      for (size_t b = 0; b < floor_.size(); ++b) {
        if (comp[b] == c || HorizontalDistance(floor_[a], floor_[b]) > cfg_.max_bridge_m) continue;
        const float g = nav_.GeodesicDistance(floor_[a], floor_[b]);
        if (g <= cfg_.max_bridge_m) pairs.emplace_back(g, static_cast<int>(a), static_cast<int>(b));
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (size_t k = 0; k < pairs.size() && k < 6; ++k) {
      const auto [g, a, b] = pairs[k];
      const std::vector<Vec3f> chain =
          BridgeChain(floor_[static_cast<size_t>(a)], floor_[static_cast<size_t>(b)]);
      if (chain.empty()) continue;
      for (const Vec3f& p : chain) Add(p, false);
      return true;
    }
    return false;
  }

  // Intermediate viewpoints of a walkable straight-leg chain from a to b, or empty.
  std::vector<Vec3f> BridgeChain(const Vec3f& a, const Vec3f& b) const {
    const std::vector<Vec3f> path = nav_.StraightPath(a, b);
    if (path.size() < 2) return {};
    for (float push : {0.25f, 0.15f, 0.35f, 0.08f}) {
      std::vector<Vec3f> pts = {a};
      bool ok = true;
      for (size_t k = 1; ok && k + 1 < path.size(); ++k) {
        Vec3f d1 = path[k] - path[k - 1], d2 = path[k + 1] - path[k];
        d1.y() = d2.y() = 0;
        Vec3f out = d1.normalized() - d2.normalized();  // away from the obstacle inside the turn
        if (out.squaredNorm() < 1e-8f) continue;
        const std::optional<Vec3f> q = nav_.Snap(path[k] + push * out.normalized());
        ok = q && nav_.IsNavigable(*q) && nav_.IslandOf(*q) == 0;
        if (ok) pts.push_back(*q);
      }
      if (!ok) continue;
      pts.push_back(b);
      std::vector<Vec3f> legs = {a};
      for (size_t k = 1; k < pts.size(); ++k) {  // split legs longer than an edge
        const int n = static_cast<int>(
            std::ceil(HorizontalDistance(pts[k - 1], pts[k]) / (0.95f * cfg_.max_edge_m)));
        for (int i = 1; i <= n; ++i) {
          const std::optional<Vec3f> q =
              nav_.Snap(pts[k - 1] + (static_cast<float>(i) / n) * (pts[k] - pts[k - 1]));
          if (!q) return {};
          legs.push_back(k + 1 == pts.size() && i == n ? b : *q);
        }
      }
      for (size_t k = 1; ok && k < legs.size(); ++k) {
        const Vec3f up(0, cfg_.camera_height_m, 0);
        ok = HorizontalDistance(legs[k - 1], legs[k]) <= cfg_.max_edge_m &&
             StraightlyConnected(nav_, legs[k - 1], legs[k], cfg_) &&
             CamerasSeeEachOther(scene_, legs[k - 1] + up, legs[k] + up);
      }
      if (ok) return std::vector<Vec3f>(legs.begin() + 1, legs.end() - 1);
    }
    return {};
  }

  float Nearest(const Vec3f& p) const {
    float d = INFINITY;
    for (const Vec3f& q : floor_) d = std::min(d, HorizontalDistance(p, q));
    return d;
  }

  const NavMesh& nav_;
  const RayScene& scene_;
  const NavGraphBuildConfig& cfg_;
  std::vector<Vec3f> floor_;
  std::vector<bool> doorway_;
  std::vector<std::vector<int>> visible_, edges_;
};

// Components over unobstructed edges, renumbered by decreasing size (ties: lowest index).
std::vector<int> Components(const NavGraph& g) {
  std::vector<int> comp(static_cast<size_t>(g.size()), -1);
  std::vector<std::pair<int, int>> sizes;  // (-size, first index)
  int next = 0;
  for (int s = 0; s < g.size(); ++s) {
    if (comp[static_cast<size_t>(s)] >= 0) continue;
    int count = 0;
    std::vector<int> stack = {s};
    comp[static_cast<size_t>(s)] = next;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++count;
      for (int w : g.viewpoints[static_cast<size_t>(v)].unobstructed) {
        if (comp[static_cast<size_t>(w)] < 0) {
          comp[static_cast<size_t>(w)] = next;
          stack.push_back(w);
        }
      }
    }
    sizes.push_back({-count, next++});
  }
  std::sort(sizes.begin(), sizes.end());
  std::vector<int> rank(sizes.size());
  for (size_t r = 0; r < sizes.size(); ++r)
    rank[static_cast<size_t>(sizes[r].second)] = static_cast<int>(r);
  for (int& c : comp) c = rank[static_cast<size_t>(c)];
  return comp;
}

}  // namespace

void NavGraphBuildConfig::Validate() const {
  if (!(min_spacing_m > 0)) throw ConfigError("nav_graph.min_spacing_m", "must be > 0");
  if (!(connector_spacing_m > 0 && connector_spacing_m <= min_spacing_m)) {
    throw ConfigError("nav_graph.connector_spacing_m", "must be in (0, min_spacing_m]");
  }
  if (!(max_edge_m > min_spacing_m)) {
    throw ConfigError("nav_graph.max_edge_m", "must exceed min_spacing_m");
  }
  if (!(max_visible_m >= max_edge_m)) {
    throw ConfigError("nav_graph.max_visible_m", "must be >= max_edge_m");
  }
  if (!(camera_height_m > 0.2f)) throw ConfigError("nav_graph.camera_height_m", "must be > 0.2");
  if (!(candidates_per_m2 > 0)) throw ConfigError("nav_graph.candidates_per_m2", "must be > 0");
  if (!(step_m > 0)) throw ConfigError("nav_graph.step_m", "must be > 0");
  if (!(reach_tolerance_m > 0)) throw ConfigError("nav_graph.reach_tolerance_m", "must be > 0");
  if (!(max_detour_ratio >= 1)) throw ConfigError("nav_graph.max_detour_ratio", "must be >= 1");
}

bool SteppedStraightMove(const NavMesh& nav, const Vec3f& a, const Vec3f& b, float step_m,
                         float tolerance_m) {
  const float len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  Vec3f at = a;
  for (int k = 1; k <= n; ++k) {
    const Vec3f target = a + (static_cast<float>(k) / static_cast<float>(n)) * (b - a);
    at = nav.TryStep(at, target, /*allow_sliding=*/false);
    if ((at - target).norm() > tolerance_m) return false;
  }
  return true;
}

bool StraightlyConnected(const NavMesh& nav, const Vec3f& a, const Vec3f& b,
                         const NavGraphBuildConfig& cfg) {
  if ((nav.TryStep(a, b, false) - b).norm() > cfg.reach_tolerance_m) return false;
  if ((nav.TryStep(b, a, false) - a).norm() > cfg.reach_tolerance_m) return false;
  if (!SteppedStraightMove(nav, a, b, cfg.step_m, cfg.reach_tolerance_m)) return false;
  if (!SteppedStraightMove(nav, b, a, cfg.step_m, cfg.reach_tolerance_m)) return false;
  const float geo = nav.GeodesicDistance(a, b);
  return std::isfinite(geo) && geo <= cfg.max_detour_ratio * (a - b).norm() + 0.05f;
}

bool CamerasSeeEachOther(const RayScene& scene, const Vec3f& a, const Vec3f& b) {
  const Vec3f d = b - a;
  const float len = d.norm();
  if (len <= 0) return true;
  CastOptions opt;
  opt.culling = FaceCulling::kNone;
  return !scene.Occluded(a, d / len, len, opt);
}

GeneratedNavGraph BuildNavGraph(const NavMesh& nav, const RayScene& scene,
                                const SceneSemantics& sem, const NavGraphBuildConfig& cfg,
                                Rng& rng) {
  cfg.Validate();
  ViewpointSampler sampler(nav, sem, cfg);
  sampler.AddDoorways();
  sampler.AddRoomViewpoints(rng);
  sampler.PoissonFill(rng);
  GraphGrower grower(nav, scene, cfg);
  for (size_t i = 0; i < sampler.points().size(); ++i) {
    grower.Add(sampler.points()[i], sampler.doorway()[i]);
  }
  grower.Connect(sampler.spare());
  grower.Bridge();

  GeneratedNavGraph out;
  out.floor = grower.floor();
  out.doorway = grower.doorway();
  const int n = static_cast<int>(out.floor.size());
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    Viewpoint v;
    v.image_id = RandomImageId(rng);
    v.position = out.floor[k] + Vec3f(0, cfg.camera_height_m, 0);
    v.height = cfg.camera_height_m;
    v.visible = grower.visible()[k];
    v.unobstructed = grower.edges()[k];
    std::sort(v.visible.begin(), v.visible.end());
    std::sort(v.unobstructed.begin(), v.unobstructed.end());
    out.graph.viewpoints.push_back(std::move(v));
    out.room.push_back(out.doorway[k] ? -1 : sem.RoomAt(out.floor[k]).value_or(-1));
  }
  out.component = Components(out.graph);
  for (int i = 0; i < n; ++i) {
    out.graph.viewpoints[static_cast<size_t>(i)].included =
        out.component[static_cast<size_t>(i)] == 0;
  }
  return out;
}

std::vector<int> ShortestPathTree(const NavGraph& g, int source, std::vector<double>* dist_out) {
  const size_t n = static_cast<size_t>(g.size());
  std::vector<double> dist(n, INFINITY);
  std::vector<int> pred(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[static_cast<size_t>(source)] = 0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[static_cast<size_t>(v)]) continue;
    const Vec3f& pv = g.viewpoints[static_cast<size_t>(v)].position;
    for (int w : g.viewpoints[static_cast<size_t>(v)].unobstructed) {
      const double nd = d + (g.viewpoints[static_cast<size_t>(w)].position - pv).norm();
      if (nd < dist[static_cast<size_t>(w)]) {
        dist[static_cast<size_t>(w)] = nd;
        pred[static_cast<size_t>(w)] = v;
        open.push({nd, w});
      }
    }
  }
  if (dist_out) *dist_out = std::move(dist);
  return pred;
}

std::vector<int> TracePath(const std::vector<int>& pred, int source, int target) {
  std::vector<int> path = {target};
  while (path.back() != source) {
    const int p = pred[static_cast<size_t>(path.back())];
    if (p < 0) return {};
    path.push_back(p);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace safevln
