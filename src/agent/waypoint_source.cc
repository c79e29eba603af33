#include "safevln/agent/waypoint_source.h"

#include <algorithm>
#include <cmath>

#include "safevln/agent/jps_navigator.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln {

void GeometricWaypointConfig::Validate() const {
  if (!(margin_m >= 0.0f)) throw ConfigError("geometric.margin_m", "must be >= 0");
  if (window_rows < 0 || window_rows >= PolarGrid::kNumHeadings / 2) {
    throw ConfigError("geometric.window_rows", "must be in [0, 60)");
  }
  if (!(min_distance_m >= 0.25f)) throw ConfigError("geometric.min_distance_m", "must be >= 0.25");
  if (!(range_sigma_bins > 0.0f)) throw ConfigError("geometric.range_sigma_bins", "must be > 0");
  if (!(vertical_half_fov_rad >= 0.0f && vertical_half_fov_rad < 1.5f)) {
    throw ConfigError("geometric.vertical_half_fov_rad", "must be in [0, 1.5)");
  }
  if (!(max_range_m > 0.25f)) throw ConfigError("geometric.max_range_m", "must be > 0.25");
  if (embedding_grid < 1) throw ConfigError("geometric.embedding_grid", "must be >= 1");
}

GeometricHeatmapPredictor::GeometricHeatmapPredictor(const GeometricWaypointConfig& config)
    : config_(config) {
  config_.Validate();
}

Heatmap GeometricHeatmapPredictor::HeatmapFromRanges(const std::vector<float>& free) const {
  SAFEVLN_CHECK(static_cast<int>(free.size()) == PolarGrid::kNumHeadings);
  constexpr int kRows = PolarGrid::kNumHeadings;
  const float max_d = PolarGrid::RangeOfColumn(PolarGrid::kNumRanges - 1);
  Heatmap h;
  for (int a = 0; a < kRows; ++a) {
    float open = config_.max_range_m;
    for (int k = -config_.window_rows; k <= config_.window_rows; ++k) {
      open = std::min(open, free[(a + k + kRows) % kRows]);
    }
    const float dist = std::min(open - config_.margin_m, max_d);
    if (dist < config_.min_distance_m) continue;
    const float centre = dist / PolarGrid::kRangeStepM - 1.0f;  // continuous column
    for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
      const float z = (static_cast<float>(d) - centre) / config_.range_sigma_bins;
      // Openness weights the row, so the NMS picks the most open directions first.
      h.at(a, d) = dist * std::exp(-0.5f * z * z);
    }
  }
  const float sum = h.Sum();
  if (sum > 0.0f) {
    for (float& v : h.data) v /= sum;
  }
  return h;
}

std::vector<float> DepthGridEmbedding(const ImageF& depth, int grid) {
  std::vector<float> out(static_cast<size_t>(grid) * grid, 0.0f);
  std::vector<int> count(out.size(), 0);
  for (int y = 0; y < depth.height; ++y) {
    for (int x = 0; x < depth.width; ++x) {
      const size_t cell = static_cast<size_t>(y * grid / depth.height) * grid +
                          static_cast<size_t>(x * grid / depth.width);
      out[cell] += depth.at(x, y);
      ++count[cell];
    }
  }
  for (size_t i = 0; i < out.size(); ++i) out[i] /= std::max(1, count[i]);
  return out;
}

HeatmapPrediction GeometricHeatmapPredictor::Predict(const Panorama& panorama,
                                                     const PanoramaConfig& rig) {
  SAFEVLN_CHECK(static_cast<int>(panorama.depth.size()) == rig.num_views);
  if (!lidar_ || lidar_resolution_ != rig.depth_resolution) {
    lidar_ = std::make_unique<DepthLidar>(GeometryOfPanorama(rig), rig.depth_resolution,
                                          rig.depth_resolution);
    lidar_resolution_ = rig.depth_resolution;
  }
  Lidar3DConfig scan_cfg;
  scan_cfg.max_range_m = config_.max_range_m;
  scan_cfg.vertical_fov_rad = 2.0f * config_.vertical_half_fov_rad;
  const HeadingRanges ranges =
      BinScanByHeading(lidar_->Scan3D(panorama.depth, scan_cfg), {}, false);
  std::vector<float> free(PolarGrid::kNumHeadings);
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    // A row no beam covered carries no evidence; treat it as blocked rather than open.
    free[a] = ranges.covered[a] ? std::min(ranges.range[a], config_.max_range_m) : 0.0f;
  }
  HeatmapPrediction out;
  out.heatmap = HeatmapFromRanges(free);
  for (const ImageF& view : panorama.depth) {
    out.view_embeddings.push_back(DepthGridEmbedding(view, config_.embedding_grid));
  }
  return out;
}

int ViewFacing(float rel_heading_rad, const PanoramaConfig& rig) {
  // View i looks i * step clockwise, i.e. at relative CCW heading -i * step.
  const double cw = WrapAngle2Pi(-static_cast<double>(rel_heading_rad));
  const long i = std::lround(cw / DegToRad(rig.view_step_deg));
  return static_cast<int>(i % rig.num_views);
}

WaypointProposal ProposeWaypoints(HeatmapPredictor& predictor, const Panorama& panorama,
                                  const PanoramaConfig& rig, const Vec3f& position, float yaw_rad,
                                  const PolarGrid* mask, const WaypointConfig& config) {
  HeatmapPrediction pred = predictor.Predict(panorama, rig);
  WaypointProposal p;
  SafeWaypointSet safe = ProposeSafeWaypoints(pred.heatmap, mask, config);
  p.heatmap = safe.heatmap;
  p.fused = safe.fused;
  for (const SafeWaypoint& w : safe.waypoints)
    p.candidates.push_back(PlaceInWorld(w, position, yaw_rad));
  p.view_embeddings = std::move(pred.view_embeddings);
  return p;
}

}  // namespace safevln
