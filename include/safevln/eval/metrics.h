// Episode metrics with the semantics of VLN-CE (references.md section 5) plus Safe-VLN's
// navigation-collision rate. DTW is exact (the reference uses fastdtw with radius 1).
#pragma once

#include <string>
#include <vector>

#include "safevln/core/math.h"
#include "safevln/navmesh/navmesh.h"

namespace safevln {

// The travelled distance collisions_per_m divides by at least: one forward step.
constexpr double kMinPathForCollisionsPerMetre = 0.25;

struct MetricsConfig {
  float success_distance_m = 3.0f;  // strict: success when distance < 3.0
  float dtw_threshold_m = 3.0f;
  // Stuck: in its last `stuck_window_actions` actions (all of them in a shorter episode) the
  // agent collided at least once and ended less than `stuck_progress_m` (straight line) from
  // where the window began.
  int stuck_window_actions = 20;
  float stuck_progress_m = 0.25f;
};

// What an agent did in one episode.
struct EpisodeTrace {
  std::vector<Vec3f> positions;  // start pose first, then one entry per action
  std::vector<bool> collided;    // one entry per action
  bool called_stop = false;
  // Geodesic start -> goal at reset (SPL's d0), measured before any dynamic obstacle appeared;
  // negative = measure it from positions.front() on the navmesh given to the metrics.
  double initial_geodesic_m = -1;
  std::vector<NavObstacle> obstacles;  // dynamic obstacles standing when the episode ended
};

struct EpisodeMetrics {
  double path_length = 0;       // TL: sum of 3-D Euclidean steps
  double distance_to_goal = 0;  // NE: geodesic from the final position
  double oracle_success = 0;    // OSR: any position (start included) within the radius
  double success = 0;           // SR: STOP called within the radius
  double spl = 0;
  double ndtw = 0;
  double sdtw = 0;
  double collisions = 0;      // number of colliding steps
  double collision_rate = 0;  // N-C: colliding steps / steps
  double steps = 0;
  // Collision-aware metrics (references.md section 13):
  double clean_success = 0;  // success without a single colliding step
  double stuck = 0;          // the episode ended stuck (MetricsConfig)
  // Colliding steps per metre travelled, over max(TL, 0.25 m) (one forward step) so that an
  // agent that collides without moving stays finite. The mean over episodes is the ratio of
  // the sums (collisions per metre of all episodes together), not the mean of the ratios.
  double collisions_per_m = 0;
};

// `reference` is the ground-truth path (the _gt file's locations, or the reference path);
// the geodesic at reset is measured from positions.front().
EpisodeMetrics ComputeEpisodeMetrics(const EpisodeTrace& trace, const NavMesh& navmesh,
                                     const Vec3f& goal, const std::vector<Vec3f>& reference,
                                     const MetricsConfig& config = MetricsConfig());

// Exact dynamic time warping distance with Euclidean point costs.
double DtwDistance(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b);
// Consecutive duplicates removed (the reference deduplicates positions before DTW).
std::vector<Vec3f> Deduplicate(const std::vector<Vec3f>& points);

// Points every `spacing_m` along a polyline (its vertices kept), e.g. a dense reference path.
std::vector<Vec3f> Densify(const std::vector<Vec3f>& polyline, float spacing_m);

// Mean of every field over episodes (collisions_per_m: the ratio of the sums).
EpisodeMetrics MeanMetrics(const std::vector<EpisodeMetrics>& episodes);

// Field names in ETPNav-style result files, in print order, and value access by name.
// True for the metrics and agent stats that are fractions in [0, 1] (SR, OSR, SPL, nDTW, sDTW,
// N-C, W-C, p_o): machine outputs keep them as fractions, tables print them in percent.
bool IsRateMetric(const std::string& name);
const std::vector<std::string>& MetricNames();
double MetricValue(const EpisodeMetrics& m, const std::string& name);
// The field itself (e.g. to read results back); throws ConfigError for an unknown name.
double& MetricRef(EpisodeMetrics& m, const std::string& name);

}  // namespace safevln
