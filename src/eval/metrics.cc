#include "safevln/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "safevln/core/check.h"
#include "safevln/core/error.h"

namespace safevln {

std::vector<Vec3f> Deduplicate(const std::vector<Vec3f>& points) {
  std::vector<Vec3f> out;
  for (const Vec3f& p : points) {
    if (out.empty() || out.back() != p) out.push_back(p);
  }
  return out;
}

std::vector<Vec3f> Densify(const std::vector<Vec3f>& polyline, float spacing_m) {
  SAFEVLN_CHECK(spacing_m > 0);
  std::vector<Vec3f> out;
  for (size_t i = 0; i < polyline.size(); ++i) {
    if (i > 0) {
      const Vec3f a = polyline[i - 1], d = polyline[i] - a;
      const int n = static_cast<int>(std::ceil(d.norm() / spacing_m - 1e-4f));
      for (int k = 1; k < n; ++k) out.push_back(a + d * (static_cast<float>(k) / n));
    }
    out.push_back(polyline[i]);
  }
  return out;
}

double DtwDistance(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  const size_t m = b.size();
  std::vector<double> prev(m + 1, std::numeric_limits<double>::infinity()), cur(m + 1);
  prev[0] = 0;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = std::numeric_limits<double>::infinity();
    for (size_t j = 1; j <= m; ++j) {
      const double cost = (a[i - 1] - b[j - 1]).cast<double>().norm();
      cur[j] = cost + std::min({prev[j], cur[j - 1], prev[j - 1]});
    }
    std::swap(prev, cur);
  }
  return prev[m];
}

namespace {

bool EndedStuck(const EpisodeTrace& trace, const MetricsConfig& config) {
  const size_t actions = trace.collided.size();
  if (actions == 0 || trace.positions.size() != actions + 1) return false;
  const size_t window = std::min(actions, static_cast<size_t>(config.stuck_window_actions));
  const bool collided = std::any_of(trace.collided.end() - static_cast<long>(window),
                                    trace.collided.end(), [](bool c) { return c; });
  const Vec3f& from = trace.positions[actions - window];
  return collided && (trace.positions.back() - from).norm() < config.stuck_progress_m;
}

}  // namespace

EpisodeMetrics ComputeEpisodeMetrics(const EpisodeTrace& trace, const NavMesh& navmesh,
                                     const Vec3f& goal, const std::vector<Vec3f>& reference,
                                     const MetricsConfig& config) {
  SAFEVLN_CHECK(!trace.positions.empty());
  EpisodeMetrics m;
  const double d0 = trace.initial_geodesic_m >= 0
                        ? trace.initial_geodesic_m
                        : navmesh.GeodesicDistance(trace.positions.front(), goal);
  double last = navmesh.GeodesicDistance(trace.positions.front(), goal);
  for (size_t i = 0; i < trace.positions.size(); ++i) {
    // The reference recomputes the distance only when the agent moved.
    if (i > 0 && trace.positions[i] != trace.positions[i - 1]) {
      last = navmesh.GeodesicDistance(trace.positions[i], goal);
      m.path_length += (trace.positions[i] - trace.positions[i - 1]).cast<double>().norm();
    }
    if (last < config.success_distance_m) m.oracle_success = 1;
  }
  // Habitat reports +inf when the final position has no navmesh path to the goal, which makes
  // every mean infinite; NE falls back to the straight-line distance (success still fails).
  m.distance_to_goal =
      std::isfinite(last) ? last : (trace.positions.back() - goal).cast<double>().norm();
  m.success = trace.called_stop && last < config.success_distance_m ? 1 : 0;
  m.spl = m.success > 0 && std::isfinite(d0) ? d0 / std::max(d0, m.path_length) : 0.0;
  if (!reference.empty()) {
    const double dtw = DtwDistance(Deduplicate(trace.positions), Deduplicate(reference));
    m.ndtw = std::exp(-dtw / (config.dtw_threshold_m * Deduplicate(reference).size()));
  }
  m.sdtw = m.success * m.ndtw;
  m.steps = static_cast<double>(trace.collided.size());
  m.collisions =
      static_cast<double>(std::count(trace.collided.begin(), trace.collided.end(), true));
  m.collision_rate = m.steps > 0 ? m.collisions / m.steps : 0;
  m.clean_success = m.success > 0 && m.collisions == 0 ? 1 : 0;
  m.stuck = EndedStuck(trace, config) ? 1 : 0;
  m.collisions_per_m = m.collisions / std::max(m.path_length, kMinPathForCollisionsPerMetre);
  return m;
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> kNames = {"path_length",
                                                  "distance_to_goal",
                                                  "oracle_success",
                                                  "success",
                                                  "spl",
                                                  "ndtw",
                                                  "sdtw",
                                                  "collisions",
                                                  "collision_rate",
                                                  "steps_taken",
                                                  "clean_success",
                                                  "stuck",
                                                  "collisions_per_m"};
  return kNames;
}

bool IsRateMetric(const std::string& name) {
  static const char* const kRates[] = {"oracle_success",
                                       "success",
                                       "spl",
                                       "ndtw",
                                       "sdtw",
                                       "collision_rate",
                                       "clean_success",
                                       "stuck",
                                       "waypoint_collision",
                                       "occupied_proportion"};
  for (const char* r : kRates) {
    if (name == r) return true;
  }
  return false;
}

double& MetricRef(EpisodeMetrics& m, const std::string& name) {
  if (name == "path_length") return m.path_length;
  if (name == "distance_to_goal") return m.distance_to_goal;
  if (name == "oracle_success") return m.oracle_success;
  if (name == "success") return m.success;
  if (name == "spl") return m.spl;
  if (name == "ndtw") return m.ndtw;
  if (name == "sdtw") return m.sdtw;
  if (name == "collisions") return m.collisions;
  if (name == "collision_rate") return m.collision_rate;
  if (name == "steps_taken") return m.steps;
  if (name == "clean_success") return m.clean_success;
  if (name == "stuck") return m.stuck;
  if (name == "collisions_per_m") return m.collisions_per_m;
  throw ConfigError("metrics." + name, "unknown metric");
}

double MetricValue(const EpisodeMetrics& m, const std::string& name) {
  EpisodeMetrics copy = m;  // one name table for reading and writing
  return MetricRef(copy, name);
}

EpisodeMetrics MeanMetrics(const std::vector<EpisodeMetrics>& episodes) {
  EpisodeMetrics mean;
  if (episodes.empty()) return mean;
  const double n = static_cast<double>(episodes.size());
  for (const EpisodeMetrics& e : episodes) {
    mean.path_length += e.path_length / n;
    mean.distance_to_goal += e.distance_to_goal / n;
    mean.oracle_success += e.oracle_success / n;
    mean.success += e.success / n;
    mean.spl += e.spl / n;
    mean.ndtw += e.ndtw / n;
    mean.sdtw += e.sdtw / n;
    mean.collisions += e.collisions / n;
    mean.collision_rate += e.collision_rate / n;
    mean.steps += e.steps / n;
    mean.clean_success += e.clean_success / n;
    mean.stuck += e.stuck / n;
  }
  double collisions = 0, metres = 0;
  for (const EpisodeMetrics& e : episodes) {
    collisions += e.collisions;
    metres += std::max(e.path_length, kMinPathForCollisionsPerMetre);
  }
  mean.collisions_per_m = collisions / metres;
  return mean;
}

}  // namespace safevln
