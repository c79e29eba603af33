// Evaluation of waypoint predictors (learned or geometric) with and without the Safe-VLN
// occupancy mask on the viewpoints of a set of houses: W-C (candidates not navigable), the
// fraction of candidates in open space (before the first obstacle along their heading), the
// distance from each ground-truth neighbour to the nearest candidate, Chamfer and Hausdorff
// distances, candidates per viewpoint and p_o. Depth and LiDAR can be rendered from a
// reconstruction-noise copy of the mesh while navigability always uses the clean navmesh.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "safevln/agent/occupancy_sensor.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/safety/heatmap.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln {

// "none", "2d@H", "3d@H", "2d+3d" (= 2d@1.0+3d@1.0) or "2d@H+3d@H" (H in metres).
struct MaskSpec {
  std::string name = "none";
  bool use_2d = false, use_3d = false;
  float height_2d_m = 1.0f, height_3d_m = 1.0f;
  float clearance_m = 0.0f;  // option ",c=0.15": configuration-space mask (occupancy_mask.h)
  // Options ",bin=median" and ",unseen=blocked": the authors' released binning (MaskConfig).
  MaskConfig::RowRange row_range = MaskConfig::RowRange::kNearest;
  bool block_unseen_rows = false;
  bool none() const { return !use_2d && !use_3d; }
  // The options into a mask configuration (the sensors and heights stay with the caller).
  void ApplyTo(MaskConfig* mask) const {
    mask->clearance_m = clearance_m;
    mask->row_range = row_range;
    mask->block_unseen_rows = block_unseen_rows;
  }
  // The LiDARs, their heights (two rigs when they differ) and the options into a sensor
  // configuration; not for "none".
  void ApplyTo(OccupancySensorConfig* sensor) const;
};
// "none", "2d@1.0", "3d@1.5", "2d+3d", "2d@1.0+3d@1.5", each optionally followed by options
// ",c=<metres>", ",bin=nearest|median", ",unseen=free|blocked" (e.g. the released code's scan:
// "2d@0.24,bin=median,unseen=blocked").
MaskSpec ParseMaskSpec(const std::string& text);  // throws ConfigError(field "mask")

struct WaypointMetrics {
  int viewpoints = 0;
  double candidates = 0;                  // mean per viewpoint
  double waypoint_collision = 0;          // W-C: mean per viewpoint of the non-navigable fraction
  double open_space = 0;                  // mean per viewpoint of the open-space fraction
  double target_to_prediction_m = 0;      // mean over targets of the distance to the nearest pick
  double chamfer_m = 0, hausdorff_m = 0;  // mean over viewpoints with targets and picks
  double p_o = 0;                         // mean occupied proportion of the mask (0 without)
  nlohmann::json ToJson() const;
};

// One viewpoint's contribution. Positions are at floor height.
struct WaypointStepScore {
  int candidates = 0;
  double waypoint_collision = 0, open_space = 0;
  std::vector<double> target_distances;  // per target, to the nearest candidate
  bool has_set_distances = false;
  double chamfer_m = 0, hausdorff_m = 0;
};
WaypointStepScore ScoreWaypoints(const NavMesh& navmesh, const Vec3f& floor, float yaw_rad,
                                 const std::vector<WaypointCandidate>& candidates,
                                 const std::vector<PolarTarget>& targets,
                                 const std::array<float, PolarGrid::kNumHeadings>& obstacle_range);

class WaypointMetricsMeter {
 public:
  void Add(const WaypointStepScore& s, const PolarGrid* mask);
  WaypointMetrics Result() const;

 private:
  int n_ = 0, n_set_ = 0;
  double cand_ = 0, wc_ = 0, open_ = 0, chamfer_ = 0, hausdorff_ = 0, po_ = 0;
  double target_sum_ = 0;
  long targets_ = 0;
};

// Training-time validation on cached samples (no mask): batched logits -> softmax -> NMS.
// `houses` must be the houses the dataset was built from (same order as house_names).
WaypointMetrics ValidateOnDataset(const WaypointPredictor& predictor, const WaypointDataset& data,
                                  const std::vector<WaypointHouse>& houses,
                                  const NmsConfig& nms = {});

// Heatmap softmax of logits (in place semantics of the predictor's Predict).
Heatmap SoftmaxHeatmap(const PolarGrid& logits);

// The learned predictor as an agent HeatmapPredictor (the panorama's depth views go in).
class LearnedHeatmapPredictor : public HeatmapPredictor {
 public:
  explicit LearnedHeatmapPredictor(std::shared_ptr<const WaypointPredictor> model,
                                   bool with_embeddings = true);
  HeatmapPrediction Predict(const Panorama& panorama, const PanoramaConfig& rig) override;
  std::string Name() const override { return "learned"; }

 private:
  std::shared_ptr<const WaypointPredictor> model_;
  bool with_embeddings_;
};
// Loads `path`, or DefaultWaypointModelPath() when empty. Throws InputError naming the file.
// `logit_scale` > 0 replaces the model's own (WaypointModelConfig::logit_scale); 0 keeps it.
std::shared_ptr<const WaypointPredictor> LoadWaypointModel(const std::string& path = "",
                                                           float logit_scale = 0);

struct WaypointEvalConfig {
  std::vector<MaskSpec> masks = {MaskSpec{}};
  std::vector<float> deltas = {1e-4f};
  NmsConfig nms;
  int depth_resolution = 64;   // predictor rig (camera 1.25 m)
  int lidar_resolution = 128;  // LiDAR rigs
  int render_threads = 2;
  uint64_t seed = 1;                 // agent yaw per viewpoint
  std::string recon_noise = "none";  // none|low|medium|high: render from a noisy mesh
  int max_viewpoints_per_house = 0;  // 0 = all
  bool progress = true;
  void Validate() const;  // throws ConfigError
};

struct WaypointEvalRow {
  std::string predictor, mask, noise;
  float delta = 0;
  WaypointMetrics metrics;
};

struct NamedPredictor {
  std::string name;
  HeatmapPredictor* predictor;
};

// Every predictor x mask x delta, in that nesting order.
std::vector<WaypointEvalRow> EvaluateWaypoints(const std::vector<WaypointHouse>& houses,
                                               const std::vector<NamedPredictor>& predictors,
                                               const WaypointEvalConfig& config);

std::string WaypointEvalTable(const std::vector<WaypointEvalRow>& rows);
nlohmann::json WaypointEvalJson(const std::vector<WaypointEvalRow>& rows);
std::string WaypointEvalCsv(const std::vector<WaypointEvalRow>& rows);

}  // namespace safevln
