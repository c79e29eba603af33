// Where candidate waypoints come from. A HeatmapPredictor turns the panorama into a heatmap on
// the 120 x 12 polar grid (plus one embedding per view); ProposeWaypoints then applies the
// Safe-VLN occupancy-mask fusion (optional) and ETPNav's NMS, and places the candidates in the
// world. Two predictors exist:
//   - GeometricHeatmapPredictor (here): no learning. Free-space range per heading from a
//     LiDAR-like scan of the agent's own depth views; candidates sit `margin_m` short of the
//     free range in the most open directions. Works before the learned model exists.
//   - the learned CWP/ETPNav predictor (nn module): plug it in with FunctionHeatmapPredictor,
//     e.g. [p](const Panorama& pano, const PanoramaConfig&) {
//            return HeatmapPrediction{p->Predict(pano.depth), p->ViewEmbeddings(...)}; }
//     (the nn headers carry no torch types, so only the instantiating file links nn).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safevln/render/panorama.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/sensors/depth_lidar.h"

namespace safevln {

struct HeatmapPrediction {
  Heatmap heatmap;  // probability map (sums to 1; all zero = no candidate)
  // One embedding per panorama view (view i at agent_yaw - i * view_step); any size, may be
  // empty. Visited nodes average them, ghosts take the view facing them.
  std::vector<std::vector<float>> view_embeddings;
};

class HeatmapPredictor {
 public:
  virtual ~HeatmapPredictor() = default;
  // `panorama` was rendered with `rig` (Simulator::config().panorama) at the agent pose.
  virtual HeatmapPrediction Predict(const Panorama& panorama, const PanoramaConfig& rig) = 0;
  virtual std::string Name() const = 0;
};

using HeatmapPredictorFactory = std::function<std::unique_ptr<HeatmapPredictor>()>;

using HeatmapFn = std::function<HeatmapPrediction(const Panorama&, const PanoramaConfig&)>;

// Adapter for any callable (the learned predictor).
class FunctionHeatmapPredictor : public HeatmapPredictor {
 public:
  FunctionHeatmapPredictor(std::string name, HeatmapFn fn)
      : name_(std::move(name)), fn_(std::move(fn)) {}
  HeatmapPrediction Predict(const Panorama& p, const PanoramaConfig& rig) override {
    return fn_(p, rig);
  }
  std::string Name() const override { return name_; }

 private:
  std::string name_;
  HeatmapFn fn_;
};

struct GeometricWaypointConfig {
  // Candidates lie this far short of the free range (the agent needs room to stand).
  float margin_m = 0.5f;
  // Openness of heading row a = the smallest free range over rows a-window .. a+window, so a
  // direction counts as open only when a sector (+-window * 3 deg) around it is.
  int window_rows = 4;
  // Headings whose candidate distance would be below this get no mass.
  float min_distance_m = 0.5f;
  // Spread of the mass along the range axis (bins) around the candidate distance.
  float range_sigma_bins = 1.0f;
  // Scan: dense 3-D LiDAR over +-vertical_half_fov from the camera, so obstacles somewhat
  // below and above the camera height count; floor and ceiling stay beyond max range for the
  // standard 1.25 m camera in 2.4 m+ rooms.
  float vertical_half_fov_rad = 0.349066f;  // 20 deg
  float max_range_m = 3.25f;
  int embedding_grid = 4;  // view embedding: mean depth over a grid x grid tiling of the view
  void Validate() const;   // throws ConfigError
};

class GeometricHeatmapPredictor : public HeatmapPredictor {
 public:
  explicit GeometricHeatmapPredictor(const GeometricWaypointConfig& config = {});
  HeatmapPrediction Predict(const Panorama& panorama, const PanoramaConfig& rig) override;
  std::string Name() const override { return "geometric"; }

  // The heatmap for given free ranges per heading row (row a = a * 3 deg clockwise; +inf =
  // nothing within range). Exposed for tests.
  Heatmap HeatmapFromRanges(const std::vector<float>& free_range_per_row) const;

 private:
  GeometricWaypointConfig config_;
  std::unique_ptr<DepthLidar> lidar_;
  int lidar_resolution_ = -1;
};

// Per-view embedding of the geometric predictor: mean normalised depth over a grid x grid
// tiling (row-major), grid * grid floats.
std::vector<float> DepthGridEmbedding(const ImageF& depth, int grid);

// The agent's waypoint settings are the safety module's (min_score 0: every NMS pick, as ETPNav).
using WaypointConfig = SafeWaypointConfig;

struct WaypointProposal {
  Heatmap heatmap;  // the predictor's H
  Heatmap fused;    // H* (== H when no mask was given)
  std::vector<WaypointCandidate> candidates;
  std::vector<std::vector<float>> view_embeddings;
};

// Predict -> (fuse with `mask` when non-null) -> NMS -> world candidates.
WaypointProposal ProposeWaypoints(HeatmapPredictor& predictor, const Panorama& panorama,
                                  const PanoramaConfig& rig, const Vec3f& position, float yaw_rad,
                                  const PolarGrid* mask, const WaypointConfig& config = {});

// Index of the panorama view facing relative heading `rel_heading_rad` (CCW).
int ViewFacing(float rel_heading_rad, const PanoramaConfig& rig);

}  // namespace safevln
