// Waypoint predictor evaluation: metrics, the mask/delta grid, tables.
#include "safevln/eval/waypoint_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "safevln/agent/occupancy_sensor.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/eval/waypoint_collision.h"
#include "safevln/render/panorama.h"
#include "safevln/safety/occupancy_mask.h"
#include "safevln/safety/safe_waypoints.h"
#include "safevln/scene/recon_noise.h"

namespace safevln {
namespace {

float Horizontal(const Vec3f& a, const Vec3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// A number in [lo, hi) from a mask spec; `what` names it in the error.
float ParseSpecNumber(const std::string& s, const std::string& text, float lo, float hi,
                      const char* what) {
  char* end = nullptr;
  const float v = std::strtof(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(v >= lo && v < hi)) {
    throw ConfigError("mask", std::string("bad ") + what + " in '" + text +
                                  "' (expected e.g. 2d@1.0 or 2d@1.0,c=0.15)");
  }
  return v;
}

}  // namespace

void MaskSpec::ApplyTo(OccupancySensorConfig* sensor) const {
  SAFEVLN_CHECK(!none());
  sensor->use_2d = use_2d;
  sensor->use_3d = use_3d;
  sensor->lidar_height_m = use_2d ? height_2d_m : height_3d_m;
  sensor->lidar_3d_height_m = use_2d && use_3d ? height_3d_m : 0.0f;
  ApplyTo(&sensor->mask);
}

MaskSpec ParseMaskSpec(const std::string& text) {
  MaskSpec m;
  m.name = text;
  const auto comma = text.find(',');
  const std::string sensors = text.substr(0, comma);
  std::stringstream options(comma == std::string::npos ? "" : text.substr(comma + 1));
  std::string option;
  while (std::getline(options, option, ',')) {
    if (option.rfind("c=", 0) == 0) {
      m.clearance_m = ParseSpecNumber(option.substr(2), text, 0.0f, 3.0f, "clearance");
    } else if (option == "bin=median" || option == "bin=nearest") {
      m.row_range =
          option == "bin=median" ? MaskConfig::RowRange::kMedian : MaskConfig::RowRange::kNearest;
    } else if (option == "unseen=blocked" || option == "unseen=free") {
      m.block_unseen_rows = option == "unseen=blocked";
    } else {
      throw ConfigError("mask", "'" + text + "': unknown option '" + option +
                                    "' (expected c=<clearance m>, bin=nearest|median, "
                                    "unseen=free|blocked)");
    }
  }
  if (sensors == "none") {
    if (comma != std::string::npos)
      throw ConfigError("mask", "'" + text + "': none takes no options");
    return m;
  }
  std::string rest = sensors == "2d+3d" ? "2d@1.0+3d@1.0" : sensors;
  std::stringstream ss(rest);
  std::string part;
  while (std::getline(ss, part, '+')) {
    const auto at = part.find('@');
    const std::string kind = part.substr(0, at);
    const float h = at == std::string::npos
                        ? 1.0f
                        : ParseSpecNumber(part.substr(at + 1), text, 0.05f, 3.0f, "LiDAR height");
    if (kind == "2d" && !m.use_2d) {
      m.use_2d = true;
      m.height_2d_m = h;
    } else if (kind == "3d" && !m.use_3d) {
      m.use_3d = true;
      m.height_3d_m = h;
    } else {
      throw ConfigError("mask", "'" + text + "': expected none, 2d@H, 3d@H, 2d+3d or 2d@H+3d@H");
    }
  }
  return m;
}

nlohmann::json WaypointMetrics::ToJson() const {
  return {{"viewpoints", viewpoints},
          {"candidates", FiniteOrNull(candidates)},
          {"waypoint_collision", FiniteOrNull(waypoint_collision)},
          {"open_space", FiniteOrNull(open_space)},
          {"target_to_prediction_m", FiniteOrNull(target_to_prediction_m)},
          {"chamfer_m", FiniteOrNull(chamfer_m)},
          {"hausdorff_m", FiniteOrNull(hausdorff_m)},
          {"p_o", FiniteOrNull(p_o)}};
}

WaypointStepScore ScoreWaypoints(const NavMesh& navmesh, const Vec3f& floor, float yaw_rad,
                                 const std::vector<WaypointCandidate>& candidates,
                                 const std::vector<PolarTarget>& targets,
                                 const std::array<float, PolarGrid::kNumHeadings>& obstacle_range) {
  WaypointStepScore s;
  s.candidates = static_cast<int>(candidates.size());
  if (candidates.empty()) return s;
  s.waypoint_collision = ClassifyWaypoints(navmesh, floor, candidates).waypoint_collision_rate;
  int open = 0;
  for (const auto& c : candidates) {
    if (PolarGrid::RangeOfColumn(c.range_bin) <=
        obstacle_range[static_cast<size_t>(c.heading_bin)] + 1e-4f) {
      ++open;
    }
  }
  s.open_space = static_cast<double>(open) / candidates.size();
  if (targets.empty()) return s;
  std::vector<Vec3f> tp;
  for (const auto& t : targets) {
    tp.push_back(CandidatePosition(floor, yaw_rad, -t.cw_rad, t.distance_m));
  }
  double t_mean = 0, t_max = 0, p_mean = 0, p_max = 0;
  for (const Vec3f& t : tp) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& c : candidates) m = std::min<double>(m, Horizontal(t, c.position));
    s.target_distances.push_back(m);
    t_mean += m / tp.size();
    t_max = std::max(t_max, m);
  }
  for (const auto& c : candidates) {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3f& t : tp) m = std::min<double>(m, Horizontal(t, c.position));
    p_mean += m / candidates.size();
    p_max = std::max(p_max, m);
  }
  s.has_set_distances = true;
  s.chamfer_m = 0.5 * (t_mean + p_mean);
  s.hausdorff_m = std::max(t_max, p_max);
  return s;
}

void WaypointMetricsMeter::Add(const WaypointStepScore& s, const PolarGrid* mask) {
  ++n_;
  cand_ += s.candidates;
  wc_ += s.waypoint_collision;
  open_ += s.open_space;
  for (double d : s.target_distances) target_sum_ += d;
  targets_ += static_cast<long>(s.target_distances.size());
  if (s.has_set_distances) {
    ++n_set_;
    chamfer_ += s.chamfer_m;
    hausdorff_ += s.hausdorff_m;
  }
  if (mask) po_ += OccupiedProportion(*mask);
}

WaypointMetrics WaypointMetricsMeter::Result() const {
  WaypointMetrics m;
  m.viewpoints = n_;
  if (n_ == 0) return m;
  m.candidates = cand_ / n_;
  m.waypoint_collision = wc_ / n_;
  m.open_space = open_ / n_;
  m.p_o = po_ / n_;
  if (targets_ > 0) m.target_to_prediction_m = target_sum_ / targets_;
  if (n_set_ > 0) {
    m.chamfer_m = chamfer_ / n_set_;
    m.hausdorff_m = hausdorff_ / n_set_;
  }
  return m;
}

Heatmap SoftmaxHeatmap(const PolarGrid& logits) {
  Heatmap h;
  const float mx = *std::max_element(logits.data.begin(), logits.data.end());
  double sum = 0;
  for (int i = 0; i < PolarGrid::kSize; ++i) {
    h.data[i] = std::exp(logits.data[i] - mx);
    sum += h.data[i];
  }
  for (float& v : h.data) v = static_cast<float>(v / sum);
  return h;
}

WaypointMetrics ValidateOnDataset(const WaypointPredictor& predictor, const WaypointDataset& data,
                                  const std::vector<WaypointHouse>& houses, const NmsConfig& nms) {
  SAFEVLN_CHECK(houses.size() == data.house_names.size());
  WaypointMetricsMeter meter;
  constexpr size_t kBatch = 32;
  for (size_t lo = 0; lo < data.samples.size(); lo += kBatch) {
    std::vector<std::vector<ImageF>> panos;
    const size_t hi = std::min(data.samples.size(), lo + kBatch);
    for (size_t i = lo; i < hi; ++i) panos.push_back(SampleDepthViews(data, data.samples[i]));
    const auto logits = predictor.PredictLogitsBatch(panos);
    for (size_t i = lo; i < hi; ++i) {
      const WaypointSample& s = data.samples[i];
      const auto cands = ExtractCandidates(SoftmaxHeatmap(logits[i - lo]), s.floor, s.yaw_rad, nms);
      meter.Add(ScoreWaypoints(*houses[static_cast<size_t>(s.house)].navmesh, s.floor, s.yaw_rad,
                               cands, s.targets, s.obstacle_range),
                nullptr);
    }
  }
  return meter.Result();
}

LearnedHeatmapPredictor::LearnedHeatmapPredictor(std::shared_ptr<const WaypointPredictor> model,
                                                 bool with_embeddings)
    : model_(std::move(model)), with_embeddings_(with_embeddings) {}

HeatmapPrediction LearnedHeatmapPredictor::Predict(const Panorama& panorama,
                                                   const PanoramaConfig& rig) {
  SAFEVLN_CHECK(rig.num_views == WaypointPredictor::kNumViews);
  HeatmapPrediction out;
  out.heatmap = model_->Predict(panorama.depth, with_embeddings_ ? &out.view_embeddings : nullptr);
  return out;
}

std::shared_ptr<const WaypointPredictor> LoadWaypointModel(const std::string& path,
                                                           float logit_scale) {
  if (!(logit_scale >= 0 && std::isfinite(logit_scale))) {
    throw ConfigError("logit_scale", "finite and >= 0 (0 = the model's own)");
  }
  const std::string p = path.empty() ? DefaultWaypointModelPath() : path;
  WaypointPredictor model = WaypointPredictor::Load(p);
  if (logit_scale > 0) model.set_logit_scale(logit_scale);
  return std::make_shared<const WaypointPredictor>(std::move(model));
}

void WaypointEvalConfig::Validate() const {
  if (masks.empty()) throw ConfigError("eval.masks", "at least one");
  if (deltas.empty()) throw ConfigError("eval.deltas", "at least one");
  for (float d : deltas) {
    if (!(d >= 0)) throw ConfigError("eval.deltas", ">= 0");
  }
  nms.Validate();
  if (depth_resolution < 16 || lidar_resolution < 16) throw ConfigError("eval.resolution", ">=16");
  ParseReconNoiseLevel(recon_noise);
}

std::vector<WaypointEvalRow> EvaluateWaypoints(const std::vector<WaypointHouse>& houses,
                                               const std::vector<NamedPredictor>& predictors,
                                               const WaypointEvalConfig& config) {
  config.Validate();
  const size_t nm = config.masks.size(), nd = config.deltas.size();
  std::vector<WaypointMetricsMeter> meters(predictors.size() * nm * nd);
  PanoramaConfig rig;
  rig.depth_resolution = config.depth_resolution;
  rig.modalities = kModalityDepth;
  rig.render.num_threads = config.render_threads;
  const ReconNoiseLevel level = ParseReconNoiseLevel(config.recon_noise);
  size_t total = 0;
  for (const auto& h : houses) {
    total += config.max_viewpoints_per_house > 0
                 ? std::min<size_t>(h.floor.size(), config.max_viewpoints_per_house)
                 : h.floor.size();
  }
  ProgressBar bar("eval waypoint", total, config.progress);
  const WaypointSampleConfig targets_cfg;
  for (size_t hi = 0; hi < houses.size(); ++hi) {
    const WaypointHouse& h = houses[hi];
    Rng noise_rng(DeriveSeed(config.seed, 7000 + hi));
    const Mesh noisy =
        level == ReconNoiseLevel::kNone
            ? Mesh()
            : ApplyReconstructionNoise(h.mesh, ReconNoiseConfig::ForLevel(level), noise_rng);
    const RayScene scene(level == ReconNoiseLevel::kNone ? h.mesh : noisy);
    std::vector<std::unique_ptr<OccupancySensor>> sensors(nm);  // null for "none"
    for (size_t m = 0; m < nm; ++m) {
      if (config.masks[m].none()) continue;
      OccupancySensorConfig oc;
      oc.resolution = config.lidar_resolution;
      config.masks[m].ApplyTo(&oc);
      sensors[m] = std::make_unique<OccupancySensor>(rig, oc);
    }
    const int nv = static_cast<int>(h.floor.size());
    const int limit =
        config.max_viewpoints_per_house > 0 ? std::min(nv, config.max_viewpoints_per_house) : nv;
    for (int v = 0; v < limit; ++v) {
      bar.Advance();
      Rng rng(DeriveSeed(DeriveSeed(config.seed, hi), static_cast<uint64_t>(v)));
      const float yaw = static_cast<float>(rng.Uniform(-kPi, kPi));
      const Vec3f& floor = h.floor[static_cast<size_t>(v)];
      const Panorama pano = RenderPanorama(scene, floor, yaw, rig);
      const auto targets = NeighbourTargets(h, v, floor, yaw, targets_cfg);
      const auto ranges = HeadingObstacleRanges(*h.navmesh, floor, yaw);
      std::vector<PolarGrid> masks(nm);
      for (size_t m = 0; m < nm; ++m) {
        if (sensors[m]) masks[m] = sensors[m]->Sense(scene, floor, yaw);
      }
      for (size_t p = 0; p < predictors.size(); ++p) {
        const Heatmap heat = predictors[p].predictor->Predict(pano, rig).heatmap;
        for (size_t m = 0; m < nm; ++m) {
          const bool masked = !config.masks[m].none();
          for (size_t d = 0; d < nd; ++d) {
            const Heatmap fused = masked ? FuseHeatmap(heat, masks[m], config.deltas[d]) : heat;
            const auto cands = ExtractCandidates(fused, floor, yaw, config.nms);
            meters[(p * nm + m) * nd + d].Add(
                ScoreWaypoints(*h.navmesh, floor, yaw, cands, targets, ranges),
                masked ? &masks[m] : nullptr);
          }
        }
      }
    }
  }
  bar.Finish();
  std::vector<WaypointEvalRow> rows;
  for (size_t p = 0; p < predictors.size(); ++p) {
    for (size_t m = 0; m < nm; ++m) {
      for (size_t d = 0; d < nd; ++d) {
        rows.push_back({predictors[p].name, config.masks[m].name, config.recon_noise,
                        config.deltas[d], meters[(p * nm + m) * nd + d].Result()});
      }
    }
  }
  return rows;
}

std::string WaypointEvalTable(const std::vector<WaypointEvalRow>& rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-10s %-14s %-7s %8s %7s %7s %9s %8s %9s %6s %6s %5s\n",
                "predictor", "mask", "noise", "delta", "W-C%", "open%", "tgt->pred", "chamfer",
                "hausdorff", "cands", "p_o%", "n");
  out += line;
  for (const auto& r : rows) {
    const WaypointMetrics& m = r.metrics;
    std::snprintf(
        line, sizeof(line), "%-10s %-14s %-7s %8s %7s %7s %9s %8s %9s %6s %6s %5d\n",
        r.predictor.c_str(), r.mask.c_str(), r.noise.c_str(), FormatCell("%.0e", r.delta).c_str(),
        PercentTableCell(m.waypoint_collision, 2).c_str(),
        PercentTableCell(m.open_space, 2).c_str(), TableCell(m.target_to_prediction_m, 3).c_str(),
        TableCell(m.chamfer_m, 3).c_str(), TableCell(m.hausdorff_m, 3).c_str(),
        TableCell(m.candidates, 2).c_str(), PercentTableCell(m.p_o, 1).c_str(), m.viewpoints);
    out += line;
  }
  out += "W-C, open space and p_o in %; distances in m; \"-\" = undefined.\n";
  return out;
}

nlohmann::json WaypointEvalJson(const std::vector<WaypointEvalRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json e = r.metrics.ToJson();
    e["predictor"] = r.predictor;
    e["mask"] = r.mask;
    e["noise"] = r.noise;
    e["delta"] = FiniteOrNull(r.delta);
    j.push_back(e);
  }
  return {{"rows", j}};
}

std::string WaypointEvalCsv(const std::vector<WaypointEvalRow>& rows) {
  std::string out =
      "predictor,mask,noise,delta,waypoint_collision,open_space,target_to_prediction_m,"
      "chamfer_m,hausdorff_m,candidates,p_o,viewpoints\n";
  for (const auto& r : rows) {
    const WaypointMetrics& m = r.metrics;
    out += r.predictor + "," + r.mask + "," + r.noise + "," + FormatCell("%g", r.delta) + "," +
           FormatCell("%.6f", m.waypoint_collision) + "," + FormatCell("%.6f", m.open_space) + "," +
           FormatCell("%.6f", m.target_to_prediction_m) + "," + FormatCell("%.6f", m.chamfer_m) +
           "," + FormatCell("%.6f", m.hausdorff_m) + "," + FormatCell("%.4f", m.candidates) + "," +
           FormatCell("%.6f", m.p_o) + "," + std::to_string(m.viewpoints) + "\n";
  }
  return out;
}

}  // namespace safevln
